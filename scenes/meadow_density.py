#!/usr/bin/env python3
"""Writes scenes/meadow.json's density map, meadow_density.png (8-bit greyscale over the ground's
16 m square): a meadow of irregular outline 2.9 to 4.7 m from the centre that thins out over its
last metre into the bare plain, with thinner drifts across it, so that the field reads as a
meadow and not as a square. Run from anywhere; the PNG is written next to this script. Plain
zlib + struct, no dependencies."""
import math
import os
import struct
import zlib

N = 256
SIZE = 16.0  # m, ground.size in meadow.json
HERE = os.path.dirname(os.path.abspath(__file__))


def png(path, rows):
    def chunk(kind, data):
        return struct.pack('>I', len(data)) + kind + data + struct.pack('>I', zlib.crc32(kind + data) & 0xffffffff)
    raw = b''.join(b'\0' + struct.pack('%dB' % N, *row) for row in rows)
    header = struct.pack('>IIBBBBB', N, N, 8, 0, 0, 0, 0)
    with open(path, 'wb') as f:
        f.write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', header) + chunk(b'IDAT', zlib.compress(raw, 9)) + chunk(b'IEND', b''))


def smoothstep(a, b, x):
    t = min(max((x - a) / (b - a), 0.0), 1.0)
    return t * t * (3 - 2 * t)


def density(x, z):  # metres from the centre
    r, a = math.hypot(x, z), math.atan2(z, x)
    edge = 3.8 + 0.6 * math.sin(3 * a + 1.0) + 0.35 * math.sin(5 * a + 2.3)
    inside = 1.0 - smoothstep(edge - 1.0, edge, r)
    drift = 0.5 + 0.25 * math.sin(0.9 * x + 0.4) * math.sin(0.7 * z - 1.1) + 0.25 * math.sin(1.6 * x - 1.3 * z)
    return inside * (0.6 + 0.4 * smoothstep(0.2, 0.7, drift))


png(os.path.join(HERE, 'meadow_density.png'),
    [[round(255 * density((i / (N - 1) - 0.5) * SIZE, (j / (N - 1) - 0.5) * SIZE)) for i in range(N)] for j in range(N)])
