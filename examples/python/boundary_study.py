"""A boundary study in a few lines: forward and backward renders of a scene against its
supersampled reference, scored over the interior and the band around silhouettes and occlusion
edges, and the forward's weight leakage drawn beside its error.

    PYTHONPATH=build/python python3 examples/python/boundary_study.py SCENE.json OUT.png
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import splat


def main(scene, path):
    size = {"camera.width": 320, "camera.height": 240}
    ref = splat.reference(scene, spp=8, set=size)
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.6))
    for mapping in ("backward", "forward"):
        out = splat.render(scene, mapping=mapping, set=size, aovs=("leakage",) if mapping == "forward" else ())
        c = splat.compare(out["color"], ref["color"], scene=scene, set=size, band_px=4)
        print("{:8s} PSNR all {:.2f} dB, interior {:.2f} dB, boundary band {:.2f} dB".format(
            mapping, c["all"]["psnr_db"], c["interior"]["psnr_db"], c["boundary"]["psnr_db"]))
        if mapping == "forward":
            err = np.sqrt(np.mean((out["color"] - ref["color"]) ** 2, axis=-1))
            axes[0].imshow(np.clip(out["color"], 0, 1) ** (1 / 2.2))
            axes[0].set_title("forward")
            axes[1].imshow(err, cmap="magma", vmax=np.quantile(err, 0.995))
            axes[1].set_title("|forward - reference| (RMS over RGB)")
            leakage = np.where(out["alpha"] > 0, out["leakage"], np.nan)  # where the surface is
            im = axes[2].imshow(leakage, cmap="coolwarm", vmin=-0.5, vmax=0.5)
            axes[2].set_title("weight leakage 1 - sum w")
            fig.colorbar(im, ax=axes[2], fraction=0.046)
    for ax in axes:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    print("wrote", path)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else "boundary_study.png")
