#!/usr/bin/env python3
"""Writes scenes/sky.hdr: a 256x128 latitude-longitude Radiance HDR (RGBE) sky for
scenes/hdr-sky.json. Linear radiance, no download, standard library only.

The sky is pale at the horizon and deep blue overhead (0.2 to 1), the ground a dim brown
(0.06 to 0.12), and the sun a disc of radius 2.5 degrees at 600, far above what a PNG can
hold, with a glow around it. The sun stands behind the camera of hdr-sky.json, to its
right, 30 degrees high: longitude SUN_LON = 150 degrees, elevation SUN_ELEV = 30 degrees
(the direction (0.433, 0.5, 0.75)), so mirrors show it and the scene's point light, placed
along it, casts the matching shadows.

Mapping (rayscope's, see src/environment/mod.rs): texel column i of W has its centre at
longitude ((i + 0.5)/W - 0.5)*2*pi, row j of H at polar angle (j + 0.5)/H*pi from straight
up; the direction is (sin p sin l, cos p, -sin p cos l). Scanlines are written flat (no
run-length encoding), which every reader accepts: no pixel starts with the bytes 2, 2 or is
1, 1, 1 (the RLE markers), as every mantissa byte of the largest component is at least 128.
"""
import math, sys

W, H = 256, 128
SUN_LON, SUN_ELEV = math.radians(150), math.radians(30)
SUN_RADIUS = math.radians(2.5)
SUN = (600.0, 560.0, 480.0)
out = sys.argv[1] if len(sys.argv) > 1 else "scenes/sky.hdr"


def direction(lon, polar):
    return (math.sin(polar) * math.sin(lon), math.cos(polar), -math.sin(polar) * math.cos(lon))


SUN_DIR = direction(SUN_LON, math.pi / 2 - SUN_ELEV)


def radiance(i, j):
    lon = ((i + 0.5) / W - 0.5) * 2 * math.pi
    polar = (j + 0.5) / H * math.pi
    d = direction(lon, polar)
    up = d[1]
    if up > 0:
        t = up ** 0.5
        c = [0.9 - 0.7 * t, 0.95 - 0.55 * t, 1.0 - 0.2 * t]
    else:
        t = min(1.0, -up * 4)
        c = [0.12 - 0.06 * t, 0.1 - 0.05 * t, 0.08 - 0.04 * t]
    angle = math.acos(max(-1.0, min(1.0, sum(a * b for a, b in zip(d, SUN_DIR)))))
    if angle < SUN_RADIUS:
        return list(SUN)
    glow = 6.0 * math.exp(-angle / 0.06)
    return [c[0] + glow, c[1] + 0.9 * glow, c[2] + 0.7 * glow]


def rgbe(c):
    v = max(c)
    if v < 1e-32:
        return bytes(4)
    m, e = math.frexp(v)  # v = m * 2^e, m in [0.5, 1)
    scale = m * 256.0 / v
    return bytes([min(255, int(x * scale)) for x in c] + [e + 128])


header = b"#?RADIANCE\n# made by scripts/make-hdr-sky.py\nFORMAT=32-bit_rle_rgbe\n\n"
header += b"-Y %d +X %d\n" % (H, W)
pixels = bytearray()
for j in range(H):
    for i in range(W):
        pixels += rgbe(radiance(i, j))
with open(out, "wb") as f:
    f.write(header + bytes(pixels))
print(f"wrote {out}: {W}x{H}, sun {SUN[0]} at direction {tuple(round(x, 3) for x in SUN_DIR)}")
