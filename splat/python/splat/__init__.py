"""splat: texture mapping by forward splatting and backward resampling, from Python.

Renders and warps come back as numpy float32 arrays (linear values, rows top down), equal bit
for bit to the channels of the files `splat render` and `splat warp` write. Every call releases
the GIL while C++ runs and gives the same output for any `threads`. splat's errors raise
ValueError (FileNotFoundError for a missing file) with the command line's one-line message.

    import splat
    out = splat.render("scenes/bunny-text.json", mapping="forward", aovs=("weight",))
    out["color"]     # H x W x 3
    out["weight"]    # H x W
    out["stats"]     # the --stats-json dict
"""

import json as _json
import os as _os

import numpy as _np

try:
    from . import _splat
except ImportError as e:  # the package's folder without its extension: say what to do
    raise ImportError(
        "splat: the extension module _splat was not found beside " + __file__ +
        ": build the project (cmake --build build) and put build/python on PYTHONPATH") from e

__version__ = _splat.__version__

__all__ = ["render", "warp", "reference", "compare", "kernel_profile", "filters", "textures", "image_size", "run",
           "register_kernel", "read_exr_channels", "read_gaussians", "__version__"]


def _scene_args(scene):
    """(text or path, is_text, base folder) for the C++ side: a dict is the scene itself, its
    relative paths taken from the current folder; anything else is a scene file's path."""
    if isinstance(scene, dict):
        return _json.dumps(scene), True, _os.getcwd()
    return _os.fspath(scene), False, ""


def _sets(set):
    """{"camera.width": 160} -> ["camera.width=160"], the values as JSON (as --set takes them)."""
    if set is None:
        return []
    if isinstance(set, dict):
        return ["{}={}".format(k, v if isinstance(v, str) else _json.dumps(v)) for k, v in set.items()]
    return list(set)


def _path(path):
    """A path-like or None -> str ("" for None: not asked for)."""
    return "" if path is None else _os.fspath(path)


def _window(window):
    """(x0, y0, x1, y1) -> "x0,y0,x1,y1" for the C++ side; None -> "" (the whole image)."""
    if window is None:
        return ""
    values = list(window)
    if len(values) != 4:
        raise ValueError("window: give (x0, y0, x1, y1), four integers; got {!r}".format(window))
    return ",".join(str(int(v)) for v in values)


def render(scene=None, *, scene_from=None, mapping=None, filter=None, gaussian_filter=None, set=None, aovs=(),
           threads=0, window=None, output=None, stats_json=None):
    """Renders a scene (a path or a dict in the scene format) by its mapping or `mapping`
    ("backward", "forward"), with its filter or `filter` (a SPEC such as "jsinc:radius=3"); a
    Gaussian splat scene with its render.gaussian_filter or `gaussian_filter` ("mip", ...: that
    registry's names, which `filter` does not take). `scene_from` instead names a render's own file (EXR or PNG), whose metadata holds the scene
    it was made from (as --scene-from). `set` overrides keys by dotted path, as --set. Returns a
    dict: "color" H x W x 3, "alpha" H x W (coverage), each AOV asked for ("depth", "normal"
    H x W x 3, "alpha"; forward also "weight", "leakage", "count", "guarded"), and "stats".
    `window` (x0, y0, x1, y1) renders the pixels [x0, x1) x [y0, y1) of the camera's image alone,
    the same values as those pixels of the whole render (as --window). `output` also writes the
    file `splat render -o` writes (with its provenance and AOVs), `stats_json` the stats file."""
    if scene is None:
        text, is_text, base = "", False, ""
    else:
        text, is_text, base = _scene_args(scene)
    return _render(text, is_text, base, scene_from=scene_from, mapping=mapping, filter=filter,
                   gaussian_filter=gaussian_filter, set=set, aovs=aovs,
                   threads=threads, window=window, output=output, stats_json=stats_json)


def _render(text, is_text, base, *, scene_from=None, mapping=None, filter=None, gaussian_filter=None, set=None,
            aovs=(), threads=0, window=None, output=None, stats_json=None):
    """render() of a scene given as _scene_args gives it (splat.distributed's tasks send these)."""
    if isinstance(aovs, str):
        aovs = [a for a in aovs.split(",") if a]
    out = _splat.render(text, is_text, base, _path(scene_from), mapping or "", filter or "", gaussian_filter or "",
                        _sets(set), list(aovs), int(threads), _window(window), _path(output), _path(stats_json))
    out["stats"] = _json.loads(out["stats"])
    return out


def image_size(scene, *, set=None):
    """(width, height) of the camera's image of a scene, with the overrides `set`."""
    return tuple(_splat.image_size(*_scene_args(scene), _sets(set)))


def run(args):
    """Runs one command line in this process, as `splat batch` runs a job: `args` are the
    arguments after `splat` (["render", "scenes/a.json", "-o", "a.png"]). Returns (exit code,
    error): 0 and "" on success, else 1 (bad input) or 2 (bad usage) and the one-line message.
    `bench` is the executable's alone (it spawns the tool)."""
    code, error = _splat.run([str(a) for a in args])
    return int(code), error


def warp(image, homography=None, *, corners=None, size=None, filter="jsinc", address="border", mapping="backward",
         normalization="normalize", splat_support="footprint", threads=0, allow_horizon=False):
    """Warps `image` (H x W or H x W x C float32, C in 1..4, linear, used as stored) by the 3 x 3
    `homography` that maps output pixels to input pixels (centers at +0.5, y down), or by the one
    fitted to `corners` (where the input's top-left, top-right, bottom-right and bottom-left land
    in the output, four (x, y) pairs, as --corners), to `size` (W, H; default the input's).
    `splat_support` is the forward jsinc's (as --splat-support). Equal to `splat warp IN OUT
    --colorspace linear` of an EXR."""
    image = _np.ascontiguousarray(image, dtype=_np.float32)
    if (homography is None) == (corners is None):
        raise ValueError("warp: give exactly one of homography and corners")
    h = [] if homography is None else _np.asarray(homography, dtype=_np.float64)
    if homography is not None and h.shape != (3, 3):
        raise ValueError("homography: expected a 3 x 3 array, got shape {}".format(h.shape))
    c = [] if corners is None else _np.asarray(corners, dtype=_np.float64)
    if corners is not None and c.shape != (4, 2):
        raise ValueError("corners: expected 4 (x, y) pairs, got shape {}".format(c.shape))
    w_out, h_out = (0, 0) if size is None else (int(size[0]), int(size[1]))
    return _splat.warp(image, list(_np.ravel(h)), list(_np.ravel(c)), w_out, h_out, filter, address, mapping,
                       normalization, splat_support, int(threads), bool(allow_horizon))


def reference(scene, spp=16, *, set=None, pixel="gaussian", recon="catmull-rom", threads=0, window=None, output=None,
              stats_json=None):
    """The supersampled reference of a scene (`splat reference`): spp x spp stratified samples per
    pixel through the exact map. Returns "color", "alpha", "depth", "undersampled", "stats".
    `window`, `output` and `stats_json` as in render(). The reference of a warp is
    warp(image, ..., filter="supersample:n=16")."""
    text, is_text, base = _scene_args(scene)
    out = _splat.reference(text, is_text, base, _sets(set), int(spp), pixel, recon, int(threads), _window(window),
                           _path(output), _path(stats_json))
    out["stats"] = _json.loads(out["stats"])
    return out


def compare(a, b, *, scene=None, set=None, band_px=4, luma="709"):
    """Scores image `a` against the reference `b` (arrays H x W x 3 or 4) as `splat compare
    --json` does: MSE, PSNR and SSIM over all pixels, the interior and the band of `band_px`
    pixels around the boundaries (of the scene's coverage and depth when `scene` is given, else of
    an alpha channel), and "bins": the error by distance to them (the rows of --csv); "error" is
    the per-pixel error H x W (RMS over R, G, B: what --heatmap draws). `luma`: SSIM's weights,
    "709" or "601"."""
    a = _np.ascontiguousarray(a, dtype=_np.float32)
    b = _np.ascontiguousarray(b, dtype=_np.float32)
    if scene is None:
        text, is_text, base = "", False, ""
    else:
        text, is_text, base = _scene_args(scene)
    text, error = _splat.compare(a, b, text, is_text, base, _sets(set), float(band_px), str(luma))
    out = _json.loads(text)
    out["error"] = error
    return out


def kernel_profile(spec, n=129, *, jacobian=((1, 0), (0, 1))):
    """The kernel of the filter `spec` at the footprint `jacobian` (texels per pixel), sampled on
    an n x n grid over its support: "x", "y" (the grid's offsets in texels), "weights" (n x n),
    "profile" (the weights summed over y: the 1D curve the kernel study plots), "filter"."""
    j = _np.asarray(jacobian, dtype=_np.float64).ravel().tolist()
    return _splat.kernel_profile(spec, int(n), j)


def read_exr_channels(path, window=None):
    """Every channel of an EXR file, by name ("R", "G", "B", "A", "Z", "N.X", "weight", ...),
    each H x W float32: a render's or a warp's file as the command line wrote it. `window`
    (x0, y0, x1, y1) reads those pixels alone: of a tiled file (render_tiled's output) only the
    tiles that meet it, so a window of a gigapixel frame costs its own pixels."""
    w = [] if window is None else [int(v) for v in _window(window).split(",")]
    return _splat.read_exr_channels(_os.fspath(path), w)


def read_gaussians(path):
    """A Gaussian splat file (a 3DGS .ply or a .splat) as arrays, its values as the file means
    them: "position" N x 3, "scale" N x 3 (standard deviations: exp of the PLY's logs),
    "rotation" N x 4 (unit quaternions, w first), "opacity" N (the sigmoid of the PLY's logits),
    "sh" N x K x 3 (spherical harmonics, K = (degree + 1)^2, k = 0 the f_dc term; the PLY's
    channel-major f_rest reordered), "sh_degree", "format"."""
    return _splat.read_gaussians(_os.fspath(path))


def filters():
    """Every filter: name, help, parameters (name, default, help), mappings it supports."""
    return _json.loads(_splat.filters_json())


def textures():
    """Every procedural texture: name, help, parameters (name, default, help)."""
    return _json.loads(_splat.textures_json())


def register_kernel(name, profile, *, radius, shape="separable", samples=4097):
    """Registers a kernel under `name`, usable by that name as a filter in render, warp,
    reference, studies and sweeps, in both mappings. `profile` is a 1D array sampled uniformly on
    [0, radius] (texels at footprint 1; the first sample at 0, the last at the radius), or a
    callable that splat samples once at `samples` points. It is normalized to integral 1 and
    scaled by the Jacobian as `jsinc` ("separable") or along `jsinc-aniso`'s axes ("radial"), and
    read from a table: no Python runs per pixel."""
    if callable(profile):
        r = _np.linspace(0.0, float(radius), int(samples))
        values = _np.asarray([profile(float(x)) for x in r], dtype=_np.float64)
    else:
        values = _np.asarray(profile, dtype=_np.float64)
    if values.ndim != 1:
        raise ValueError("register_kernel: profile must be one-dimensional, got shape {}".format(values.shape))
    _splat.register_kernel(name, values.tolist(), float(radius), shape)
