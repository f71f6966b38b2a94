"""The non-zero range of 16-bit grey PNGs (depth in millimetres), decoded here with the
standard library alone, independently of halfdr and OpenCV: prints "MIN MAX" over all the
files given. Used by tests/tools/real_oni.sh to read back what halfdr decoded.

    python3 png_depth_range.py A.png [B.png ...]
"""

import struct
import sys
import zlib


def paeth(a, b, c):
    p = a + b - c
    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
    return a if pa <= pb and pa <= pc else b if pb <= pc else c


def unfilter(kind, line, prior, bpp):
    """One scanline with its PNG filter (0-4) undone, in place."""
    for i in range(len(line)):
        a = line[i - bpp] if i >= bpp else 0
        b = prior[i]
        c = prior[i - bpp] if i >= bpp else 0
        if kind == 1:
            line[i] = (line[i] + a) & 0xFF
        elif kind == 2:
            line[i] = (line[i] + b) & 0xFF
        elif kind == 3:
            line[i] = (line[i] + (a + b) // 2) & 0xFF
        elif kind == 4:
            line[i] = (line[i] + paeth(a, b, c)) & 0xFF


def depth_values(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit(f"{path}: not a PNG")
    pos, idat, width, height = 8, b"", 0, 0
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR":
            width, height, depth, color, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if (depth, color, interlace) != (16, 0, 0):
                sys.exit(f"{path}: bit depth {depth}, color type {color}, interlace {interlace}; expected 16-bit grey")
        elif kind == b"IDAT":
            idat += body
    raw, stride = zlib.decompress(idat), 2 * width
    prior = bytearray(stride)
    for y in range(height):
        start = y * (stride + 1)
        line = bytearray(raw[start + 1:start + 1 + stride])
        unfilter(raw[start], line, prior, 2)
        yield from struct.unpack(f">{width}H", bytes(line))
        prior = line


def main():
    nonzero = [v for path in sys.argv[1:] for v in depth_values(path) if v > 0]
    if not nonzero:
        sys.exit("no non-zero depth")
    print(min(nonzero), max(nonzero))


if __name__ == "__main__":
    main()
