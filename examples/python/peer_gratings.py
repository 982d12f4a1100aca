"""The peers' grating table, measured: oiiotool --warp and ImageMagick -distort Perspective beside
splat's jsinc, jsinc-aniso and jinc on the same warped gratings (docs/filters.md, "jinc").

    PYTHONPATH=build/python python3 examples/python/peer_gratings.py [--quick] [CROP.png]

(Run it from any folder but the repository's root.) Each case is an affine map u = M x and an
output direction d; the texture holds 0.5 + 0.25 sin(2 pi k.u) with k = f M^-T d, so the output is
a grating of f cycles per pixel along d whatever M does. Below 0.5 cycles per pixel the fitted
amplitude over the input's is the gain (ideal 1), above it the RMS left over the input's is the
aliasing residual (ideal 0), on the inner 108 x 108 of a 128 x 128 output, as the project's C++
test does (tests/core/filters/test_jinc.cpp). A '*' marks a cell lost to the better peer of that cell (by more
than 0.005). CROP.png, if given, gets the minify-2, 30-degree grating at 0.6 cycles per pixel from
each contender (40 x 40 output pixels, grey levels 0.25 to 0.75): what should be flat grey, all of
it being above the pixels' Nyquist frequency.
--quick measures the two cases where the separable kernels lose cells (minify 2 at 30 degrees,
the rotated 4:1 along its major axis) instead of all eight, in a few seconds. oiiotool and
/usr/bin/convert must be on the machine; the inputs are written as PFM files.
"""

import os
import subprocess
import sys
import tempfile

import numpy as np

import splat

W = H = 128
MARGIN = 10
AMPLITUDE = 0.25
PASS = [0.15, 0.25, 0.35, 0.45]
STOP = [0.6, 0.75, 0.9]
SLACK = 0.005


def direction(deg):
    a = np.deg2rad(deg)
    return np.array([np.cos(a), np.sin(a)])


def aniso(major, minor, deg):
    a = np.deg2rad(deg)
    r = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    return r @ np.diag([major, minor]) @ r.T


# name, M, d, whether the case has stop-band cells
CASES = [
    ("scale 1, 0 deg", np.eye(2), direction(0), False),
    ("scale 1, 30 deg", np.eye(2), direction(30), False),
    ("minify 2, 0 deg", 2 * np.eye(2), direction(0), True),
    ("minify 2, 30 deg", 2 * np.eye(2), direction(30), True),
    ("minify 3.3, 0 deg", 3.3 * np.eye(2), direction(0), True),
    ("minify 3.3, 30 deg", 3.3 * np.eye(2), direction(30), True),
    ("rotated 4:1, along", aniso(4, 1, 30), direction(30), True),
    ("rotated 4:1, across", aniso(4, 1, 30), direction(120), False),
]


def write_pfm(path, img):
    with open(path, "wb") as f:
        f.write(b"Pf\n%d %d\n-1.0\n" % (img.shape[1], img.shape[0]))
        f.write(np.flipud(img).astype("<f4").tobytes())


def read_pfm(path):
    with open(path, "rb") as f:
        kind = f.readline().strip()
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        channels = 3 if kind == b"PF" else 1
        data = np.frombuffer(f.read(), "<f4" if scale < 0 else ">f4").reshape(h, w, channels)
    return np.flipud(data)[..., 0].astype(np.float64)


class Grating:
    """The input of one (case, frequency) and the map's matrices."""

    def __init__(self, m, d, f):
        corners = np.array([[0, 0], [W, 0], [0, H], [W, H]], float) @ m.T
        lo, hi = corners.min(0), corners.max(0)
        pad = 3 * np.abs(m).sum(1).max() + 16
        self.offset = pad - lo
        self.size = (int(np.ceil(hi[0] - lo[0] + 2 * pad)), int(np.ceil(hi[1] - lo[1] + 2 * pad)))
        ys, xs = np.mgrid[0 : self.size[1], 0 : self.size[0]] + 0.5
        k = f * (np.linalg.inv(m).T @ d)
        phase = 2 * np.pi * (k[0] * (xs - self.offset[0]) + k[1] * (ys - self.offset[1]))
        self.image = (0.5 + AMPLITUDE * np.sin(phase)).astype(np.float32)
        self.backward = np.eye(3)  # output pixel -> texel
        self.backward[:2, :2], self.backward[:2, 2] = m, self.offset
        self.forward = np.linalg.inv(self.backward)


def render(tool, g, folder):
    if tool in ("oiiotool", "ImageMagick"):
        src = os.path.join(folder, "in.pfm")
        write_pfm(src, g.image)
        if tool == "oiiotool":
            out = os.path.join(folder, "out.exr")
            # --warp takes the forward (input -> output) matrix in row-vector layout.
            matrix = ",".join("%.17g" % g.forward[c, r] for r in range(3) for c in range(3))
            subprocess.run(["oiiotool", src, "--warp", matrix, "--cut", f"{W}x{H}+0+0", "-o", out], check=True)
            channels = splat.read_exr_channels(out)  # one channel in, "Y" out
            return next(iter(channels.values())).astype(np.float64)
        out = os.path.join(folder, "out.pfm")
        w, h = g.size
        pairs = "  ".join(
            "%d,%d %.10g,%.10g" % (u, v, *(g.forward @ [u, v, 1])[:2]) for u, v in ((0, 0), (w, 0), (0, h), (w, h))
        )
        subprocess.run(["/usr/bin/convert", src, "-virtual-pixel", "black", "-define",
                        f"distort:viewport={W}x{H}+0+0", "-distort", "Perspective", pairs, out], check=True)
        return read_pfm(out)
    return splat.warp(g.image, g.backward, size=(W, H), filter=tool, address="clamp").astype(np.float64)


def measure(out, f, d):
    o = out[MARGIN:-MARGIN, MARGIN:-MARGIN]
    ys, xs = np.mgrid[MARGIN : H - MARGIN, MARGIN : W - MARGIN] + 0.5
    if f >= 0.5:
        return np.sqrt(np.mean((o - o.mean()) ** 2)) / (AMPLITUDE / np.sqrt(2))
    p = 2 * np.pi * f * (d[0] * xs + d[1] * ys)
    basis = np.stack([np.sin(p).ravel(), np.cos(p).ravel(), np.ones(p.size)], 1)
    c, *_ = np.linalg.lstsq(basis, o.ravel(), rcond=None)
    return np.hypot(c[0], c[1]) / AMPLITUDE


def main():
    args = [a for a in sys.argv[1:] if a != "--quick"]
    cases = [c for c in CASES if c[0] in ("minify 2, 30 deg", "rotated 4:1, along")] if "--quick" in sys.argv else CASES
    peers = ["oiiotool", "ImageMagick"]
    kernels = ["jsinc", "jsinc-aniso", "jinc"]
    crops = {}
    with tempfile.TemporaryDirectory() as folder:
        table = {}
        for name, m, d, stop in cases:
            for tool in peers + kernels:
                row = []
                for f in PASS + (STOP if stop else []):
                    g = Grating(m, d, f)
                    out = render(tool, g, folder)
                    row.append(measure(out, f, d))
                    if name == "minify 2, 30 deg" and f == 0.6:
                        crops[tool] = out[MARGIN:-MARGIN, MARGIN:-MARGIN]
                table[name, tool] = row
    won = {k: 0 for k in kernels}
    cells = 0
    print("| case | contender | gain 0.15 | 0.25 | 0.35 | 0.45 | residual 0.6 | 0.75 | 0.9 |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|")
    for name, m, d, stop in cases:
        n = len(PASS) + (len(STOP) if stop else 0)
        cells += n
        best = []
        for i in range(n):
            vals = [table[name, p][i] for p in peers]
            best.append(min(abs(1 - v) for v in vals) if i < len(PASS) else min(vals))
        for tool in peers + kernels:
            row = table[name, tool]
            text = []
            for i, v in enumerate(row):
                lost = (abs(1 - v) if i < len(PASS) else v) > best[i] + SLACK
                if tool in kernels and not lost:
                    won[tool] += 1
                text.append(f"{v:.3f}{'*' if lost and tool in kernels else ''}")
            text += [""] * (len(PASS) + len(STOP) - len(text))
            print(f"| {name} | {tool} | " + " | ".join(text) + " |")
    print()
    for k in kernels:
        print(f"{k}: {won[k]} of {cells} cells won against the better peer")
    if args:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        order = peers + kernels
        fig, axes = plt.subplots(1, len(order), figsize=(2.6 * len(order), 3.3))
        for ax, tool in zip(axes, order):
            crop = crops[tool][:40, :40]
            ax.imshow(crop, cmap="gray", vmin=0.25, vmax=0.75, interpolation="nearest")
            rms = np.sqrt(np.mean((crops[tool] - crops[tool].mean()) ** 2)) / (AMPLITUDE / np.sqrt(2))
            ax.set_title(f"{tool}\nresidual {rms:.3f}", fontsize=9)
            ax.axis("off")
        fig.suptitle("minify 2, grating at 30 deg, 0.6 cycles/pixel (ideal: flat grey)", fontsize=10)
        fig.tight_layout(rect=(0, 0, 1, 0.9))
        fig.savefig(args[0], dpi=110)
        print(f"crop: {args[0]}")


if __name__ == "__main__":
    main()
