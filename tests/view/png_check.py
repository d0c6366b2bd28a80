#!/usr/bin/env python3
"""png_check.py FILE WIDTH HEIGHT: the screenshot is a WIDTHxHEIGHT PNG that is not blank.

Python's standard library only (no PIL): reads the chunks, inflates IDAT with zlib and undoes
the row filters. Not blank means: more than one colour; the most common colour (the sky) covers
less than 97% of the image (a plant is drawn); and some pixels are dark (the panel is drawn).
"""
import struct
import sys
import zlib

MIN_COLOURS = 50        # a plant under a sun and a panel of text give thousands
MAX_BACKGROUND = 0.97   # fraction of pixels of the most common colour
MIN_DARK = 0.05         # fraction of pixels with r + g + b < 200 (the panel, about 15%)


def read_png(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit(f"FAIL: {path} is not a PNG")
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, colour, _, _, interlace = header
    if depth != 8 or colour not in (2, 6) or interlace:
        sys.exit(f"FAIL: {path}: expected 8-bit RGB or RGBA, not interlaced")
    return width, height, 4 if colour == 6 else 3, zlib.decompress(idat)


def unfilter(width, height, bpp, raw):
    stride = width * bpp
    rows, prev, pos = [], bytearray(stride), 0
    for _ in range(height):
        kind, line = raw[pos], bytearray(raw[pos + 1:pos + 1 + stride])
        pos += 1 + stride
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if kind == 1: line[i] = (line[i] + a) & 255
            elif kind == 2: line[i] = (line[i] + b) & 255
            elif kind == 3: line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return rows


def main():
    path, want_w, want_h = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    width, height, bpp, raw = read_png(path)
    if (width, height) != (want_w, want_h):
        sys.exit(f"FAIL: {path} is {width}x{height}, expected {want_w}x{want_h}")
    counts, dark = {}, 0
    for row in unfilter(width, height, bpp, raw):
        for x in range(0, len(row), bpp):
            rgb = row[x:x + 3]
            counts[rgb] = counts.get(rgb, 0) + 1
            dark += rgb[0] + rgb[1] + rgb[2] < 200
    total = width * height
    background = max(counts.values()) / total
    print(f"{path}: {width}x{height}, {len(counts)} colours, background {background:.3f}, "
          f"dark {dark / total:.3f}")
    if len(counts) < MIN_COLOURS:
        sys.exit(f"FAIL: only {len(counts)} colours (blank?)")
    if background > MAX_BACKGROUND:
        sys.exit(f"FAIL: {background:.3f} of the image is one colour (no plant?)")
    if dark / total < MIN_DARK:
        sys.exit(f"FAIL: no dark pixels (no panel?)")


main()
