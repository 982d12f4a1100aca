"""Writes scenes/gaussian-grating.splat: a plane of small Gaussians (about a third of a pixel
across at the scene's camera) whose colours alternate in a fine grating, so that a render aliases
where the screen-space filter lets it. 160 x 160 Gaussians on a 2 x 2 square at z = 0, each
colour 0.5 +- 0.45 cos(2 pi 0.45 i) along x (0.45 cycles a Gaussian: near the grid's own Nyquist)
and a slower one along y; opacity 0.9; scales 0.0042 across, 0.0005 thick (flat). Run from
anywhere: python3 make_gaussian_grating.py OUT.splat"""

import struct
import sys

import numpy as np

n = 160
out = sys.argv[1] if len(sys.argv) > 1 else "gaussian-grating.splat"
i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="xy")
x = -1 + 2 * (i + 0.5) / n
y = -1 + 2 * (j + 0.5) / n
r = 0.5 + 0.45 * np.cos(2 * np.pi * 0.45 * i)
g = 0.5 + 0.45 * np.cos(2 * np.pi * 0.45 * i + 2.0)
b = 0.5 + 0.45 * np.cos(2 * np.pi * 0.11 * j)
with open(out, "wb") as f:
    for k in range(n * n):
        a, c = np.unravel_index(k, (n, n))
        rgba = [int(round(255 * v)) for v in (r[a, c], g[a, c], b[a, c], 0.9)]
        f.write(struct.pack("<6f", x[a, c], y[a, c], 0.0, 0.0042, 0.0042, 0.0005) + bytes(rgba) +
                bytes([255, 128, 128, 128]))
print("wrote", out, n * n, "Gaussians")
