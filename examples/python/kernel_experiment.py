"""A kernel experiment from Python: two kernels registered without compiling anything, measured
beside the built-in `jsinc` and `ewa` on gratings warped through splat.warp, plotted with
matplotlib.

    PYTHONPATH=build/python python3 examples/python/kernel_experiment.py OUT.png

(Run it from any folder but the repository's root, or with build/python on PYTHONPATH as here.)
Each grating, 0.5 + 0.25 sin(2 pi f x), is minified 2x by the homography diag(2, 2, 1); at output
frequencies below 0.5 cycles per pixel the fitted amplitude over the input's is the gain (ideal
1), above it the RMS left over the input's RMS is the aliasing residual (ideal 0).
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import splat


def bessel_j1(x):
    """J1 by its integral, (1/pi) int_0^pi cos(t - x sin t) dt (numpy has no Bessel J1)."""
    t = np.linspace(0.0, np.pi, 801)
    x = np.atleast_1d(np.asarray(x, dtype=np.float64))
    return np.trapz(np.cos(t[None, :] - x[:, None] * np.sin(t[None, :])), t, axis=1) / np.pi


def jinc(r):
    """2 J1(pi r) / (pi r): the 2D low-pass of a disc (1 at 0)."""
    r = np.asarray(r, dtype=np.float64)
    safe = np.where(r == 0, 1.0, r)
    return np.where(r == 0, 1.0, 2 * bessel_j1(np.pi * safe.ravel()).reshape(r.shape) / (np.pi * safe))


def register_kernels():
    # A Kaiser-windowed sinc of 4 lobes, separable, from a callable (sampled once by splat).
    beta = 6.0
    splat.register_kernel("kaiser4", lambda x: float(np.sinc(x) * np.i0(beta * np.sqrt(max(0.0, 1 - (x / 4) ** 2))) / np.i0(beta)),
                          radius=4)
    # A jinc windowed by a jinc (the radial Lanczos), radial, from an array.
    r = np.linspace(0.0, 3.0, 3001)
    splat.register_kernel("jinc-lanczos3", jinc(r) * jinc(r * 1.2197 / 3.0), radius=3, shape="radial")


def grating_response(filter_spec, out_freqs, scale=2.0, angle_deg=0.0, width=256, height=48):
    """The gain (or residual) at each output frequency: a grating at f_out / scale cycles per
    texel, turned by angle_deg, minified by `scale`."""
    results = []
    a = np.deg2rad(angle_deg)
    for f_out in out_freqs:
        f_in = f_out / scale
        ys, xs = np.mgrid[0:int(height * scale), 0:int(width * scale)] + 0.5
        phase = 2 * np.pi * f_in * (xs * np.cos(a) + ys * np.sin(a))
        img = (0.5 + 0.25 * np.sin(phase)).astype(np.float32)
        out = splat.warp(img, np.diag([scale, scale, 1.0]), size=(width, height), filter=filter_spec, address="clamp")
        m = 12  # leave the edges
        out = out[m:-m, m:-m].astype(np.float64)
        oy, ox = np.mgrid[m:height - m, m:width - m] + 0.5
        p = 2 * np.pi * f_out * (ox * np.cos(a) + oy * np.sin(a))
        if f_out < 0.5:
            basis = np.stack([np.sin(p).ravel(), np.cos(p).ravel(), np.ones(p.size)], axis=1)
            coef, *_ = np.linalg.lstsq(basis, out.ravel(), rcond=None)
            results.append(np.hypot(coef[0], coef[1]) / 0.25)
        else:
            results.append(np.sqrt(np.mean((out - out.mean()) ** 2)) / (0.25 / np.sqrt(2)))
    return np.array(results)


def main(path):
    register_kernels()
    passband = np.array([0.15, 0.25, 0.35, 0.45])
    stopband = np.array([0.6, 0.75, 0.9])
    kernels = ["jsinc", "ewa", "kaiser4", "jinc-lanczos3"]
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    print("| kernel | angle | gain at " + " / ".join(map(str, passband)) + " | residual at " +
          " / ".join(map(str, stopband)) + " |")
    print("|---|---|---|---|")
    for k in kernels:
        for angle, style in ((0, "-"), (30, "--")):
            g = grating_response(k, passband, angle_deg=angle)
            r = grating_response(k, stopband, angle_deg=angle)
            print("| {} | {} | {} | {} |".format(k, angle, " ".join("{:.3f}".format(v) for v in g),
                                               " ".join("{:.3f}".format(v) for v in r)))
            label = "{} {} deg".format(k, angle)
            axes[0].plot(passband, g, style, marker="o", label=label)
            axes[1].plot(stopband, r, style, marker="o", label=label)
    axes[0].set(title="pass band: gain (ideal 1)", xlabel="cycles per output pixel", ylabel="gain")
    axes[1].set(title="stop band: aliasing residual (ideal 0)", xlabel="cycles per output pixel", ylabel="residual")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle("minification 2: two kernels registered from Python beside jsinc and ewa")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print("wrote", path)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "kernel_experiment.png")
