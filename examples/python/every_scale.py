"""Forward mapping at every scale: a sphere with an N^2 checker in front of a plane with a
(3 N / 2)^2 one, from N = 16 (each texel 10 to 30 pixels) to N = 4096 (16 texels a pixel),
rendered backward and forward. Prints the table of docs/forward.md ("Every scale": forward
against backward inside, the spill past the silhouettes, the samples a covered pixel) and draws
backward, forward and the forward's weight for each N.

    PYTHONPATH=build/python python3 examples/python/every_scale.py OUT.png [--quick]
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import splat


def scene(n, width, height):
    return {
        "camera": {"eye": [0, 1.1, 2.6], "target": [0, 0.45, 0], "fov_y_deg": 45, "width": width, "height": height},
        "background": [0.05, 0.05, 0.08],
        "shading": {"model": "lambert", "light_dir": [0.3, 0.8, 0.5], "ambient": 0.3},
        "objects": [
            {"mesh": {"shape": "plane", "size": [3, 3]},
             "texture": {"procedural": "checker", "size": [n * 3 // 2, n * 3 // 2]}, "address": "clamp"},
            {"mesh": {"shape": "sphere", "radius": 0.5}, "transform": {"translate": [0, 0.5, 0.4]},
             "texture": {"procedural": "checker", "size": [n, n]}, "address": "wrap"}]}


def within(covered, radius):
    """The pixels within `radius` pixels of a covered one: the coverage dilated by a disc."""
    h, w = covered.shape
    out = np.zeros_like(covered)
    r = int(radius)
    for dy in range(-r, r + 1):
        for dx in range(-r, r + 1):
            if dx * dx + dy * dy > radius * radius:
                continue
            src = covered[max(0, -dy):h - max(0, dy), max(0, -dx):w - max(0, dx)]
            out[max(0, dy):h - max(0, -dy), max(0, dx):w - max(0, -dx)] |= src
    return out


def main(path, quick):
    sizes = (16, 256) if quick else (16, 64, 256, 1024, 4096)
    width, height = (240, 180) if quick else (480, 360)
    fig, axes = plt.subplots(len(sizes), 3, figsize=(12, 3.1 * len(sizes)))
    print("| checkers | texels a pixel | forward vs backward inside | painted > 4 px outside | samples a covered px |")
    print("|---|---:|---:|---:|---:|")
    for row, n in enumerate(sizes):
        s = scene(n, width, height)
        b = splat.render(s, mapping="backward")
        f = splat.render(s, mapping="forward", aovs=("weight",))
        c = splat.compare(f["color"], b["color"], scene=s)
        painted = (np.abs(f["weight"]) >= 1e-3) & (f["alpha"] > 0)
        spill = (painted & ~within(b["alpha"] > 0, 4)).mean()
        samples = f["stats"]["samples"] / f["stats"]["pixels_covered"]
        print("| {0}^2, {1}^2 | {2} | {3:.1f} dB | {4:.3f}% | {5:.1f} |".format(
            n, n * 3 // 2, "1/{}".format(256 // n) if n < 256 else str(n // 256), c["interior"]["psnr_db"],
            100 * spill, samples))
        for col, (image, title) in enumerate(((b["color"], "backward"), (f["color"], "forward"),
                                              (f["weight"], "forward weight (0 to 2)"))):
            ax = axes[row][col]
            if col == 2:
                ax.imshow(image, cmap="coolwarm", vmin=0, vmax=2)
            else:
                ax.imshow(np.clip(image, 0, 1) ** (1 / 2.2))
            ax.set_title("{}^2 sphere, {}^2 plane: {}".format(n, n * 3 // 2, title), fontsize=9)
            ax.axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=72)


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1], "--quick" in sys.argv[2:])
