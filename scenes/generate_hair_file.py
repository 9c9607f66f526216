#!/usr/bin/env python3
"""Writes scenes/models/wavy_lock.hair, a small model in Cem Yuksel's binary HAIR
format (header "HAIR", segments, points, thickness and colour arrays, little-endian),
used by scenes/hair_file.json through a curve entry {"file": ...}. 300 strands of 11
points hang from a disk and wave; thickness tapers to the tip; two colours.
Deterministic (fixed seed); re-run after changing the parameters.

Options (for benchmarks; the defaults write the committed model): --strands N,
--thickness T (at the root; it tapers to a fifth at the tip), --out PATH."""
import argparse
import math
import os
import random
import struct

ap = argparse.ArgumentParser()
ap.add_argument("--strands", type=int, default=300)
ap.add_argument("--thickness", type=float, default=0.012)
ap.add_argument("--out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "models", "wavy_lock.hair"))
args = ap.parse_args()
STRANDS = args.strands
SEGMENTS = 10
random.seed(1998)

points, thickness, colors = [], [], []
for s in range(STRANDS):
    r = 0.25 * math.sqrt(random.random())
    a = 2.0 * math.pi * random.random()
    x0, z0 = r * math.cos(a), r * math.sin(a)
    phase = 2.0 * math.pi * random.random()
    length = 1.6 + 0.3 * random.random()
    color = (0.35, 0.2, 0.1) if s % 3 else (0.7, 0.5, 0.25)
    for i in range(SEGMENTS + 1):
        t = i / SEGMENTS
        wave = 0.08 * t * math.sin(6.0 * t + phase)
        points += [x0 * (1 + 0.6 * t) + wave, 0.8 - length * t, z0 * (1 + 0.6 * t) + 0.5 * wave]
        thickness.append(args.thickness * (1.0 - 0.8 * t))
        colors += color

bits = 0b10111  # segments, points, thickness, colour
n = STRANDS * (SEGMENTS + 1)
header = b"HAIR" + struct.pack("<IIIIff3f", STRANDS, n, bits, SEGMENTS, 0.01, 0.0, 0.5, 0.5, 0.5)
header += b"curvetrace wavy lock (scenes/generate_hair_file.py)".ljust(88, b"\0")
data = header + struct.pack("<%dH" % STRANDS, *([SEGMENTS] * STRANDS))
data += struct.pack("<%df" % len(points), *points)
data += struct.pack("<%df" % len(thickness), *thickness)
data += struct.pack("<%df" % len(colors), *colors)
out = args.out
os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
with open(out, "wb") as f:
    f.write(data)
