#!/usr/bin/env python3
"""Writes scenes/sky.hdr and scenes/sky.exr: a 256x128 latitude-longitude sky for
scenes/hdr-sky.json, in Radiance HDR (RGBE) and in OpenEXR (32-bit float, uncompressed).
Also scenes/maps/directions.hdr and .exr: a 32x16 map whose colour is its direction,
4 * (0.5 + 0.5 * d), for scenes/directions.json, which shows on a mirror ball which way each
part of a map ends up. Linear radiance, no download, standard library only.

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
import math, os, struct, sys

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


def write_hdr(path, w, h, radiance):
    header = b"#?RADIANCE\n# made by scripts/make-hdr-sky.py\nFORMAT=32-bit_rle_rgbe\n\n"
    header += b"-Y %d +X %d\n" % (h, w)
    pixels = bytearray()
    for j in range(h):
        for i in range(w):
            pixels += rgbe(radiance(i, j))
    with open(path, "wb") as f:
        f.write(header + bytes(pixels))


def write_exr(path, w, h, radiance):
    """A scanline OpenEXR file: channels B, G, R (alphabetical, as the format wants) of
    32-bit floats, no compression, one scanline per block."""

    def attribute(name, kind, value):
        return name.encode() + b"\0" + kind.encode() + b"\0" + struct.pack("<i", len(value)) + value

    channels = b"".join(c + b"\0" + struct.pack("<iB3xii", 2, 0, 1, 1) for c in (b"B", b"G", b"R")) + b"\0"
    window = struct.pack("<iiii", 0, 0, w - 1, h - 1)
    header = b"\x76\x2f\x31\x01" + struct.pack("<i", 2)
    header += attribute("channels", "chlist", channels)
    header += attribute("compression", "compression", b"\0")
    header += attribute("dataWindow", "box2i", window)
    header += attribute("displayWindow", "box2i", window)
    header += attribute("lineOrder", "lineOrder", b"\0")
    header += attribute("pixelAspectRatio", "float", struct.pack("<f", 1.0))
    header += attribute("screenWindowCenter", "v2f", struct.pack("<ff", 0.0, 0.0))
    header += attribute("screenWindowWidth", "float", struct.pack("<f", 1.0))
    header += b"\0"
    line_bytes = 3 * 4 * w
    first = len(header) + 8 * h
    offsets = b"".join(struct.pack("<Q", first + j * (8 + line_bytes)) for j in range(h))
    blocks = bytearray()
    for j in range(h):
        row = [radiance(i, j) for i in range(w)]
        blocks += struct.pack("<ii", j, line_bytes)
        for channel in (2, 1, 0):  # B, G, R
            blocks += struct.pack("<%df" % w, *(c[channel] for c in row))
    with open(path, "wb") as f:
        f.write(header + offsets + bytes(blocks))


def directions(w, h):
    """The map of directions: texel (i, j) is 4 * (0.5 + 0.5 * d) for its centre's d."""

    def radiance(i, j):
        lon = ((i + 0.5) / w - 0.5) * 2 * math.pi
        polar = (j + 0.5) / h * math.pi
        return [4.0 * (0.5 + 0.5 * x) for x in direction(lon, polar)]

    return radiance


base = os.path.splitext(out)[0]
write_hdr(out, W, H, radiance)
write_exr(base + ".exr", W, H, radiance)
maps = os.path.join(os.path.dirname(out), "maps")
os.makedirs(maps, exist_ok=True)
write_hdr(os.path.join(maps, "directions.hdr"), 32, 16, directions(32, 16))
write_exr(os.path.join(maps, "directions.exr"), 32, 16, directions(32, 16))
print(f"wrote {out} and {base}.exr: {W}x{H}, sun {SUN[0]} at direction {tuple(round(x, 3) for x in SUN_DIR)}")
print(f"wrote {maps}/directions.hdr and .exr: 32x16, colour 4 * (0.5 + 0.5 * direction)")
