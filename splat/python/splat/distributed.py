"""splat on a Dask cluster (Debian's python3-distributed): a frame split into windows across the
workers, and batch jobs across them. The workers need only the installed package (PYTHONPATH
holding splat, as for the client) and the scene's files at the same paths (a shared file system):
each task renders in its worker's process with the C++ module, nothing is sent but the scene's
path or JSON and the pixels back. docs/cluster.md shows a real cluster.

    from distributed import Client, LocalCluster
    import splat, splat.distributed
    with LocalCluster(n_workers=2, threads_per_worker=1) as cluster, Client(cluster) as client:
        out = splat.distributed.render_tiled("scenes/bunny-text.json", client, tile=512)
        # out["color"] is splat.render("scenes/bunny-text.json")["color"], byte for byte
"""

import json as _json
import os as _os
import threading as _threading
import time as _time

import numpy as _np

import splat as _splat

__all__ = ["tiles", "render_tiled", "map", "study"]


def tiles(width, height, tile=512):
    """The windows (x0, y0, x1, y1) of a width x height image cut into tile x tile squares, row by
    row (the last column and row narrower where the size is not a multiple)."""
    if int(tile) < 1:
        raise ValueError("tile: give a positive number of pixels, got {!r}".format(tile))
    tile = int(tile)
    return [(x, y, min(x + tile, width), min(y + tile, height))
            for y in range(0, height, tile) for x in range(0, width, tile)]


def _scene_for_workers(scene):
    """The scene as _scene_args gives it, a path made absolute: a worker's folder is not ours."""
    text, is_text, base = _splat._scene_args(scene)
    return (text, is_text, base) if is_text else (_os.path.abspath(text), False, "")


_heap_kept = False


def _keep_freed_memory():
    """Once per worker process: glibc's heap keeps what a render frees for the next one. Dask's
    nanny starts workers with MALLOC_TRIM_THRESHOLD_=65536, which also pins glibc's threshold for
    mmap at 128 KB, so every buffer of a tile's render came from the system and went back to it,
    its pages faulted in anew each time: bunny-text's 16 forward tiles of 512 took 13.0 s on one
    thread that way against 9.7 s with the heap kept (docs/cluster.md). A tile's buffers are its
    window's, so what the heap keeps is bounded by one tile's render."""
    global _heap_kept
    if _heap_kept:
        return
    _heap_kept = True
    try:
        import ctypes
        libc = ctypes.CDLL("libc.so.6")
    except OSError:  # not glibc: nothing to set
        return
    M_TRIM_THRESHOLD, M_MMAP_THRESHOLD = -1, -3
    libc.mallopt(M_TRIM_THRESHOLD, 256 << 20)
    libc.mallopt(M_MMAP_THRESHOLD, 64 << 20)


def _render_window(scene, window, kwargs):
    _keep_freed_memory()
    return window, _splat._render(*scene, window=window, **kwargs)


def render_tiled(scene, client, tile=512, output=None, **render_kwargs):
    """splat.render(scene, **render_kwargs) with the frame cut into tile x tile windows (tiles()),
    each rendered by a task on the cluster of `client` (a distributed.Client), and put back
    together: every array equals splat.render's byte for byte (a window's pixels are the whole
    render's: docs/cluster.md). "stats" holds each window's stats ("tiles", in tiles() order),
    "size" and "tile". A task's error is raised here, as splat.render raises it.

    With `output` (an .exr path), the frame is not held: each tile is written into a tiled
    OpenEXR file as its task finishes, so the client holds a tile or two whatever the frame's
    size. The file has the channels and provenance `splat render -o` gives an EXR of the whole
    frame, and appears under its name only when every tile is in. Returns the stats alone, with
    "output"."""
    for key in ("window", "output", "stats_json"):
        if key in render_kwargs:
            raise ValueError("render_tiled: `{}` is not a tile's; render a window with splat.render, "
                             "or give render_tiled's own output=".format(key))
    job = _scene_for_workers(scene)
    width, height = _splat._splat.image_size(*job, _splat._sets(render_kwargs.get("set")))
    windows = tiles(width, height, tile)
    if output is not None:
        return _render_into_file(job, client, windows, int(tile), _os.fspath(output), render_kwargs)
    start = _time.perf_counter()
    futures = [client.submit(_render_window, job, w, render_kwargs, pure=False) for w in windows]
    parts = client.gather(futures)
    out = {}
    for (x0, y0, x1, y1), part in parts:
        for key, value in part.items():
            if key == "stats":
                continue
            if key not in out:
                out[key] = _np.zeros((height, width) + value.shape[2:], dtype=value.dtype)
            out[key][y0:y1, x0:x1] = value
    out["stats"] = {"size": [width, height], "tile": int(tile), "tiles": [p["stats"] for _, p in parts],
                    "seconds": _time.perf_counter() - start}
    return out


def _render_into_file(job, client, windows, tile, output, render_kwargs):
    """render_tiled's tiles streamed into the tiled EXR `output` as they finish."""
    from distributed import as_completed
    start = _time.perf_counter()
    aovs = render_kwargs.get("aovs", ())
    if isinstance(aovs, str):
        aovs = [a for a in aovs.split(",") if a]
    # Opened (and checked) before any task runs: a bad output or scene costs no render.
    file = _splat._splat.TiledRenderFile(
        *job, render_kwargs.get("mapping") or "", render_kwargs.get("filter") or "",
        render_kwargs.get("gaussian_filter") or "", _splat._sets(render_kwargs.get("set")), list(aovs), output, tile)
    try:
        futures = [client.submit(_render_window, job, w, render_kwargs, pure=False) for w in windows]
        order = {f.key: k for k, f in enumerate(futures)}
        stats = [None] * len(futures)
        for future, (window, part) in as_completed(futures, with_results=True):
            file.write(window[0], window[1], part)
            stats[order[future.key]] = part["stats"]
            future.release()  # the worker drops the tile too
            del part
        futures = None
        file.finish()
    finally:
        file = None  # unfinished: the temporary file is removed, nothing is left under `output`
    return {"size": [windows[-1][2], windows[-1][3]], "tile": tile, "tiles": stats, "output": output,
            "seconds": _time.perf_counter() - start}


_folder_lock = _threading.Lock()


def _run_job(number, args, folder):
    # A job's relative paths are the client's folder's: the worker runs it there, one job at a
    # time in its process (the folder is the process's).
    _keep_freed_memory()
    with _folder_lock:
        before = _os.getcwd()
        start = _time.perf_counter()
        try:
            _os.chdir(folder)
            code, error = _splat.run(args)
        finally:
            _os.chdir(before)
    result = {"job": number, "exit": code, "seconds": _time.perf_counter() - start}
    if code != 0:
        result["error"] = error
    return result


def _read_jobs(path):
    """JOBS.jsonl as `splat batch` reads it: one JSON array of arguments a line, blank lines and
    lines starting with # skipped."""
    jobs = []
    with open(path) as f:
        for n, line in enumerate(f, 1):
            text = line.strip()
            if not text or text.startswith("#"):
                continue
            try:
                job = _json.loads(text)
            except ValueError as e:
                raise ValueError("{}:{}: not JSON: {}".format(path, n, e)) from None
            if not isinstance(job, list) or not job:
                raise ValueError("{}:{}: a job is a JSON array of a command's arguments, e.g. "
                                 "[\"render\", \"a.json\", \"-o\", \"a.png\"]".format(path, n))
            jobs.append(job)
    return jobs


def map(jobs, client, *, folder=None):
    """Runs batch jobs (the `splat batch` form: each a list of a command line's arguments, or the
    path of a JOBS.jsonl file of them) across the cluster of `client`, each as splat.run runs it,
    in `folder` (default: this process's), and returns their results in the jobs' order, as
    `splat batch` prints them: {"job": N, "exit": CODE, "seconds": S} with "error" when one
    failed. A failing job does not stop the others. Outputs are written by the workers: give
    paths on a file system they share."""
    if isinstance(jobs, (str, _os.PathLike)):
        jobs = _read_jobs(_os.fspath(jobs))
    jobs = [[a if isinstance(a, str) else _json.dumps(a) for a in job] for job in jobs]
    for k, job in enumerate(jobs, 1):
        if not job or job[0] in ("batch", "bench"):
            raise ValueError("job {}: {} cannot run as a job of map".format(k, job[0] if job else "an empty job"))
    folder = _os.path.abspath(folder or _os.getcwd())
    futures = [client.submit(_run_job, k, job, folder, pure=False) for k, job in enumerate(jobs, 1)]
    return client.gather(futures)


_SHARDED_STUDIES = ("boundary", "sweep", "zoom")


def study(args, client, *, shards=None, folder=None):
    """Runs a study (the arguments after `splat study`: ["boundary", "scene.json", "-o", "out",
    ...]) with its renders on the cluster of `client`: its shards (`--shard i/n`, `shards` of
    them, default twice the workers) as jobs of map(), then its merge (`--merge`) here, which
    writes the summary files a local run writes, byte for byte. boundary, sweep and zoom have
    shards; the output folder must be on a file system the workers share. Returns {"shards": map()'s
    results, "exit": the merge's exit code} (and "error" when it failed); a failed shard stops
    before the merge, its error raised as ValueError."""
    args = [a if isinstance(a, str) else _json.dumps(a) for a in args]
    if not args or args[0] not in _SHARDED_STUDIES:
        raise ValueError("study: {} has no shards to run on a cluster; give one of {} (or run it with "
                         "map([[\"study\", ...]]))".format(args[0] if args else "an empty command",
                                                            ", ".join(_SHARDED_STUDIES)))
    if "--shard" in args or "--merge" in args:
        raise ValueError("study: --shard and --merge are what it sets; give the study's own arguments")
    n = int(shards) if shards is not None else max(2, 2 * len(client.scheduler_info()["workers"]))
    if n < 1:
        raise ValueError("study: shards must be positive, got {}".format(shards))
    folder = _os.path.abspath(folder or _os.getcwd())
    results = map([["study"] + args + ["--shard", "{}/{}".format(i, n)] for i in range(n)], client, folder=folder)
    for r in results:
        if r["exit"] != 0:
            raise ValueError("study: shard {} of {}: {}".format(r["job"] - 1, n, r.get("error", "")))
    merged = _run_job(0, ["study"] + args + ["--merge"], folder)
    out = {"shards": results, "exit": merged["exit"], "seconds": merged["seconds"]}
    if "error" in merged:
        out["error"] = merged["error"]
    return out


def _main(argv=None):
    """python3 -m splat.distributed render SCENE -o big.exr [--scheduler tcp://HOST:8786] [--tile 512]"""
    import argparse
    import sys
    parser = argparse.ArgumentParser(
        prog="python3 -m splat.distributed",
        description="splat on a Dask cluster: a frame rendered by tiles into a tiled OpenEXR file")
    commands = parser.add_subparsers(dest="command", required=True)
    r = commands.add_parser("render", help="render SCENE's frame by tiles into a tiled EXR, holding a tile or two")
    r.add_argument("scene", help="a scene file (JSON), or a model splat render takes")
    r.add_argument("-o", "--output", required=True, help="the tiled OpenEXR file to write (.exr)")
    r.add_argument("--scheduler", help="a Dask scheduler's address (tcp://HOST:8786); none: a LocalCluster "
                                       "of one single-threaded worker process per core of this machine")
    r.add_argument("--tile", type=int, default=512, help="tile side in pixels (default 512)")
    r.add_argument("--workers", type=int, default=0, help="the LocalCluster's workers (default: the cores)")
    r.add_argument("--threads", type=int, default=None,
                   help="threads of each tile's render (default: 1 on a LocalCluster, else all the host's cores)")
    r.add_argument("--mapping", choices=("backward", "forward"))
    r.add_argument("--filter", help="a texture filter SPEC")
    r.add_argument("--gaussian-filter", help="a Gaussian scene's filter SPEC")
    r.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override a scene key (as splat render --set)")
    r.add_argument("--aov", action="append", default=[], help="an AOV channel to add (depth, normal, weight, ...)")
    st = commands.add_parser("study", help="a study's renders as shards on the cluster, then its merge here")
    st.add_argument("--scheduler", help="a Dask scheduler's address; none: a LocalCluster on this machine")
    st.add_argument("--workers", type=int, default=0, help="the LocalCluster's workers (default: the cores)")
    st.add_argument("--shards", type=int, default=None, help="shards (default: twice the workers)")
    st.add_argument("study", nargs=argparse.REMAINDER, help="the arguments of `splat study` (boundary SCENE -o DIR ...)")
    args = parser.parse_args(argv)
    from distributed import Client, LocalCluster
    cluster = None
    try:
        if args.scheduler:
            client = Client(args.scheduler)
        else:
            workers = args.workers or (_os.cpu_count() or 1)
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None)
            client = Client(cluster)
        if args.command == "study":
            with client:
                r = study(args.study, client, shards=args.shards)
            if r["exit"] != 0:
                print("splat: {}".format(r["error"]), file=sys.stderr)
            return r["exit"]
        threads = args.threads if args.threads is not None else (0 if args.scheduler else 1)
        with client:
            stats = render_tiled(args.scene, client, tile=args.tile, output=args.output, mapping=args.mapping,
                                 filter=args.filter, gaussian_filter=args.gaussian_filter, set=args.set,
                                 aovs=args.aov, threads=threads)
        print("{}: {}x{} in {} tiles of {} in {:.2f} s".format(args.output, stats["size"][0], stats["size"][1],
                                                             len(stats["tiles"]), args.tile, stats["seconds"]),
              file=sys.stderr)
        return 0
    except (ValueError, FileNotFoundError) as e:
        print("splat: {}".format(e), file=sys.stderr)
        return 1
    finally:
        if cluster is not None:
            cluster.close()


if __name__ == "__main__":
    raise SystemExit(_main())
