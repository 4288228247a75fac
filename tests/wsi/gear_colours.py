#!/usr/bin/env python3
"""Compares the red, green and blue areas of two captures of vkd3d-gears.

The gears turn with wall-clock time, so frame N of two runs shows them at
different angles and a pixel comparison means nothing; the area each gear
covers does not depend on the angle. Each gear is one saturated colour, so
counting the pixels where one channel dominates measures each gear's area.
Passes when every area on Mosaic is within TOLERANCE of lavapipe's.
usage: gear_colours.py MOSAIC.png LAVAPIPE.png [TOLERANCE]
"""
import struct
import sys
import zlib


def read_png(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit(f"{path}: not a PNG")
    pos, idat, width = 8, b"", 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or colour not in (2, 6) or interlace:
                sys.exit(f"{path}: only 8-bit RGB/RGBA non-interlaced PNGs")
            bpp = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw, stride = zlib.decompress(idat), width * bpp
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):  # the five PNG filters
            a = line[i - bpp] if i >= bpp else 0
            b, c = prev[i], prev[i - bpp] if i >= bpp else 0
            if f == 1: line[i] = (line[i] + a) & 255
            elif f == 2: line[i] = (line[i] + b) & 255
            elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    return width, height, bpp, rows


def areas(path):
    w, h, bpp, rows = read_png(path)
    count = [0, 0, 0]
    for line in rows:
        for x in range(w):
            px = line[x * bpp:x * bpp + 3]
            top = max(range(3), key=lambda k: px[k])
            if px[top] >= 48 and all(px[k] * 2 < px[top] for k in range(3) if k != top):
                count[top] += 1
    return count


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    tol = float(sys.argv[3]) if len(sys.argv) > 3 else 0.1
    m, l = areas(sys.argv[1]), areas(sys.argv[2])
    ok = True
    for name, a, b in zip(("red", "green", "blue"), m, l):
        rel = abs(a - b) / max(b, 1)
        good = b > 500 and rel <= tol
        ok &= good
        print(f"{name:5} gear: Mosaic {a:6} px, lavapipe {b:6} px, difference {rel * 100:.1f}% {'ok' if good else 'FAIL'}")
    sys.exit(0 if ok else 1)


main()
