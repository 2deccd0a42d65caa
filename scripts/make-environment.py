#!/usr/bin/env python3
"""Writes scenes/environment.png: a 512x256 latitude-longitude map (sky, sun, coloured
towers on the horizon, a checkered ground) for scenes/environment.json. Standard library only."""
import math, struct, zlib, sys

W, H = 512, 256
out = sys.argv[1] if len(sys.argv) > 1 else "scenes/environment.png"

def px(x, y):
    lon = (x + 0.5) / W * 2 * math.pi - math.pi      # 0 at the image centre (looking along -z)
    lat = (y + 0.5) / H * math.pi                     # 0 straight up
    up = math.cos(lat)
    if up > 0:                                        # sky: deep blue overhead, pale at the horizon
        t = up ** 0.6
        c = [0.95 - 0.75 * t, 0.97 - 0.55 * t, 1.0 - 0.25 * t]
        # the sun, up and to the right
        sun = math.acos(min(1, max(-1, math.cos(lat) * math.cos(0.3 * math.pi) +
                  math.sin(lat) * math.sin(0.3 * math.pi) * math.cos(lon - 0.8))))
        if sun < 0.06:
            c = [1.0, 0.97, 0.85]
        # towers on the horizon, in six colours
        band = int((lon + math.pi) / (2 * math.pi) * 24)
        height = 0.05 + 0.12 * ((band * 7) % 5) / 4
        if up < height and band % 2 == 0:
            palette = [(0.85, 0.3, 0.25), (0.25, 0.55, 0.85), (0.95, 0.75, 0.2),
                       (0.3, 0.7, 0.4), (0.6, 0.35, 0.7), (0.9, 0.5, 0.2)]
            c = list(palette[(band // 2) % len(palette)])
    else:                                             # ground: a checkerboard fading to the horizon
        cx = int((lon + math.pi) / (2 * math.pi) * 32)
        cy = int(lat / math.pi * 32)
        dark = (cx + cy) % 2 == 0
        c = [0.25, 0.22, 0.18] if dark else [0.55, 0.5, 0.42]
    return bytes(max(0, min(255, round(v * 255))) for v in c)

rows = b"".join(b"\x00" + b"".join(px(x, y) for x in range(W)) for y in range(H))
def chunk(tag, data):
    return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)
png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", W, H, 8, 2, 0, 0, 0)) \
    + chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b"")
open(out, "wb").write(png)
print(f"wrote {out} ({len(png)} bytes)")
