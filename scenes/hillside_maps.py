#!/usr/bin/env python3
"""Writes scenes/hillside.json's maps: hillside_height.png (16-bit greyscale heightmap: a slope
rising along +z with a steep bank on the +x side and low swells) and hillside_density.png
(8-bit density: white, with a winding path of black up the hill, soft at its edges). Run from
anywhere; the PNGs are written next to this script. Plain zlib + struct, no dependencies."""
import math
import os
import struct
import zlib

N = 128
HERE = os.path.dirname(os.path.abspath(__file__))


def png(path, rows, depth):
    def chunk(kind, data):
        return struct.pack('>I', len(data)) + kind + data + struct.pack('>I', zlib.crc32(kind + data) & 0xffffffff)
    fmt = '>%dH' % N if depth == 16 else '%dB' % N
    raw = b''.join(b'\0' + struct.pack(fmt, *row) for row in rows)
    header = struct.pack('>IIBBBBB', N, N, depth, 0, 0, 0, 0)
    with open(path, 'wb') as f:
        f.write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', header) + chunk(b'IDAT', zlib.compress(raw, 9)) + chunk(b'IEND', b''))


def smoothstep(a, b, x):
    t = min(max((x - a) / (b - a), 0.0), 1.0)
    return t * t * (3 - 2 * t)


def height(u, v):  # 0..1; u along +x (columns), v along +z (rows)
    slope = 0.5 * v
    bank = 0.35 * smoothstep(0.70, 0.82, u)
    swells = 0.06 * math.sin(2 * math.pi * (1.3 * u + 0.4 * v)) * math.sin(2 * math.pi * 1.7 * v)
    return min(max(0.08 + slope + bank + swells, 0.0), 1.0)


def density(u, v):  # 0..1: the path winds up the hill, half-width 0.05, soft over 0.03
    centre = 0.42 + 0.12 * math.sin(2 * math.pi * 0.9 * v)
    return smoothstep(0.05, 0.08, abs(u - centre))


png(os.path.join(HERE, 'hillside_height.png'),
    [[round(65535 * height(i / (N - 1), j / (N - 1))) for i in range(N)] for j in range(N)], 16)
png(os.path.join(HERE, 'hillside_density.png'),
    [[round(255 * density(i / (N - 1), j / (N - 1))) for i in range(N)] for j in range(N)], 8)
