"""The Python module against the command line: the same arrays as its files, bit for bit; table
kernels against the built-in ones; errors; determinism. Run by ctest (label python) from a
temporary folder, with PYTHONPATH set to build/python and SPLAT_EXE, SPLAT_SOURCE_DIR set."""

import json
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import unittest

import numpy as np

import splat

SPLAT = os.environ["SPLAT_EXE"]
ROOT = os.environ["SPLAT_SOURCE_DIR"]
SMALL = {"camera.width": 96, "camera.height": 72}


def scene(name):
    return os.path.join(ROOT, "scenes", name + ".json")


def temp_folder(test):
    """A fresh folder, removed when `test` ends."""
    folder = tempfile.mkdtemp(prefix="splat-py-")
    test.addCleanup(shutil.rmtree, folder, True)
    return folder


def cli(*args):
    r = subprocess.run([SPLAT, *args], capture_output=True, text=True)
    if r.returncode != 0:
        raise AssertionError("splat {} failed: {}".format(" ".join(args), r.stderr))
    return r


class RenderEqualsCli(unittest.TestCase):
    def setUp(self):
        self.dir = temp_folder(self)

    def check_render(self, name, mapping, aovs):
        out = os.path.join(self.dir, name + "-" + mapping + ".exr")
        sets = sum((["--set", "{}={}".format(k, v)] for k, v in SMALL.items()), [])
        cli("render", scene(name), "--mapping", mapping, "--aov", ",".join(aovs), "-o", out, "--quiet", *sets)
        ch = splat.read_exr_channels(out)
        r = splat.render(scene(name), mapping=mapping, set=SMALL, aovs=aovs)
        for k, c in enumerate("RGB"):
            self.assertTrue(np.array_equal(r["color"][..., k], ch[c]), c)
        self.assertTrue(np.array_equal(r["alpha"], ch["A"]))
        self.assertEqual(r["color"].dtype, np.float32)
        self.assertEqual(r["color"].shape, (72, 96, 3))
        names = {"depth": ["Z"], "weight": ["weight"], "leakage": ["leakage"], "count": ["count"],
                 "normal": ["N.X", "N.Y", "N.Z"]}
        for a in aovs:
            if a == "normal":
                for k, c in enumerate(names[a]):
                    self.assertTrue(np.array_equal(r["normal"][..., k], ch[c]), c)
            elif a != "alpha":
                self.assertTrue(np.array_equal(r[a], ch[names[a][0]], equal_nan=True), a)
        self.assertEqual(r["stats"]["mapping"] if "mapping" in r["stats"] else mapping, mapping)
        return r

    def test_backward_render_is_the_cli_exr(self):
        self.check_render("bunny-text", "backward", ["depth", "normal"])

    def test_forward_render_is_the_cli_exr(self):
        r = self.check_render("torus-checker", "forward", ["depth", "weight", "leakage", "count"])
        self.assertGreater(float(r["weight"].max()), 0.5)

    def test_scene_as_a_dict_renders_as_its_file(self):
        with open(scene("plane-checker")) as f:
            d = json.load(f)
        a = splat.render(d, set=SMALL)
        b = splat.render(scene("plane-checker"), set=SMALL)
        self.assertTrue(np.array_equal(a["color"], b["color"]))

    def test_output_is_the_cli_file_byte_for_byte(self):
        # One job writes both: the same pixels, provenance, AOVs and stats keys.
        sets = sum((["--set", "{}={}".format(k, v)] for k, v in SMALL.items()), [])
        for ext in ("exr", "png"):
            with self.subTest(ext=ext):
                cli_out, py_out = (os.path.join(self.dir, "{}.{}".format(n, ext)) for n in ("cli", "py"))
                cli("render", scene("occlusion"), "--mapping", "forward", "--aov", "depth,weight", "-o", cli_out,
                    "--stats-json", cli_out + ".json", "--quiet", *sets)
                r = splat.render(scene("occlusion"), mapping="forward", set=SMALL, aovs=("depth", "weight"),
                                 output=py_out, stats_json=py_out + ".json")
                with open(cli_out, "rb") as a, open(py_out, "rb") as b:
                    self.assertEqual(a.read(), b.read())
                if ext == "png":
                    for aov in ("depth", "weight"):
                        with open(os.path.join(self.dir, "cli.{}.png".format(aov)), "rb") as a, \
                                open(os.path.join(self.dir, "py.{}.png".format(aov)), "rb") as b:
                            self.assertEqual(a.read(), b.read(), aov)
                with open(cli_out + ".json") as a, open(py_out + ".json") as b:
                    theirs, mine = json.load(a), json.load(b)
                self.assertEqual(sorted(theirs), sorted(mine))
                self.assertEqual(mine["output"], py_out)
                self.assertEqual(r["stats"]["output"], py_out)
                # And the scene a render's file names renders again from it, as --scene-from.
                again = splat.render(scene_from=py_out)
                self.assertTrue(np.array_equal(again["color"], r["color"]))

    def test_any_thread_count_gives_the_same_arrays(self):
        a = splat.render(scene("occlusion"), mapping="forward", set=SMALL, aovs=("weight",), threads=1)
        b = splat.render(scene("occlusion"), mapping="forward", set=SMALL, aovs=("weight",), threads=2)
        self.assertTrue(np.array_equal(a["color"], b["color"]))
        self.assertTrue(np.array_equal(a["weight"], b["weight"]))


class WarpEqualsCli(unittest.TestCase):
    def setUp(self):
        self.dir = temp_folder(self)
        self.input = os.path.join(self.dir, "in.exr")
        cli("texture", "zoneplate:size=[128,96]", "-o", self.input)
        ch = splat.read_exr_channels(self.input)
        self.image = np.stack([ch["R"], ch["G"], ch["B"]], axis=-1)
        self.h = np.array([[1.7, 0.3, 5.0], [-0.2, 1.4, 3.0], [0.001, 0.002, 1.0]])

    def test_warp_is_the_cli_warp(self):
        for mapping, flt in (("backward", "jsinc"), ("backward", "ewa"), ("forward", "jsinc-aniso")):
            with self.subTest(mapping=mapping, filter=flt):
                out = os.path.join(self.dir, "out.exr")
                cli("warp", self.input, out, "--homography", " ".join(str(v) for v in self.h.ravel()),
                    "--size", "80x60", "--filter", flt, "--mapping", mapping, "--colorspace", "linear")
                ch = splat.read_exr_channels(out)
                w = splat.warp(self.image, self.h, size=(80, 60), filter=flt, mapping=mapping)
                self.assertEqual(w.shape, (60, 80, 3))
                for k, c in enumerate("RGB"):
                    self.assertTrue(np.array_equal(w[..., k], ch[c]), c)

    def test_corners_and_splat_support_as_the_cli(self):
        corners = [(0, 0), (80, 0), (80, 8), (0, 60)]  # anisotropic enough for the support to matter
        out = os.path.join(self.dir, "c.exr")
        cli("warp", self.input, out, "--corners", " ".join("{},{}".format(x, y) for x, y in corners), "--size",
            "80x60", "--filter", "jsinc", "--mapping", "forward", "--splat-support", "kernel", "--colorspace", "linear")
        w = splat.warp(self.image, corners=corners, size=(80, 60), filter="jsinc", mapping="forward",
                       splat_support="kernel")
        self.assertTrue(np.array_equal(w[..., 0], splat.read_exr_channels(out)["R"]))
        footprint = splat.warp(self.image, corners=corners, size=(80, 60), filter="jsinc", mapping="forward")
        self.assertFalse(np.array_equal(w, footprint))  # the option reaches the splatter
        # A misspelt policy is refused, not read as the default.
        with self.assertRaisesRegex(ValueError, r"^splat_support: unknown splat support 'kernal' \(valid: footprint, "
                                                r"kernel\)$"):
            splat.warp(self.image, corners=corners, mapping="forward", splat_support="kernal")

    def test_gray_and_rgba_keep_their_channels(self):
        gray = self.image[..., 0].copy()
        self.assertEqual(splat.warp(gray, np.eye(3)).shape, gray.shape)
        # jsinc interpolates: the identity gives the image back (to a rounding of the normalization)
        self.assertLessEqual(float(np.abs(splat.warp(gray, np.eye(3), filter="jsinc") - gray).max()), 2.5e-7)
        rgba = np.concatenate([self.image, np.ones_like(gray)[..., None]], axis=-1)
        self.assertEqual(splat.warp(rgba, np.eye(3)).shape, rgba.shape)


class TableKernels(unittest.TestCase):
    """A Lanczos-3 profile registered from Python against jsinc: table accuracy, <= 2e-3."""

    @classmethod
    def setUpClass(cls):
        def lanczos3(x):
            return float(np.sinc(x) * np.sinc(x / 3))
        splat.register_kernel("py-lanczos3", lanczos3, radius=3)  # a callable, sampled 4097 times
        r = np.linspace(0, 3, 3001)
        splat.register_kernel("py-lanczos3-array", np.sinc(r) * np.sinc(r / 3), radius=3)

    def test_registered_kernel_is_a_filter_of_both_mappings(self):
        f = {e["name"]: e for e in splat.filters()}
        self.assertEqual(f["py-lanczos3"]["mappings"], ["backward", "forward"])

    def test_lanczos3_profile_warps_as_jsinc(self):
        img = np.random.default_rng(3).random((64, 64, 3)).astype(np.float32)
        h = np.array([[2.3, 0.4, 1.0], [-0.3, 1.9, 2.0], [0.002, 0.001, 1.0]])
        for mapping in ("backward", "forward"):
            a = splat.warp(img, h, size=(40, 40), filter="jsinc", mapping=mapping)
            for name in ("py-lanczos3", "py-lanczos3-array"):
                b = splat.warp(img, h, size=(40, 40), filter=name, mapping=mapping)
                self.assertLessEqual(float(np.abs(a - b).max()), 2e-3, (mapping, name))

    def test_lanczos3_profile_renders_forward_as_jsinc(self):
        a = splat.render(scene("torus-checker"), mapping="forward", filter="jsinc", set=SMALL)
        b = splat.render(scene("torus-checker"), mapping="forward", filter="py-lanczos3", set=SMALL)
        self.assertLessEqual(float(np.abs(a["color"] - b["color"]).max()), 2e-3)

    def test_the_cli_reads_a_profile_file(self):
        d = temp_folder(self)
        r = np.linspace(0, 3, 3001)
        with open(os.path.join(d, "k.txt"), "w") as f:
            f.write("# Lanczos-3\n" + "\n".join(repr(float(v)) for v in np.sinc(r) * np.sinc(r / 3)) + "\n")
        cli("texture", "checker:size=[64,64]", "-o", os.path.join(d, "in.exr"))
        for flt in ("jsinc", "table:file=k.txt,radius=3,shape=separable"):
            subprocess.run([SPLAT, "warp", "in.exr", flt.split(":")[0] + ".exr", "--homography", "1.5 0.2 0 0.1 1.3 0 0 0 1",
                            "--filter", flt], cwd=d, check=True)
        a, b = (splat.read_exr_channels(os.path.join(d, n)) for n in ("jsinc.exr", "table.exr"))
        self.assertLessEqual(float(np.abs(a["R"] - b["R"]).max()), 2e-3)

    def test_radial_kernel_integrates_to_one(self):
        splat.register_kernel("py-disc", lambda r: 1.0, radius=1.5, shape="radial")
        flat = np.full((32, 32), 0.25, np.float32)
        out = splat.warp(flat, np.diag([2.5, 2.5, 1.0]), size=(8, 8), filter="py-disc", address="clamp")
        self.assertLessEqual(float(np.abs(out - 0.25).max()), 1e-5)

    def test_bad_profiles_are_value_errors(self):
        with self.assertRaisesRegex(ValueError, "at least 2 samples"):
            splat.register_kernel("bad", [1.0], radius=2)
        with self.assertRaisesRegex(ValueError, "not positive"):
            splat.register_kernel("bad", [0.0, 0.0, 0.0], radius=2)
        with self.assertRaisesRegex(ValueError, "built-in filter"):
            splat.register_kernel("jsinc", [1.0, 0.0], radius=2)
        with self.assertRaisesRegex(ValueError, "unknown kernel shape 'round'"):
            splat.register_kernel("bad", [1.0, 0.0], radius=2, shape="round")


class ErrorsAndApi(unittest.TestCase):
    def test_missing_scene_is_file_not_found_with_the_cli_message(self):
        with self.assertRaises(FileNotFoundError) as e:
            splat.render("/nowhere/scene.json")
        self.assertEqual(str(e.exception), "/nowhere/scene.json: no such file")

    def test_bad_values_are_value_errors_of_one_line(self):
        for call, text in ((lambda: splat.render(scene("plane-checker"), filter="jsnc"), "did you mean 'jsinc'"),
                           (lambda: splat.render(scene("plane-checker"), set={"camera.width": "wide"}), "--set"),
                           (lambda: splat.render(scene("plane-checker"), aovs=("weight",)), "forward"),
                           (lambda: splat.warp(np.zeros((4, 4, 5), np.float32), np.eye(3)), "1 to 4 channels"),
                           (lambda: splat.warp(np.zeros((4, 4), np.float32), np.eye(2)), "3 x 3")):
            with self.subTest(text=text):
                with self.assertRaises(ValueError) as e:
                    call()
                self.assertIn(text, str(e.exception))
                self.assertNotIn("\n", str(e.exception))

    def test_filters_and_textures_list_the_registries(self):
        f = {e["name"]: e for e in splat.filters()}
        self.assertEqual(f["jsinc"]["mappings"], ["backward", "forward"])
        self.assertEqual(f["trilinear"]["mappings"], ["backward"])
        jsinc = {p["name"]: p for p in f["jsinc"]["parameters"]}
        self.assertEqual(jsinc["radius"]["default"], 3)
        self.assertEqual(jsinc["radius"]["range"], [0.5, 16])
        self.assertEqual(jsinc["window"]["choices"], ["lanczos", "hann", "kaiser", "none"])
        t = {e["name"] for e in splat.textures()}
        self.assertTrue({"checker", "zoneplate", "text"} <= t)
        self.assertRegex(splat.__version__, r"^\d+\.\d+\.\d+$")

    def test_kernel_profile_integrates_to_one(self):
        p = splat.kernel_profile("jsinc", n=601)
        dx = float(p["x"][1] - p["x"][0])
        self.assertAlmostEqual(float(p["profile"].sum()) * dx, 1.0, delta=2e-3)
        self.assertAlmostEqual(float(p["x"][-1]), 3.0, places=5)

    def test_reference_and_compare_give_the_cli_numbers(self):
        d = temp_folder(self)
        sets = sum((["--set", "{}={}".format(k, v)] for k, v in SMALL.items()), [])
        s = scene("occlusion")
        cli("reference", s, "--spp", "4", "-o", d + "/ref.exr", "--quiet", *sets)
        cli("render", s, "--mapping", "forward", "-o", d + "/fwd.exr", "--quiet", *sets)
        ref = splat.reference(s, spp=4, set=SMALL)
        ch = splat.read_exr_channels(d + "/ref.exr")
        for k, c in enumerate("RGB"):
            self.assertTrue(np.array_equal(ref["color"][..., k], ch[c]), c)
        splat.reference(s, spp=4, set=SMALL, output=d + "/py-ref.exr")
        with open(d + "/ref.exr", "rb") as a, open(d + "/py-ref.exr", "rb") as b:
            self.assertEqual(a.read(), b.read())
        fwd = splat.render(s, mapping="forward", set=SMALL)
        for luma in ("709", "601"):
            mine = splat.compare(fwd["color"], ref["color"], scene=s, set=SMALL, luma=luma)
            theirs = json.loads(cli("compare", d + "/fwd.exr", d + "/ref.exr", "--scene", s, "--json", "--luma", luma,
                                    *sets).stdout)
            for region in ("all", "interior", "boundary"):
                for key in ("pixels", "mse", "psnr_db", "ssim"):
                    self.assertEqual(mine[region][key], theirs[region][key], (luma, region, key))
            self.assertEqual(mine["luma"], theirs["luma"])
            self.assertEqual(mine["boundary_source"], theirs["boundary_source"])
            self.assertEqual(mine["bins"], theirs["bins"])
            self.assertEqual(mine["error"].shape, ref["alpha"].shape)
            self.assertTrue(mine["has_boundary"])
        self.assertNotEqual(splat.compare(fwd["color"], ref["color"], luma="601")["all"]["ssim"],
                            splat.compare(fwd["color"], ref["color"])["all"]["ssim"])

    def test_the_gil_is_released_while_cpp_runs(self):
        done = threading.Event()
        result = {}

        def work():
            result["r"] = splat.render(scene("bunny-text"), set={"camera.width": 320, "camera.height": 240})
            done.set()

        t = threading.Thread(target=work)
        t.start()
        spins = 0
        while not done.is_set():
            spins += 1  # Python runs here only while the render does not hold the GIL
        t.join()
        self.assertGreater(spins, 10000)
        self.assertEqual(result["r"]["color"].shape, (240, 320, 3))


class Examples(unittest.TestCase):
    """The examples of examples/python run end to end and say what they measured."""

    def run_example(self, *args):
        env = dict(os.environ)
        r = subprocess.run([sys.executable, *args], capture_output=True, text=True, env=env,
                           cwd=temp_folder(self))
        self.assertEqual(r.returncode, 0, r.stderr)
        return r.stdout

    def test_kernel_experiment(self):
        png = os.path.join(temp_folder(self), "k.png")
        out = self.run_example(os.path.join(ROOT, "examples/python/kernel_experiment.py"), png)
        rows = {tuple(l.split(" | ")[0:2]): l for l in out.splitlines() if l.startswith("| ")}
        self.assertIn(("| jsinc", "0"), rows)
        self.assertIn(("| jinc-lanczos3", "30"), rows)
        # The radial kernel's residual at 0.6 cycles per pixel is the same at 0 and 30 degrees.
        r0 = float(rows[("| jinc-lanczos3", "0")].split(" | ")[3].split()[0])
        r30 = float(rows[("| jinc-lanczos3", "30")].split(" | ")[3].split()[0])
        self.assertAlmostEqual(r0, r30, delta=0.01)
        self.assertGreater(os.path.getsize(png), 10000)

    def test_peer_gratings(self):
        # The two cases where the separable kernels lose cells, against oiiotool and ImageMagick.
        png = os.path.join(temp_folder(self), "g.png")
        out = self.run_example(os.path.join(ROOT, "examples/python/peer_gratings.py"), "--quick", png)
        self.assertIn("jinc: 14 of 14 cells won", out)
        self.assertIn("jsinc-aniso: 11 of 14 cells won", out)
        row = [l for l in out.splitlines() if l.startswith("| minify 2, 30 deg | jsinc-aniso |")][0]
        self.assertEqual(row.split(" | ")[6], "0.428*")  # the residual at 0.6: aliased
        self.assertGreater(os.path.getsize(png), 10000)

    def test_scan_cloud(self):
        # A scan-like cloud with its own normals and point sizes, splatted through the module.
        folder = temp_folder(self)
        ply = os.path.join(folder, "scan.ply")
        out = self.run_example(os.path.join(ROOT, "examples/python/scan_cloud.py"), ply, "20000")
        self.assertIn("20000 points", out)
        scene = os.path.join(folder, "scan.json")
        with open(scene, "w") as f:
            json.dump({"camera": {"eye": [0.45, 0.5, 3.9], "target": [0.02, -0.06, 0], "width": 128, "height": 128},
                       "objects": [{"points": {"file": ply}}]}, f)
        r = splat.render(scene, mapping="forward", aovs=("weight",))
        covered = r["weight"] > 0.5
        self.assertGreater(covered.mean(), 0.2)  # the bunny fills a fifth of the frame and more
        self.assertLess(abs(float(np.median(r["weight"][covered])) - 1), 0.2)  # weights about 1

    def test_every_scale(self):
        # The magnification series, quick: a 16^2 and a 256^2 checker, forward against backward.
        png = os.path.join(temp_folder(self), "e.png")
        out = self.run_example(os.path.join(ROOT, "examples/python/every_scale.py"), png, "--quick")
        rows = [l.split(" | ") for l in out.splitlines() if l.startswith("| 16^2") or l.startswith("| 256^2")]
        self.assertEqual(len(rows), 2)
        for r in rows:
            self.assertGreaterEqual(float(r[2].split()[0]), 40)  # dB inside
            self.assertLess(float(r[3].rstrip("%")), 0.1)  # % of the image painted past 4 px
        self.assertGreater(os.path.getsize(png), 10000)

    def test_model_files(self):
        # Five model files rendered alone (the montage of docs/scene-format.md), quick: each framed.
        folder = temp_folder(self)
        png = os.path.join(folder, "m.png")
        out = self.run_example(os.path.join(ROOT, "examples/python/model_files.py"), folder, png, "--quick")
        rows = [l.split(" | ") for l in out.splitlines() if l.startswith("| ") and "%" in l]
        self.assertGreaterEqual(len(rows), 8)  # box, colored, part, strip (and the bunny) x 2 mappings
        for r in rows:
            share = float(r[2].rstrip("% |"))
            self.assertGreater(share, 10, r)
            self.assertLess(share, 70, r)
        self.assertGreater(os.path.getsize(png), 10000)

    def test_boundary_study(self):
        png = os.path.join(temp_folder(self), "b.png")
        out = self.run_example(os.path.join(ROOT, "examples/python/boundary_study.py"), scene("occlusion"), png)
        psnr = {l.split()[0]: [float(w) for w in l.replace("dB,", "").split() if w.replace(".", "").isdigit()]
                for l in out.splitlines() if "PSNR" in l}
        # all, interior, boundary: the forward's error lives in the band, where it leaks weight.
        self.assertLess(psnr["forward"][2] + 3, psnr["forward"][1])
        self.assertGreater(os.path.getsize(png), 10000)


class OptionParity(unittest.TestCase):
    """Every option of `splat render`, `warp`, `reference` and `compare` has its keyword in
    splat.render, warp, reference and compare, or a stated reason it has none; an option added to
    the CLI alone fails here."""

    RENDER = {"scene": "scene", "--scene-from": "scene_from", "--mapping": "mapping", "--filter": "filter",
              "--gaussian-filter": "gaussian_filter",
              "--set": "set", "--aov": "aovs", "--window": "window", "--threads": "threads", "-o": "output",
              "--output": "output", "--stats-json": "stats_json"}
    RENDER_NONE = {"--quiet": "a call shows no progress", "--camera-index": "set=[\"camera.index=N\"]", "-h": "",
                   "--help": ""}
    REFERENCE = {"input": "scene", "--spp": "spp", "--pixel": "pixel", "--recon": "recon", "--set": "set",
                 "--window": "window", "--threads": "threads", "-o": "output", "--output": "output",
                 "--stats-json": "stats_json"}
    REFERENCE_NONE = {name: "a warp's reference is warp(image, filter='supersample:n=N')" for name in
                      ("--homography", "--corners", "--size", "--address", "--colorspace", "--allow-horizon")}
    REFERENCE_NONE.update({"--quiet": "a call shows no progress", "-h": "", "--help": ""})
    COMPARE = {"a": "a", "b": "b", "--scene": "scene", "--set": "set", "--band": "band_px", "--luma": "luma"}
    COMPARE_NONE = {"--mask": "every region is returned", "--json": "the dict is returned",
                    "--space": "arrays are compared as given (encode them first for srgb)",
                    "--csv": "returned as out['bins']", "--heatmap": "returned as out['error'] (H x W)",
                    "--heat-max": "out['error'] is not scaled",
                    "-h": "", "--help": ""}
    WARP = {"input": "image", "--homography": "homography", "--corners": "corners", "--size": "size",
            "--mapping": "mapping", "--normalization": "normalization", "--splat-support": "splat_support",
            "--filter": "filter", "--address": "address", "--threads": "threads", "--allow-horizon": "allow_horizon"}
    WARP_NONE = {"output": "the array is returned", "--colorspace": "an array is used as stored (linear)",
                 "--stats-json": "the array alone is returned", "-h": "", "--help": ""}

    def cli_options(self, command):
        """The positionals and options `splat COMMAND --help` lists (CLI11's layout)."""
        names, section = set(), ""
        for line in cli(command, "--help").stdout.splitlines():
            if line and not line.startswith(" "):
                section = line.strip()
            elif line.startswith("  ") and not line.startswith("   "):
                first = line.split()[0]
                if section == "Positionals:":
                    names.add(first)
                elif section == "Options:":
                    names.update(n for n in first.split(",") if n.startswith("-"))
        return names

    def check(self, command, function, mapped, exempt):
        import inspect
        params = set(inspect.signature(function).parameters)
        names = self.cli_options(command)
        self.assertTrue(names, command)
        for name in names:
            with self.subTest(command=command, option=name):
                self.assertTrue(name in mapped or name in exempt, "no keyword for {} {}".format(command, name))
                if name in mapped:
                    self.assertIn(mapped[name], params)

    def test_render(self):
        self.check("render", splat.render, self.RENDER, self.RENDER_NONE)

    def test_warp(self):
        self.check("warp", splat.warp, self.WARP, self.WARP_NONE)

    def test_reference(self):
        self.check("reference", splat.reference, self.REFERENCE, self.REFERENCE_NONE)

    def test_compare(self):
        self.check("compare", splat.compare, self.COMPARE, self.COMPARE_NONE)


class Gaussians(unittest.TestCase):
    """read_gaussians against the 3DGS PLY's conventions decoded here in numpy: channel-major
    f_rest, opacity logits, log scales, w-first quaternions normalized."""

    def test_read_gaussians_decodes_a_3dgs_ply(self):
        rng = np.random.default_rng(7)
        n, degree = 6, 2
        k = (degree + 1) ** 2
        names = ["x", "y", "z", "nx", "ny", "nz", "f_dc_0", "f_dc_1", "f_dc_2"]
        names += ["f_rest_{}".format(i) for i in range(3 * (k - 1))]
        names += ["opacity", "scale_0", "scale_1", "scale_2", "rot_0", "rot_1", "rot_2", "rot_3"]
        values = rng.normal(size=(n, len(names))).astype(np.float32)
        path = os.path.join(temp_folder(self), "g.ply")
        with open(path, "wb") as f:
            f.write(("ply\nformat binary_little_endian 1.0\nelement vertex {}\n".format(n) +
                     "".join("property float {}\n".format(p) for p in names) + "end_header\n").encode())
            f.write(values.astype("<f4").tobytes())
        g = splat.read_gaussians(path)
        col = {name: values[:, i] for i, name in enumerate(names)}
        self.assertEqual(g["sh_degree"], degree)
        self.assertEqual(g["format"], "ply binary_little_endian")
        np.testing.assert_array_equal(g["position"], np.stack([col["x"], col["y"], col["z"]], axis=1))
        np.testing.assert_allclose(g["opacity"], 1 / (1 + np.exp(-col["opacity"].astype(np.float64))), rtol=1e-6)
        np.testing.assert_allclose(g["scale"], np.exp(np.stack([col["scale_%d" % a] for a in range(3)], 1)),
                                   rtol=1e-6)
        q = np.stack([col["rot_%d" % a] for a in range(4)], 1).astype(np.float64)
        np.testing.assert_allclose(g["rotation"], q / np.linalg.norm(q, axis=1, keepdims=True), atol=1e-6)
        rest = np.stack([col["f_rest_%d" % i] for i in range(3 * (k - 1))], 1).reshape(n, 3, k - 1)
        sh = np.concatenate([np.stack([col["f_dc_%d" % c] for c in range(3)], 1)[:, None, :],
                             rest.transpose(0, 2, 1)], axis=1)  # channel-major to N x K x 3
        np.testing.assert_array_equal(g["sh"], sh)
        with self.assertRaisesRegex(ValueError, r"g\.ply: the vertex element has no property 'opacity'"):
            with open(path, "rb") as f:
                data = f.read().replace(b"property float opacity\n", b"")
            with open(path, "wb") as f:
                f.write(data)
            splat.read_gaussians(path)


def gaussian_scene(folder, n=40, degree=3, seed=3):
    """A small random 3DGS PLY in `folder` and a scene (dict) of it, moved by a transform; with
    the file's raw columns by name."""
    rng = np.random.default_rng(seed)
    k = (degree + 1) ** 2
    names = ["x", "y", "z", "nx", "ny", "nz", "f_dc_0", "f_dc_1", "f_dc_2"]
    names += ["f_rest_%d" % i for i in range(3 * (k - 1))]
    names += ["opacity", "scale_0", "scale_1", "scale_2", "rot_0", "rot_1", "rot_2", "rot_3"]
    v = np.zeros((n, len(names)), np.float32)
    v[:, 0:3] = rng.uniform(-0.6, 0.6, (n, 3))
    v[:, 6:9] = rng.normal(0, 1, (n, 3))
    v[:, 9:9 + 3 * (k - 1)] = rng.normal(0, 0.3, (n, 3 * (k - 1)))
    c = {name: i for i, name in enumerate(names)}
    v[:, c["opacity"]] = rng.normal(1, 1.5, n)
    v[:, c["scale_0"]:c["scale_0"] + 3] = rng.uniform(-6, -1.8, (n, 3))  # some far below a pixel
    v[:, c["rot_0"]:c["rot_0"] + 4] = rng.normal(0, 1, (n, 4))
    path = os.path.join(folder, "g.ply")
    with open(path, "wb") as f:
        f.write(("ply\nformat binary_little_endian 1.0\nelement vertex {}\n".format(n) +
                 "".join("property float {}\n".format(p) for p in names) + "end_header\n").encode())
        f.write(v.astype("<f4").tobytes())
    scene = {"version": 1, "camera": {"eye": [0.3, 0.4, 2.2], "target": [0, 0, 0], "width": 64, "height": 48,
                                      "fov_y_deg": 40},
             "background": [0.1, 0.2, 0.3],
             "objects": [{"gaussians": {"file": path},
                          "transform": {"rotate_deg": [10, 20, -5], "scale": 1.2, "translate": [0.05, 0, 0]}}]}
    return scene, {name: v[:, i].astype(np.float64) for i, name in enumerate(names)}, degree


def numpy_gaussians(scene, col, degree, kind, variance, compensate, samples=1, colmap=None, model="affine"):
    """The image formation of render_gaussians.hpp, written again from its equations: the test's
    independent implementation (float64, per pixel), on the affine model (3DGS's splat) or the ray
    model (each ray's integral, the filter's variance as the pixel's preimage along it). With `colmap` (a cameras.json camera of 3DGS:
    camera-to-world `rotation` rows and `position` in COLMAP's frame, x right, y down, z forward,
    `fx`, `fy`, `width`, `height`) the projection is 3DGS's own from that camera instead of the
    scene's: t = R^T (p - position), pixel = (fx tx / tz, fy ty / tz) + (W, H) / 2 (3DGS's pixel i
    is centred at i, splat's at i + 1/2), J = [[fx / tz, 0, -fx tx / tz^2], [0, fy / tz, -fy ty /
    tz^2]] R^T as computeCov2D has it, Gaussians nearer than 0.2 culled."""
    cam = scene["camera"]
    if colmap is not None:
        assert model == "affine"
        cam = {"eye": colmap["position"], "target": [0, 0, 0], "fov_y_deg": 40, "width": colmap["width"],
               "height": colmap["height"]}
    w, h = cam["width"], cam["height"]
    eye, target, up = np.array(cam["eye"], float), np.array(cam["target"], float), np.array([0, 1, 0.0])
    back = -(target - eye) / np.linalg.norm(target - eye)
    right = np.cross(up, back)
    right /= np.linalg.norm(right)
    R = np.stack([right, np.cross(back, right), back])
    f = 0.5 * h / np.tan(np.radians(cam["fov_y_deg"]) / 2)
    cx, cy = w / 2, h / 2
    t = scene["objects"][0]["transform"]
    ax, ay, az = np.radians(t["rotate_deg"])
    Rx = np.array([[1, 0, 0], [0, np.cos(ax), -np.sin(ax)], [0, np.sin(ax), np.cos(ax)]])
    Ry = np.array([[np.cos(ay), 0, np.sin(ay)], [0, 1, 0], [-np.sin(ay), 0, np.cos(ay)]])
    Rz = np.array([[np.cos(az), -np.sin(az), 0], [np.sin(az), np.cos(az), 0], [0, 0, 1]])
    Rt, s, tr = Rz @ Ry @ Rx, t["scale"], np.array(t["translate"])

    def proj_jacobian(p):  # D pi at the world point p
        q = R @ (p - eye)
        d = -q[2]
        return np.array([[f / d, 0, f * q[0] / d ** 2], [0, -f / d, -f * q[1] / d ** 2]]) @ R

    C0, C1 = 0.28209479177387814, 0.4886025119029199
    C2 = [1.0925484305920792, -1.0925484305920792, 0.31539156525252005, -1.0925484305920792, 0.5462742152960396]
    C3 = [-0.5900435899266435, 2.890611442640554, -0.4570457994644658, 0.3731763325901154, -0.4570457994644658,
          1.445305721320277, -0.5900435899266435]
    k = (degree + 1) ** 2
    gs = []
    for i in range(len(col["x"])):
        mean = Rt @ (s * np.array([col["x"][i], col["y"][i], col["z"][i]])) + tr
        q = R @ (mean - eye)
        d = -q[2]
        qw, qx, qy, qz = (col["rot_%d" % a][i] for a in range(4))
        nq = np.sqrt(qw * qw + qx * qx + qy * qy + qz * qz)
        qw, qx, qy, qz = qw / nq, qx / nq, qy / nq, qz / nq
        Rq = np.array([[1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qw * qz), 2 * (qx * qz + qw * qy)],
                       [2 * (qx * qy + qw * qz), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qw * qx)],
                       [2 * (qx * qz - qw * qy), 2 * (qy * qz + qw * qx), 1 - 2 * (qx * qx + qy * qy)]])
        M = Rt @ Rq
        sc = np.exp([col["scale_%d" % a][i] for a in range(3)]) * abs(s)
        cov3 = M @ np.diag(sc ** 2) @ M.T
        if colmap is None:
            lim_x, lim_y = 1.3 * cx / f, 1.3 * cy / f
            tx, ty = np.clip(q[0] / d, -lim_x, lim_x) * d, np.clip(q[1] / d, -lim_y, lim_y) * d
            J = np.array([[f / d, 0, f * tx / d ** 2], [0, -f / d, -f * ty / d ** 2]]) @ R
            m2 = np.array([cx + f * q[0] / d, cy - f * q[1] / d])
        else:
            fx, fy, W2C = colmap["fx"], colmap["fy"], np.array(colmap["rotation"], float).T
            t = W2C @ (mean - eye)
            d = t[2]
            if not d > 0.2:
                continue
            lim_x, lim_y = 1.3 * (w / 2) / fx, 1.3 * (h / 2) / fy
            tx, ty = np.clip(t[0] / d, -lim_x, lim_x) * d, np.clip(t[1] / d, -lim_y, lim_y) * d
            J = np.array([[fx / d, 0, -fx * tx / d ** 2], [0, fy / d, -fy * ty / d ** 2]]) @ W2C
            m2 = np.array([fx * t[0] / d + w / 2, fy * t[1] / d + h / 2])
        cov2 = J @ cov3 @ J.T
        o = 1 / (1 + np.exp(-col["opacity"][i]))
        radius = lambda c: np.ceil(3 * np.sqrt(0.5 * (c[0, 0] + c[1, 1]) + np.sqrt(max(
            0.1, (0.5 * (c[0, 0] + c[1, 1])) ** 2 - np.linalg.det(c)))))
        conic = None
        if kind == "analytic":
            reach = radius(cov2) + 0.5
        else:
            filt = cov2 + (0 if kind == "none" else variance) * np.eye(2)
            if not np.linalg.det(filt) > 0:
                continue
            conic = np.linalg.inv(filt)
            if compensate and model == "affine":  # jacobian's too: on the affine model it is v I
                o *= np.sqrt(max(0, np.linalg.det(cov2)) / np.linalg.det(filt))
            reach = radius(filt) + (1 if model == "ray" else 0)
        x0, x1 = int(np.ceil(m2[0] - reach - 0.5)), int(np.floor(m2[0] + reach - 0.5)) + 1
        y0, y1 = int(np.ceil(m2[1] - reach - 0.5)), int(np.floor(m2[1] + reach - 0.5)) + 1
        if x1 <= 0 or y1 <= 0 or x0 >= w or y0 >= h:
            continue
        dx, dy, dz = np.sign(s) * Rt.T @ ((mean - eye) / np.linalg.norm(mean - eye))
        xx, yy, zz = dx * dx, dy * dy, dz * dz
        basis = [C0, -C1 * dy, C1 * dz, -C1 * dx, C2[0] * dx * dy, C2[1] * dy * dz, C2[2] * (2 * zz - xx - yy),
                 C2[3] * dx * dz, C2[4] * (xx - yy), C3[0] * dy * (3 * xx - yy), C3[1] * dx * dy * dz,
                 C3[2] * dy * (4 * zz - xx - yy), C3[3] * dz * (2 * zz - 3 * xx - 3 * yy),
                 C3[4] * dx * (4 * zz - xx - yy), C3[5] * dz * (xx - yy), C3[6] * dx * (xx - 3 * yy)][:k]
        sh = np.zeros((k, 3))
        for ch in range(3):
            sh[0, ch] = col["f_dc_%d" % ch][i]
            for j in range(1, k):
                sh[j, ch] = col["f_rest_%d" % (ch * (k - 1) + j - 1)][i]
        color = np.maximum(np.array(basis) @ sh + 0.5, 0)
        gs.append(dict(depth=d, mean=m2, cov2=cov2, conic=conic, o=o, box=(x0, x1, y0, y1), color=color,
                       wmean=mean, cov3=cov3))
    gs.sort(key=lambda g: g["depth"])  # stable: ties keep their order

    from math import erf, sqrt, pi

    def box_integral(u, sigma):
        if not sigma > 1e-12:
            return 0.0
        return sigma * sqrt(pi / 2) * (erf((u + 0.5) / (sigma * sqrt(2))) - erf((u - 0.5) / (sigma * sqrt(2))))

    def response(g, x):
        dv = x - g["mean"]
        if kind != "analytic" and model == "affine":
            power = -0.5 * dv @ g["conic"] @ dv
            return 0 if power > 0 else g["o"] * np.exp(power)
        if kind == "analytic":
            lam, vec = np.linalg.eigh(g["cov2"])
            u = vec.T @ dv
            sg = np.sqrt(np.maximum(lam, 0))
            return g["o"] * box_integral(u[0], sg[0]) * box_integral(u[1], sg[1])
        ray = R.T @ np.array([(x[0] - cx) / f, -(x[1] - cy) / f, -1])
        ray /= np.linalg.norm(ray)
        to_mean = g["wmean"] - eye
        axis = np.array([1.0, 0, 0]) if abs(ray[0]) < 0.6 else np.array([0, 1.0, 0])
        e1 = np.cross(ray, axis)
        e1 /= np.linalg.norm(e1)
        E = np.stack([e1, np.cross(ray, e1)], axis=1)
        c = E.T @ g["cov3"] @ E
        miss = E.T @ to_mean
        A = proj_jacobian(eye + ray * (ray @ to_mean)) @ E
        Ai = np.linalg.inv(A)
        filt = c + (0 if kind == "none" else variance) * Ai @ Ai.T
        mass = np.sqrt(max(0, np.linalg.det(c)) / np.linalg.det(filt)) if compensate else 1.0
        return g["o"] * mass * np.exp(-0.5 * miss @ np.linalg.inv(filt) @ miss)

    lin = np.array(scene["background"], float)  # linear, encoded into display values
    bg = np.where(lin <= 0.0031308, 12.92 * lin, 1.055 * lin ** (1 / 2.4) - 0.055)
    out = np.zeros((h, w, 4))
    for py in range(h):
        for px in range(w):
            acc = np.zeros(4)
            for b in range(samples):
                for a in range(samples):
                    x = np.array([px + (a + 0.5) / samples, py + (b + 0.5) / samples])
                    T, C = 1.0, np.zeros(3)
                    for g in gs:
                        x0, x1, y0, y1 = g["box"]
                        if not (x0 <= px < x1 and y0 <= py < y1):
                            continue
                        alpha = min(0.99, response(g, x))
                        if alpha < 1 / 255:
                            continue
                        if T * (1 - alpha) < 1e-4:
                            break
                        C += g["color"] * alpha * T
                        T *= 1 - alpha
                    acc += np.concatenate([C + T * bg, [1 - T]])
            out[py, px] = acc / samples ** 2
    return out


class GaussianImages(unittest.TestCase):
    """Gaussian scenes rendered against numpy_gaussians, an implementation of the same equations
    written in this test, for each filter; threads; the reference."""

    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="splat-py-")
        cls.scene, cls.col, cls.degree = gaussian_scene(cls.dir)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, True)

    FILTERS = {"dilate": ("dilate", 0.3, False), "compensated": ("dilate", 0.3, True),
               "mip": ("dilate", 0.1, True), "ewa": ("dilate", 1.0, True), "analytic": ("analytic", 0, False),
               "jacobian": ("jacobian", 1 / 12, True), "none": ("none", 0, False),
               "dilate:variance=0.5": ("dilate", 0.5, False)}

    def test_each_filter_matches_an_independent_implementation(self):
        for model in ("affine", "ray"):
            for spec, (kind, variance, compensate) in self.FILTERS.items():
                if model == "ray" and kind == "analytic":
                    continue  # refused (test_analytic_is_the_affine_models)
                with self.subTest(filter=spec, model=model):
                    r = splat.render(self.scene, gaussian_filter=spec, set=["render.gaussian_model=" + model])
                    mine = numpy_gaussians(self.scene, self.col, self.degree, kind, variance, compensate,
                                           model=model)
                    theirs = np.concatenate([r["color"], r["alpha"][..., None]], axis=-1)
                    self.assertLessEqual(float(np.abs(theirs - mine).max()), 1e-4)
                    self.assertEqual(r["stats"]["filter"].split(":")[0], spec.split(":")[0])
                    self.assertEqual(r["stats"]["gaussian_model"], model)
                    self.assertGreater(float(r["alpha"].max()), 0.5)  # the test sees Gaussians

    def test_jacobian_is_the_pixels_variance_on_either_model(self):
        # On the affine model the pixel's preimage carried back through the one Jacobian at the
        # mean is v I: jacobian is compensated:variance=1/12; on the ray model too, per ray.
        for model in ("affine", "ray"):
            sets = ["render.gaussian_model=" + model]
            j = splat.render(self.scene, gaussian_filter="jacobian", set=sets)["color"]
            c = splat.render(self.scene, gaussian_filter="compensated:variance=" + repr(1 / 12), set=sets)["color"]
            self.assertTrue(np.array_equal(j, c), model)
        a = splat.render(self.scene, gaussian_filter="jacobian")["color"]
        r = splat.render(self.scene, gaussian_filter="jacobian", set=["render.gaussian_model=ray"])["color"]
        self.assertGreater(float(np.abs(a - r).max()), 1e-3)  # the models differ here

    def test_analytic_is_the_affine_models(self):
        with self.assertRaises(ValueError) as e:
            splat.render(self.scene, gaussian_filter="analytic", set=["render.gaussian_model=ray"])
        self.assertIn("render/gaussian_model: analytic integrates the affine model's splat", str(e.exception))
        with self.assertRaises(ValueError) as e:
            splat.render(self.scene, set=["render.gaussian_model=exact"])
        self.assertIn('render.gaussian_model=exact: unknown value "exact" (affine, ray)', str(e.exception))

    def test_a_capture_camera_is_3dgs_projection(self):
        # Two training cameras in 3DGS's cameras.json; the second, of unequal fx and fy, looks at
        # the cloud from (0.4, -0.5, 2.1) with its COLMAP axes (x right, y down, z forward) as the
        # columns of its camera-to-world rotation.
        eye = np.array([0.4, -0.5, 2.1])
        z = -eye / np.linalg.norm(eye)
        x = np.cross(np.array([0, 1.0, 0]), z)
        x /= np.linalg.norm(x)
        y = np.cross(z, x)
        second = {"id": 1, "img_name": "b.png", "width": 64, "height": 48, "position": eye.tolist(),
                  "rotation": np.stack([x, y, z], axis=1).tolist(), "fx": 70.0, "fy": 58.0}
        first = dict(second, id=0, img_name="a.png", position=[0, 0, 3.0])
        path = os.path.join(self.dir, "cameras.json")
        with open(path, "w") as f:
            json.dump([first, second], f)
        for key in ({"index": 1}, {"name": "b.png"}):
            capture = dict(self.scene, camera=dict({"from": path}, **key))
            r = splat.render(capture, gaussian_filter="dilate")
            mine = numpy_gaussians(capture, self.col, self.degree, "dilate", 0.3, False, colmap=second)
            theirs = np.concatenate([r["color"], r["alpha"][..., None]], axis=-1)
            self.assertEqual(theirs.shape, (48, 64, 4))
            self.assertLessEqual(float(np.abs(theirs - mine).max()), 1e-4, key)
            self.assertGreater(float(r["alpha"].max()), 0.5)
        # Half the size: the focal lengths scale with it (the same view, a quarter of the pixels).
        half = splat.render(dict(self.scene, camera={"from": path, "index": 1, "width": 32, "height": 24}))
        self.assertEqual(half["color"].shape, (24, 32, 3))
        mine = numpy_gaussians(self.scene, self.col, self.degree, "dilate", 0.3, False,
                               colmap=dict(second, width=32, height=24, fx=35.0, fy=29.0))
        self.assertLessEqual(float(np.abs(half["color"] - mine[..., :3]).max()), 1e-4)

    def test_filters_differ_and_threads_do_not(self):
        images = {f: splat.render(self.scene, gaussian_filter=f, threads=1)["color"] for f in self.FILTERS}
        for a in ("compensated", "analytic", "jacobian", "none"):
            self.assertGreater(float(np.abs(images[a] - images["dilate"]).max()), 1e-3, a)
        for f in self.FILTERS:
            self.assertTrue(np.array_equal(images[f], splat.render(self.scene, gaussian_filter=f, threads=2)["color"]), f)

    def test_reference_is_the_mean_of_unfiltered_samples(self):
        for model in ("affine", "ray"):
            sets = ["render.gaussian_model=" + model]
            ref = splat.reference(self.scene, spp=2, set=sets)
            mine = numpy_gaussians(self.scene, self.col, self.degree, "none", 0, False, samples=2, model=model)
            self.assertLessEqual(float(np.abs(ref["color"] - mine[..., :3]).max()), 1e-4, model)
            one = splat.reference(self.scene, spp=1, set=sets)
            self.assertTrue(np.array_equal(one["color"], splat.render(self.scene, gaussian_filter="none",
                                                                      set=sets)["color"]), model)

    def test_a_png_holds_the_display_values_as_they_are(self):
        out = os.path.join(self.dir, "g.png")
        r = splat.render(self.scene, output=out)
        exr = os.path.join(self.dir, "g.exr")
        splat.render(self.scene, output=exr)
        ch = splat.read_exr_channels(exr)
        self.assertTrue(np.array_equal(ch["R"], r["color"][..., 0]))
        # 8-bit codes are round(255 v): no sRGB encoding on top of the display values.
        # 8-bit codes are 255 v rounded (within a code: the quantizer rounds in float), not an sRGB
        # encoding on top of the display values (73 codes off here); the file says sRGB, so viewers
        # show them as 3DGS does.
        png = subprocess.run(["/usr/bin/convert", out, "-depth", "8", "rgb:-"], capture_output=True).stdout
        codes = np.frombuffer(png, np.uint8).reshape(r["color"].shape)
        self.assertLessEqual(int(np.abs(codes.astype(int) - np.round(np.clip(r["color"], 0, 1) * 255)).max()), 1)
        info = subprocess.run(["/usr/bin/identify", "-verbose", out], capture_output=True, text=True).stdout
        self.assertIn("oiio:ColorSpace: sRGB", info)


class Windows(unittest.TestCase):
    """render(window=) and reference(window=): the window's pixels are the whole image's, the same
    values as --window writes."""

    def test_window_is_the_whole_renders_pixels(self):
        wholes = {}
        for mapping in ("backward", "forward"):
            aovs = ("depth", "normal") + (("weight", "count") if mapping == "forward" else ())
            whole = wholes[mapping] = splat.render(scene("bunny-text"), mapping=mapping, aovs=aovs)
            for x0, y0, x1, y1 in ((37, 11, 301, 200), (500, 0, 512, 512)):
                part = splat.render(scene("bunny-text"), mapping=mapping, aovs=aovs, window=(x0, y0, x1, y1))
                self.assertEqual(part["stats"]["window"], [x0, y0, x1, y1])
                for k in part:
                    if k != "stats":
                        self.assertTrue(np.array_equal(part[k], whole[k][y0:y1, x0:x1]), (mapping, k))
        out = os.path.join(temp_folder(self), "w.exr")
        cli("render", scene("bunny-text"), "--mapping", "forward", "--window", "37,11,301,200", "-o", out, "--quiet")
        self.assertTrue(np.array_equal(splat.read_exr_channels(out)["R"], wholes["forward"]["color"][11:200, 37:301, 0]))

    def test_a_window_costs_its_own_pixels(self):
        # A 512^2 window of an 8192^2 frame holds its own pixels: the whole frame's buffers are
        # some 8 GB forward; the window's render stays under 0.5 GB at its peak (the scene's mesh,
        # texture and pyramid included). Each render runs as a process of its own, measured by
        # its peak resident set.
        import resource
        folder = temp_folder(self)
        for mapping in ("backward", "forward"):
            before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
            cli("render", scene("bunny-text"), "--mapping", mapping, "--set", "camera.width=8192", "--set",
                "camera.height=8192", "--window", "3584,3584,4096,4096", "-o", os.path.join(folder, "w.exr"),
                "--quiet")
            peak_kb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
            self.assertLess(max(peak_kb, before), 500 * 1024, mapping)

    def test_reference_window(self):
        small = {"camera.width": 120, "camera.height": 90}
        whole = splat.reference(scene("bunny-text"), 2, set=small)
        part = splat.reference(scene("bunny-text"), 2, set=small, window=(30, 20, 90, 70))
        self.assertTrue(np.array_equal(part["color"], whole["color"][20:70, 30:90]))

    def test_bad_windows(self):
        with self.assertRaisesRegex(ValueError, r"^window: window 0,0,513,10 reaches outside the 512x512 image$"):
            splat.render(scene("bunny-text"), window=(0, 0, 513, 10))
        with self.assertRaisesRegex(ValueError, r"^window: give \(x0, y0, x1, y1\)"):
            splat.render(scene("bunny-text"), window=(0, 0, 5))


class Distributed(unittest.TestCase):
    """splat.distributed on a LocalCluster of 2 worker processes: a 1024^2 frame in tiles of 384 (the
    last row and column narrower) equals splat.render byte for byte in both mappings; batch jobs
    come back in order. (docs/cluster.md has 2048^2 in tiles of 512, timed.)"""

    @classmethod
    def setUpClass(cls):
        from distributed import Client, LocalCluster
        cls.cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
        cls.client = Client(cls.cluster)

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.cluster.close()

    def test_render_tiled_equals_render(self):
        import splat.distributed
        big = {"camera.width": 1024, "camera.height": 1024}
        for mapping in ("backward", "forward"):
            whole = splat.render(scene("bunny-text"), mapping=mapping, set=big, aovs=("depth",))
            tiled = splat.distributed.render_tiled(scene("bunny-text"), self.client, tile=384, mapping=mapping,
                                                   set=big, aovs=("depth",))
            self.assertEqual(len(tiled["stats"]["tiles"]), 9)
            self.assertEqual(sorted(tiled), sorted(whole))
            for k in whole:
                if k != "stats":
                    self.assertTrue(np.array_equal(tiled[k], whole[k]), (mapping, k))

    def test_render_tiled_into_a_tiled_exr(self):
        # The frame streams into a tiled EXR: its channels are splat.render's arrays, its metadata
        # the provenance `splat render -o` writes, and a window read back from it (its tiles
        # alone) is that window rendered alone.
        import splat.distributed
        folder = temp_folder(self)
        size = {"camera.width": 700, "camera.height": 520}
        out = os.path.join(folder, "big.exr")
        stats = splat.distributed.render_tiled(scene("bunny-text"), self.client, tile=256, output=out,
                                               mapping="forward", set=size, aovs=("depth", "normal", "weight"))
        self.assertEqual(stats["output"], out)
        self.assertEqual(len(stats["tiles"]), 9)
        self.assertEqual(stats["size"], [700, 520])
        whole = splat.render(scene("bunny-text"), mapping="forward", set=size, aovs=("depth", "normal", "weight"))
        got = splat.read_exr_channels(out)
        self.assertEqual(sorted(got), ["A", "B", "G", "N.X", "N.Y", "N.Z", "R", "Z", "weight"])
        for c, name in enumerate("RGB"):
            self.assertTrue(np.array_equal(got[name], whole["color"][..., c]), name)
            self.assertTrue(np.array_equal(got["N." + "XYZ"[c]], whole["normal"][..., c]))
        self.assertTrue(np.array_equal(got["A"], whole["alpha"]))
        self.assertTrue(np.array_equal(got["Z"], whole["depth"]))
        self.assertTrue(np.array_equal(got["weight"], whole["weight"]))
        # The same header as the whole frame's `splat render -o` file, but for its tiles.
        flat = os.path.join(folder, "flat.exr")
        cli("render", scene("bunny-text"), "--mapping", "forward", "--set", "camera.width=700", "--set",
            "camera.height=520", "--aov", "depth,normal,weight", "-o", flat, "--quiet")
        def header(path):
            lines = subprocess.run(["oiiotool", "--info", "-v", path], capture_output=True, text=True).stdout
            return [l.strip() for l in lines.splitlines()[2:] if "tile size" not in l]
        self.assertEqual(header(out), header(flat))
        self.assertIn("tile size: 256 x 256", subprocess.run(["oiiotool", "--info", "-v", out], capture_output=True,
                                                             text=True).stdout)
        window = (300, 200, 555, 461)
        part = splat.read_exr_channels(out, window=window)
        alone = splat.render(scene("bunny-text"), mapping="forward", set=size, window=window)
        self.assertTrue(np.array_equal(part["G"], alone["color"][..., 1]))
        self.assertEqual(part["R"].shape, (261, 255))
        # A window of a scanline file reads the same way.
        self.assertTrue(np.array_equal(splat.read_exr_channels(flat, window=window)["G"], alone["color"][..., 1]))
        with self.assertRaisesRegex(ValueError, r"big.exr: window 0,0,701,10 reaches outside the 700x520 image"):
            splat.read_exr_channels(out, window=(0, 0, 701, 10))

    def test_render_tiled_output_refusals_leave_nothing(self):
        import splat.distributed
        folder = temp_folder(self)
        with self.assertRaisesRegex(ValueError, r"^output: '.*big.png': a frame rendered by tiles is written as a "
                                                r"tiled OpenEXR file \(.exr\)$"):
            splat.distributed.render_tiled(scene("bunny-text"), self.client, output=os.path.join(folder, "big.png"))
        # A tile that fails (a filter the forward mapping cannot splat) stops the file: nothing stays.
        with self.assertRaisesRegex(ValueError, "backward only"):
            splat.distributed.render_tiled(scene("bunny-text"), self.client, tile=256,
                                           output=os.path.join(folder, "big.exr"), mapping="forward",
                                           filter="oiio", set={"camera.width": 300, "camera.height": 200})
        self.assertEqual(os.listdir(folder), [])

    def test_command_line_on_a_local_cluster(self):
        folder = temp_folder(self)
        out = os.path.join(folder, "big.exr")
        r = subprocess.run([sys.executable, "-m", "splat.distributed", "render", scene("plane-checker"), "-o", out,
                            "--tile", "64", "--workers", "2", "--set", "camera.width=200", "--set",
                            "camera.height=150"], capture_output=True, text=True, cwd=folder)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("200x150 in 12 tiles of 64", r.stderr)
        whole = splat.render(scene("plane-checker"), set={"camera.width": 200, "camera.height": 150})
        self.assertTrue(np.array_equal(splat.read_exr_channels(out)["B"], whole["color"][..., 2]))
        r = subprocess.run([sys.executable, "-m", "splat.distributed", "render", "missing.json", "-o", out],
                           capture_output=True, text=True, cwd=folder)
        self.assertEqual(r.returncode, 1)
        self.assertRegex(r.stderr.strip().splitlines()[-1], r"^splat: /.*/missing.json: no such file$")

    def test_zoom_study_on_the_cluster_writes_the_local_runs_files(self):
        import splat.distributed
        folder = temp_folder(self)
        args = ["zoom", scene("gaussian-grating"), "--scales", "0.25;0.5;1", "--spp", "2", "--filters", "dilate;mip",
                "--quiet"]
        r = splat.distributed.study(args + ["-o", os.path.join(folder, "cluster")], self.client)
        self.assertEqual(r["exit"], 0, r.get("error"))
        self.assertEqual(len(r["shards"]), 4)  # twice the 2 workers: one shard of 3 scales has none
        self.assertEqual(splat.run(["study"] + args + ["-o", os.path.join(folder, "local")]), (0, ""))
        local = []
        for root, _, files in os.walk(os.path.join(folder, "local")):
            local += [os.path.relpath(os.path.join(root, f), os.path.join(folder, "local")) for f in files]
        self.assertIn("zoom.csv", local)
        self.assertIn(os.path.join("renders", "mip-x0.25.png"), local)
        for name in local:
            with open(os.path.join(folder, "local", name), "rb") as a, open(os.path.join(folder, "cluster", name), "rb") as b:
                self.assertEqual(a.read(), b.read(), name)

    def test_tiles(self):
        import splat.distributed
        self.assertEqual(splat.distributed.tiles(5, 3, 2),
                         [(0, 0, 2, 2), (2, 0, 4, 2), (4, 0, 5, 2), (0, 2, 2, 3), (2, 2, 4, 3), (4, 2, 5, 3)])

    def test_map_runs_batch_jobs_in_order(self):
        import splat.distributed
        folder = temp_folder(self)
        jobs = [["render", scene("plane-checker"), "-o", "a.png", "--quiet", "--set", "camera.width=64",
                 "--set", "camera.height=48"],
                ["render", "missing.json"],
                ["texture", "checker:size=[16,16]", "-o", "t.png"]]
        results = splat.distributed.map(jobs, self.client, folder=folder)
        self.assertEqual([r["job"] for r in results], [1, 2, 3])
        self.assertEqual([r["exit"] for r in results], [0, 1, 0])
        self.assertEqual(results[1]["error"], "missing.json: no such file")
        self.assertTrue(os.path.isfile(os.path.join(folder, "a.png")))
        self.assertTrue(os.path.isfile(os.path.join(folder, "t.png")))
        path = os.path.join(folder, "jobs.jsonl")
        with open(path, "w") as f:
            f.write("# a comment\n" + json.dumps(jobs[2]) + "\n\n")
        self.assertEqual([r["exit"] for r in splat.distributed.map(path, self.client, folder=folder)], [0])


class RealCluster(unittest.TestCase):
    """A real cluster, as docs/cluster.md starts one on hosts: python3-distributed's dask-scheduler
    and two dask-worker processes of one thread over TCP on 127.0.0.1, the workers importing the
    built module from PYTHONPATH. A tiled render through them equals splat.render byte for byte,
    and each worker makes the scene's objects once for all its tiles (object_cache.hpp)."""

    @classmethod
    def setUpClass(cls):
        import socket
        import subprocess
        from distributed import Client
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            port = s.getsockname()[1]
        cls.folder = tempfile.mkdtemp(prefix="splat-cluster-")
        address = "tcp://127.0.0.1:{}".format(port)
        # The workers import splat as this process does: from the PYTHONPATH the test runs with.
        quiet = dict(stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=cls.folder, env=dict(os.environ))
        cls.processes = [subprocess.Popen(["dask-scheduler", "--host", "127.0.0.1", "--port", str(port),
                                           "--no-dashboard"], **quiet)]
        for n in range(2):
            cls.processes.append(subprocess.Popen(
                ["dask-worker", address, "--nthreads", "1", "--no-dashboard", "--name", "w{}".format(n),
                 "--local-directory", cls.folder], **quiet))
        cls.client = Client(address, timeout=60)
        cls.client.wait_for_workers(2, timeout=60)

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        for p in cls.processes:
            p.terminate()
        for p in cls.processes:
            try:
                p.wait(timeout=30)
            except Exception:
                p.kill()
        shutil.rmtree(cls.folder, ignore_errors=True)

    def test_render_tiled_through_scheduler_and_workers(self):
        import splat.distributed
        size = {"camera.width": 384, "camera.height": 256}
        self.assertEqual(len(self.client.scheduler_info()["workers"]), 2)
        tiles = []
        for mapping in ("backward", "forward"):
            whole = splat.render(scene("bunny-text"), mapping=mapping, set=size)
            tiled = splat.distributed.render_tiled(scene("bunny-text"), self.client, tile=128, mapping=mapping,
                                                   set=size, threads=1)
            self.assertEqual(len(tiled["stats"]["tiles"]), 6)
            for k in whole:
                if k != "stats":
                    self.assertTrue(np.array_equal(tiled[k], whole[k]), (mapping, k))
            tiles += tiled["stats"]["tiles"]
        # The bunny's mesh and its texture's pyramid take some 0.1 s to make; a tile that shares a
        # worker's objects spends a few stat calls. Two workers: at most two of the 12 tiles make them.
        made = [t["seconds"]["setup"] for t in tiles if t["seconds"]["setup"] > 0.01]
        self.assertLessEqual(len(made), 2, [t["seconds"]["setup"] for t in tiles])
        self.assertGreaterEqual(len(made), 1)

    def test_boundary_study_on_the_cluster_writes_the_local_runs_files(self):
        # The study's renders as shards on the two workers, its merge here: every file a local run
        # writes, byte for byte (the parts the shards left for the merge aside).
        import splat.distributed
        folder = temp_folder(self)
        args = ["boundary", scene("occlusion"), "--spp", "4", "--quiet", "--set", "camera.width=160", "--set",
                "camera.height=120"]
        r = splat.distributed.study(args + ["-o", os.path.join(folder, "cluster")], self.client, shards=3)
        self.assertEqual(r["exit"], 0, r.get("error"))
        self.assertEqual([s["exit"] for s in r["shards"]], [0, 0, 0])
        self.assertEqual(splat.run(["study"] + args + ["-o", os.path.join(folder, "local")]), (0, ""))
        local = sorted(os.listdir(os.path.join(folder, "local")))
        self.assertEqual(sorted(f for f in os.listdir(os.path.join(folder, "cluster")) if f != "parts"), local)
        self.assertIn("summary.json", local)
        self.assertIn("error_by_distance.csv", local)
        for name in local:
            with open(os.path.join(folder, "local", name), "rb") as a, open(os.path.join(folder, "cluster", name), "rb") as b:
                self.assertEqual(a.read(), b.read(), name)
        with self.assertRaisesRegex(ValueError, "^study: kernels has no shards"):
            splat.distributed.study(["kernels", "-o", folder], self.client)


# Put at the start of a copy of a study's index.html: records script errors and console.error
# calls from the first moment, and once the page has loaded (every image settled) writes what it
# found into the DOM, which chromium --dump-dom prints.
PAGE_PROBE = """<script>
window.__errors = [];
window.addEventListener("error", e => window.__errors.push("error: " + (e.message || e.target.src)), true);
const __console_error = console.error;
console.error = (...a) => { window.__errors.push("console: " + a.join(" ")); __console_error(...a); };
window.addEventListener("load", () => {
  const images = Array.from(document.images);
  const failed = images.filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.getAttribute("src"));
  const out = document.createElement("pre");
  out.id = "splat-probe";
  out.textContent = JSON.stringify({images: images.length, failed: failed, errors: window.__errors});
  document.body.appendChild(out);
});
</script>"""


class StudyPageInBrowser(unittest.TestCase):
    """A study's index.html opened in Debian's chromium, headless: every image loads, no error."""

    def probe(self, folder):
        with open(os.path.join(folder, "index.html")) as f:
            html = f.read()
        probe = os.path.join(folder, "probe.html")  # beside the page: its images' paths are relative
        with open(probe, "w") as f:
            f.write(html.replace("<head>", "<head>" + PAGE_PROBE, 1))
        chromium = shutil.which("chromium")
        self.assertIsNotNone(chromium, "chromium is not installed: .ci/setup installs it")
        # Not under .ci/sanitize's preloaded ASan runtime, which is for splat's extension: chromium
        # started with it hangs.
        env = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}
        r = subprocess.run([chromium, "--headless", "--no-sandbox", "--disable-gpu", "--allow-file-access-from-files",
                            "--virtual-time-budget=10000", "--dump-dom", "file://" + probe],
                           capture_output=True, text=True, timeout=120, env=env)
        found = r.stdout[r.stdout.find('<pre id="splat-probe">'):]
        self.assertTrue(found, "chromium printed no probe: " + r.stderr[-400:])
        return json.loads(found[len('<pre id="splat-probe">'):found.find("</pre>")].replace("&quot;", '"'))

    def test_boundary_study_page(self):
        folder = temp_folder(self)
        cli("study", "boundary", scene("occlusion"), "-o", folder, "--set", "camera.width=96", "--set",
            "camera.height=96", "--spp", "2", "--quiet")
        pictures = [n for n in os.listdir(folder) if n.endswith(".png")]
        seen = self.probe(folder)
        self.assertEqual(seen, {"images": len(pictures), "failed": [], "errors": []})
        self.assertGreaterEqual(len(pictures), 20)
        # The probe sees a picture that is not there.
        os.rename(os.path.join(folder, "band.png"), os.path.join(folder, "band.moved"))
        self.assertEqual(self.probe(folder)["failed"], ["band.png"])


if __name__ == "__main__":
    unittest.main()
