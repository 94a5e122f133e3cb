# SPDX-License-Identifier: Apache-2.0
"""ctest python_module: the Python module from the build tree (PYTHONPATH=build/python)
against the command line: the same bits as its EXR, every override doing what the
option does, errors carrying its message, the GIL released while rendering, both
plugins found beside libshadecast.so.

usage: test_python.py SHADECAST_BIN SOURCE_DIR"""

import json
import re
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import exr  # noqa: E402
import plugins  # noqa: E402
import shadecast  # noqa: E402

CLI, SOURCE = (os.path.abspath(p) for p in sys.argv[1:3])
BUILD = os.path.dirname(os.path.realpath(CLI))  # the command line, libshadecast.so and both plugins
SHOWCASE = os.path.join(SOURCE, "scenes/showcase.json")


def cli(*args):
    return subprocess.run([CLI, *args], capture_output=True, text=True)


# A head-on exact sphere of known material lit from the eye, as a dict.
KD = [0.5, 0.25, 0.125]
SPHERE = {
    "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 30, "width": 33, "height": 33},
    "ambient": [0.2, 0.2, 0.2],
    "objects": [{"sphere": {"center": [0, 0, 0], "radius": 1},
                 "material": {"ka": [1, 0.5, 0.25], "kd": KD, "ks": [0.25, 0.25, 0.25], "ns": 10}}],
    "lights": [{"type": "directional", "name": "sun", "direction": [0, 0, -1], "color": [1, 1, 1]}],
}


class ImagePluginOnlyWhenNeeded(unittest.TestCase):
    """A fresh interpreter that renders to EXR (or PNG) never maps OpenImageIO (issue 21):
    what /proc/self/maps lists at its end, with a JPEG as the positive control."""

    def mapped_after_render(self, output):
        code = ("import sys, shadecast; shadecast.render(sys.argv[1], output=sys.argv[2], width=32); "
                "print(open('/proc/self/maps').read())")
        r = subprocess.run([sys.executable, "-c", code, SHOWCASE, output], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(os.path.exists(output))
        return r.stdout

    def test_exr_and_png_map_no_openimageio_and_jpeg_does(self):
        with tempfile.TemporaryDirectory(prefix="shadecast-python-") as tmp:
            for name in ("x.exr", "x.png"):
                maps = self.mapped_after_render(os.path.join(tmp, name))
                self.assertNotIn("libOpenImageIO", maps, name)
                self.assertNotIn("libshadecast-images", maps, name)
            maps = self.mapped_after_render(os.path.join(tmp, "x.jpg"))
            self.assertIn("libOpenImageIO", maps)


class PluginsFound(unittest.TestCase):
    """Issue 32: Python from the build tree finds both plugins as the command line does,
    beside the binary that holds the core (here libshadecast.so, in build/), so the
    textured spider renders, with the command line's bits; each variable, when set,
    names the file that is used."""

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory(prefix="shadecast-python-")

    def tearDown(self):
        self.tmp.cleanup()

    def render(self, env):
        t = self.tmp.name
        env = dict(env, PYTHONPATH=os.path.dirname(os.path.dirname(os.path.abspath(shadecast.__file__))))
        return plugins.render_in_python(plugins.spider(SOURCE), os.path.join(t, "py.exr"), os.path.join(t, "py.jpg"),
                                        100, env, t)

    def test_the_textured_spider_beside_the_library(self):
        mapped = self.render(plugins.without_variables(os.environ))
        for name in plugins.VARIABLES:
            self.assertEqual(mapped[name], {os.path.join(BUILD, name)}, name)
        path = os.path.join(self.tmp.name, "cli.exr")
        r = subprocess.run([CLI, "render", plugins.spider(SOURCE), "--width", "100", "-o", path, "--quiet"],
                           capture_output=True, text=True, env=plugins.without_variables(os.environ))
        self.assertEqual(r.returncode, 0, r.stderr)
        py, ref = exr.read_channels(os.path.join(self.tmp.name, "py.exr")), exr.read_channels(path)
        self.assertEqual(sorted(py), sorted(ref))
        for name in ref:
            self.assertTrue(exr.same_bits(py[name], ref[name]), name)

    def test_each_variable_names_the_file_used(self):
        elsewhere = os.path.join(self.tmp.name, "elsewhere")
        os.mkdir(elsewhere)
        env = plugins.without_variables(os.environ)
        for name, variable in plugins.VARIABLES.items():
            env[variable] = shutil.copy(os.path.join(BUILD, name), elsewhere)
        mapped = self.render(env)
        for name, variable in plugins.VARIABLES.items():
            self.assertEqual(mapped[name], {env[variable]}, variable)


def aov_names(aov):
    """--aov's names as a list (a list, or the command line's comma-separated text)."""
    if aov is None:
        return []
    return list(aov) if not isinstance(aov, str) else [a for a in aov.split(",") if a]


def documented_channels(scene, aovs):
    """The EXR channels docs/output.md's AOV table gives `aovs` of `scene`."""
    with open(os.path.join(SOURCE, "docs/output.md")) as f:
        rows = dict(re.findall(r"^\| `?([\w()]+)`? \| ([^|]*) \|", f.read(), re.M))
    with open(scene) as f:
        lights = [l.get("name", str(i)) for i, l in enumerate(json.load(f)["lights"])]
    expand = {"terms": ["ambient", "diffuse", "specular"]}
    out = rows["(always)"].replace("`", "").split()
    for a in [x for name in aovs for x in expand.get(name, [name])]:
        text = rows[a].replace("`", "").replace(" per light", "")
        for channel in text.split():
            out += [channel.replace("NAME", n) for n in lights] if "NAME" in channel else [channel]
    return out


def dict_channels(frame):
    """The EXR channel names of render()'s dict (docs/python.md: Z, N, P, id, face, layers)."""
    out = list("RGBA")
    for key, value in frame.items():
        if key in ("rgba", "window"):
            continue
        if value.ndim == 2:
            out.append(key)
        else:
            out += [f"{key}.{c}" for c in ("XYZ" if key in ("N", "P") else "UV" if key == "uv" else "RGB")]
    return out


class SameBitsAsTheCli(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory(prefix="shadecast-python-")

    def tearDown(self):
        self.tmp.cleanup()

    def check(self, scene, py_kw, cli_args):
        f = shadecast.render(scene, **py_kw)
        path = os.path.join(self.tmp.name, "cli.exr")
        r = cli("render", scene, "-o", path, "--quiet", *cli_args)
        self.assertEqual(r.returncode, 0, r.stderr)
        ch = exr.read_channels(path)
        self.assertTrue(exr.same_bits(f["rgba"], np.stack([ch[c] for c in "RGBA"], axis=-1)))
        if "Z" in f:
            self.assertTrue(exr.same_bits(f["Z"], ch["Z"]))
        for key, prefix in (("N", "N."), ("P", "P.")):
            if key in f:
                self.assertTrue(exr.same_bits(f[key], np.stack([ch[prefix + c] for c in "XYZ"], axis=-1)), key)
        if "id" in f:
            self.assertTrue(np.array_equal(f["id"], ch["id"]))
        layers = [k for k in f if k in ("ambient", "diffuse", "specular") or k.startswith("light.")]
        for k in layers:
            self.assertTrue(exr.same_bits(f[k], np.stack([ch[f"{k}.{c}"] for c in "RGB"], axis=-1)), k)
        # The EXR holds exactly the channels docs/output.md's table gives the AOVs asked
        # for (light.NAME per light of the scene), and the dict every one of them.
        self.assertEqual(sorted(ch), sorted(documented_channels(scene, aov_names(py_kw.get("aov")))))
        self.assertEqual(sorted(ch), sorted(dict_channels(f)))
        return f

    def test_written_by_python(self):
        path = os.path.join(self.tmp.name, "sub", "py.exr")
        f = shadecast.render(SHOWCASE, output=path, width=90, aov="z,id", exr_compression="zip")
        ch = exr.read_channels(path)
        self.assertTrue(exr.same_bits(f["rgba"], np.stack([ch[c] for c in "RGBA"], axis=-1)))
        self.assertTrue(exr.same_bits(f["Z"], ch["Z"]))
        self.assertTrue(np.array_equal(f["id"], ch["id"]))
        with self.assertRaises(shadecast.Error):
            shadecast.render(SHOWCASE, output=os.path.join(self.tmp.name, "x.bmp"), width=8)

    def test_showcase_with_every_aov(self):
        f = self.check(SHOWCASE, dict(width=160, aov=["z", "n", "p", "id", "terms", "lights"]),
                       ["--width", "160", "--aov", "z,n,p,id,terms,lights"])
        self.assertEqual(sorted(k for k in f if k.startswith("light.")), ["light.fill", "light.key", "light.spot"])

    def test_a_bare_obj(self):
        # Python and the library read a bare OBJ as the command line does (its camera and
        # light rig by docs/scene-format.md's rule): the same bits.
        obj = os.path.join(SOURCE, "scenes/meshes/sphere_320.obj")
        f = shadecast.render(obj, width=64)
        path = os.path.join(self.tmp.name, "cli.exr")
        r = cli("render", obj, "-o", path, "--quiet", "--width", "64")
        self.assertEqual(r.returncode, 0, r.stderr)
        ch = exr.read_channels(path)
        self.assertEqual(f["rgba"].shape, (48, 64, 4))
        self.assertTrue(exr.same_bits(f["rgba"], np.stack([ch[c] for c in "RGBA"], axis=-1)))
        self.assertGreater(float(f["rgba"][..., 3].mean()), 0.1)  # the model is in view

    def test_flat_gouraud_blinn_generic(self):
        for kw, args in ((dict(shading="flat", width=120), ["--shading", "flat", "--width", "120"]),
                         (dict(shading="gouraud", specular="blinn", height=90),
                          ["--shading", "gouraud", "--specular", "blinn", "--height", "90"]),
                         (dict(kernel="generic", supersample=1, width=100),
                          ["--kernel", "generic", "--supersample", "1", "--width", "100"])):
            with self.subTest(kw=kw):
                self.check(SHOWCASE, kw, args)


class PinnedIsa(unittest.TestCase):
    """SHADECAST_ISA reaches Python's renders too (issue 30): a fresh interpreter pinned to
    the lowest level says so in its stats and gives this one's native bits."""

    def test_pinned_render_says_so_and_gives_the_native_bits(self):
        code = ("import sys, shadecast, numpy as np; f, s = shadecast.render_with_stats(sys.argv[1], width=160, "
                "aov='z,n,id'); print(s['isa']); np.save(sys.argv[2], np.concatenate([f['rgba'].ravel(), "
                "f['Z'].ravel(), f['N'].ravel(), f['id'].ravel().view(np.float32)]).view(np.uint32))")
        with tempfile.TemporaryDirectory() as d:
            bits, said = {}, {}
            for isa in ("sse2", "native"):  # each in a fresh interpreter, whatever this one's pin
                out = os.path.join(d, isa + ".npy")
                p = subprocess.run([sys.executable, "-c", code, SHOWCASE, out], capture_output=True, text=True,
                                   env=dict(os.environ, SHADECAST_ISA=isa))
                self.assertEqual(p.returncode, 0, p.stderr)
                said[isa], bits[isa] = p.stdout.strip(), np.load(out)
            self.assertEqual(said["sse2"], "embree sse2, kernels baseline (pinned by SHADECAST_ISA)")
            self.assertTrue(said["native"].endswith("(native)"), said["native"])
            self.assertTrue(np.array_equal(bits["sse2"], bits["native"]))


class Overrides(unittest.TestCase):
    def test_no_copy(self):
        f = shadecast.render(SPHERE, aov="z,lights")
        for k in ("rgba", "Z", "light.sun"):
            self.assertFalse(f[k].flags["OWNDATA"], k)  # a view of the renderer's buffer
        self.assertEqual(f["rgba"].dtype, np.float32)
        self.assertEqual(f["rgba"].shape, (33, 33, 4))

    def test_width_alone_keeps_the_aspect_ratio(self):
        with open(SHOWCASE) as f:
            cam = json.load(f)["camera"]
        f = shadecast.render(SHOWCASE, width=101, supersample=1)
        self.assertEqual(f["rgba"].shape, (round(101 * cam["height"] / cam["width"]), 101, 4))

    def test_none_is_kd(self):
        path = os.path.join(SOURCE, "scenes/shading-phong.json")
        with open(path) as f:
            kd = json.load(f)["objects"][0]["material"]["kd"]
        unlit = shadecast.render(path, shading="none")["rgba"]
        covered = unlit[..., 3] == 1
        self.assertGreater(covered.sum(), 1000)
        self.assertTrue(np.all(unlit[covered][:, :3] == np.float32(kd)))

    def test_the_equation_at_the_centre(self):
        lit = shadecast.render(SPHERE, aov="z")
        # N = L = V at the centre: ka Ia + kd + ks.
        np.testing.assert_allclose(lit["rgba"][16, 16, :3], [0.95, 0.6, 0.425], atol=1e-5)
        self.assertAlmostEqual(float(lit["Z"][16, 16]), 4.0, delta=1e-5)
        self.assertNotIn("N", lit)

    def test_threads_do_not_change_the_bits(self):
        a = shadecast.render(SHOWCASE, width=96, threads=1)["rgba"]
        b = shadecast.render(SHOWCASE, width=96, threads=3)["rgba"]
        self.assertTrue(exr.same_bits(a, b))

    def test_a_loaded_scene_is_rendered_many_ways(self):
        # One loaded Scene rendered in two modes, then in its own, gives each time the bits
        # the command line gives from the file (a fresh process, the scene read again): a
        # render does not change the Scene, and the mode asked for is the mode rendered.
        s = shadecast.load(SHOWCASE)
        with open(SHOWCASE) as f:
            self.assertEqual(s.light_names, [l["name"] for l in json.load(f)["lights"]])
        with tempfile.TemporaryDirectory(prefix="shadecast-python-") as tmp:
            path = os.path.join(tmp, "cli.exr")
            for kw, args in ((dict(shading="gouraud"), ["--shading", "gouraud"]),
                             (dict(shading="phong"), ["--shading", "phong"]), ({}, [])):
                with self.subTest(kw=kw):
                    got = shadecast.render(s, width=80, **kw)["rgba"]
                    r = cli("render", SHOWCASE, "-o", path, "--quiet", "--width", "80", *args)
                    self.assertEqual(r.returncode, 0, r.stderr)
                    ch = exr.read_channels(path)
                    self.assertTrue(exr.same_bits(got, np.stack([ch[c] for c in "RGBA"], axis=-1)))


class Errors(unittest.TestCase):
    def same_message(self, py_call, cli_args):
        r = cli(*cli_args)
        self.assertNotEqual(r.returncode, 0)
        with self.assertRaises(shadecast.Error) as e:
            py_call()
        self.assertEqual("shadecast: error: " + str(e.exception), r.stderr.strip().splitlines()[-1])

    def test_bad_option_values(self):
        self.same_message(lambda: shadecast.render(SHOWCASE, aov="z,zz"),
                          ["render", SHOWCASE, "-o", "x.exr", "--aov", "z,zz"])
        self.same_message(lambda: shadecast.render(SHOWCASE, shading="gourad"),
                          ["render", SHOWCASE, "-o", "x.exr", "--shading", "gourad"])
        with self.assertRaises(shadecast.Error) as e:
            shadecast.render(SHOWCASE, width=0)
        self.assertIn("--width", str(e.exception))
        with self.assertRaises(TypeError) as e:  # Python's error for an unknown keyword (test_python_idioms)
            shadecast.render(SHOWCASE, colour="red")
        self.assertIn("'colour'", str(e.exception))

    def test_bad_scenes(self):
        self.same_message(lambda: shadecast.render("no/such.json"), ["render", "no/such.json", "-o", "x.exr"])
        with tempfile.TemporaryDirectory() as tmp:
            bad = os.path.join(tmp, "bad.json")
            scene = json.loads(json.dumps(SPHERE))
            scene["lights"][0]["colour"] = [1, 1, 1]
            with open(bad, "w") as f:
                json.dump(scene, f)
            self.same_message(lambda: shadecast.render(bad), ["render", bad, "-o", os.path.join(tmp, "x.exr")])
            self.assertFalse(os.path.exists(os.path.join(tmp, "x.exr")))
        with self.assertRaises(shadecast.Error) as e:
            shadecast.load(scene, path="mine.json")
        self.assertTrue(str(e.exception).startswith("mine.json: lights[0]"), str(e.exception))
        with self.assertRaises(TypeError):
            shadecast.render(42)


class ForgedMaps(unittest.TestCase):
    """Issue 33: a map whose JPEG header is patched to claim 65500 x 65500 killed the
    interpreter inside OpenImageIO; now shadecast.Error naming the file, its claimed size
    and the bytes it needs, and no output (in a fresh interpreter, so a crash is seen)."""

    def test_forged_map_header_is_an_error_not_a_crash(self):
        with tempfile.TemporaryDirectory() as tmp:
            small = os.path.join(tmp, "small.jpg")
            self.assertEqual(cli("render", SHOWCASE, "--width", "16", "--height", "16", "-o", small, "--quiet")
                             .returncode, 0)
            data = bytearray(open(small, "rb").read())
            sof = data.find(b"\xff\xc0")
            self.assertGreater(sof, 0)
            data[sof + 5:sof + 9] = (65500).to_bytes(2, "big") * 2
            with open(os.path.join(tmp, "big.jpg"), "wb") as f:
                f.write(data)
            with open(os.path.join(tmp, "quad.obj"), "w") as f:
                f.write("mtllib quad.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\n"
                        "vt 0 1\nusemtl tex\nf 1/1 2/2 3/3 4/4\n")
            with open(os.path.join(tmp, "quad.mtl"), "w") as f:
                f.write("newmtl tex\nKd 0.8 0.8 0.8\nmap_Kd big.jpg\n")
            scene = dict(SPHERE, objects=[{"mesh": "quad.obj"}])
            path, out = os.path.join(tmp, "scene.json"), os.path.join(tmp, "x.exr")
            with open(path, "w") as f:
                json.dump(scene, f)
            code = ("import sys, shadecast\ntry:\n    shadecast.render(sys.argv[1], output=sys.argv[2])\n"
                    "except shadecast.Error as e:\n    print(e)\n    sys.exit(1)\n")
            r = subprocess.run([sys.executable, "-c", code, path, out], capture_output=True, text=True)
            self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
            self.assertIn('big.jpg" cannot be decoded: its header claims 65500 x 65500 pixels', r.stdout)
            self.assertIn("bytes", r.stdout)
            self.assertNotIn("OIIO DEBUG", r.stdout + r.stderr)
            self.assertFalse(os.path.exists(out))


class Validate(unittest.TestCase):
    def test_own_pixels_hold_and_another_mode_does_not(self):
        scene = os.path.join(SOURCE, "scenes/shading-phong.json")
        f = shadecast.render(scene)
        report = shadecast.validate(scene, f)
        self.assertTrue(report["held"])
        self.assertGreater(report["judged"], 1000)
        self.assertEqual(report["max_abs"], 0)
        wrong = shadecast.validate(scene, f, mode="gouraud")
        self.assertFalse(wrong["held"])
        self.assertTrue(wrong["mode"].startswith("gouraud"), wrong["mode"])

    def test_a_file_as_the_cli_reports_it(self):
        scene = os.path.join(SOURCE, "scenes/shading-phong.json")
        with tempfile.TemporaryDirectory() as tmp:
            img, js = os.path.join(tmp, "g.exr"), os.path.join(tmp, "r.json")
            self.assertEqual(cli("render", scene, "--shading", "gouraud", "-o", img, "--quiet").returncode, 0)
            r = cli("validate", scene, "--image", img, "--json", js)
            self.assertEqual(r.returncode, 3)
            report = shadecast.validate(scene, img)
            self.assertFalse(report.pop("held"))
            self.assertEqual(report, json.load(open(js)))


    def test_against_opengl_as_the_cli_says(self):
        scene = os.path.join(SOURCE, "scenes/shading-gouraud.json")
        report = shadecast.validate(scene, mode=["gouraud", "phong"])
        r = cli("validate", scene, "--mode", "gouraud,phong")
        self.assertEqual(report["held"], r.returncode == 0)
        self.assertEqual([m["mode"] for m in report["modes"]], ["gouraud", "phong"])
        # The command line's table: mode, compared, max abs, ...
        rows = {line.split()[0]: line.split() for line in r.stdout.splitlines()}
        for m in report["modes"]:
            self.assertEqual(int(rows[m["mode"]][1]), m["compared"])
            self.assertGreater(m["compared"], 1000)
        self.same_message = Errors.same_message.__get__(self)
        self.same_message(lambda: shadecast.validate(scene, mode="gourad"), ["validate", scene, "--mode", "gourad"])


class Gil(unittest.TestCase):
    def test_released_while_rendering(self):
        # The main thread runs Python code inside the render's span only if the render
        # released the GIL (it holds it otherwise from call to return).
        scene = shadecast.load(SHOWCASE)
        shadecast.render(scene, width=32)  # BVH built
        span, ticks = [], []

        def work():
            t0 = time.perf_counter()
            shadecast.render(scene, width=640, supersample=3)
            span.extend([t0, time.perf_counter()])

        t = threading.Thread(target=work)
        t.start()
        while t.is_alive():
            ticks.append(time.perf_counter())
        t.join()
        t0, t1 = span
        inside = [x for x in ticks if t0 + 0.25 * (t1 - t0) < x < t1 - 0.25 * (t1 - t0)]
        self.assertGreater(len(inside), 10)


class HostileInput(unittest.TestCase):
    """Issue 25: Ctrl-C, folders left behind, NaN that validated."""

    def test_ctrl_c_stops_a_long_render_between_tiles(self):
        scene = shadecast.load(SHOWCASE)
        shadecast.render(scene, width=32)  # BVH built
        t0 = time.perf_counter()
        shadecast.render(scene, width=1024, supersample=4)
        full = time.perf_counter() - t0
        timer = threading.Timer(0.1 * full, lambda: os.kill(os.getpid(), signal.SIGINT))
        t0 = time.perf_counter()
        timer.start()
        with self.assertRaises(KeyboardInterrupt):
            shadecast.render(scene, width=1024, supersample=4)
        stopped = time.perf_counter() - t0
        timer.join()
        # Before, the render ran to its end and Python raised only then (stopped ~ full).
        self.assertLess(stopped, 0.6 * full, (stopped, full))

    def test_any_python_signal_handler_runs_within_a_tile_and_a_raise_replaces_no_output(self):
        # Issue 33 item 7: a handler of a signal the library does not watch (SIGALRM) ran
        # only when the render had returned, after its output had replaced the old file.
        class Alarm(Exception):
            pass

        scene = shadecast.load(SHOWCASE)
        shadecast.render(scene, width=32)  # BVH built
        t0 = time.perf_counter()
        shadecast.render(scene, width=1024, supersample=4)
        full = time.perf_counter() - t0
        ran = []

        def record(signum, frame):
            ran.append(time.perf_counter())

        def fail(signum, frame):
            raise Alarm()

        previous = signal.getsignal(signal.SIGALRM)
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "x.exr")
            try:
                signal.signal(signal.SIGALRM, record)  # a handler that returns: the render goes on
                signal.setitimer(signal.ITIMER_REAL, 0.1 * full)
                shadecast.render(scene, width=1024, supersample=4, output=out)
                returned = time.perf_counter()
                self.assertEqual(len(ran), 1)
                self.assertLess(ran[0], returned - 0.3 * full, (ran, returned, full))  # ran during the render
                with open(out, "wb") as f:
                    f.write(b"old")
                signal.signal(signal.SIGALRM, fail)
                signal.setitimer(signal.ITIMER_REAL, 0.1 * full)
                t0 = time.perf_counter()
                with self.assertRaises(Alarm):
                    shadecast.render(scene, width=1024, supersample=4, output=out)
                stopped = time.perf_counter() - t0
            finally:
                signal.setitimer(signal.ITIMER_REAL, 0)
                signal.signal(signal.SIGALRM, previous)
            with open(out, "rb") as f:
                self.assertEqual(f.read(), b"old")  # not replaced
            self.assertEqual(os.listdir(tmp), ["x.exr"])  # no temporary file left
            self.assertLess(stopped, 0.6 * full, (stopped, full))
        # The next render is not interrupted by the last one's handler.
        self.assertEqual(shadecast.render(scene, width=16)["rgba"].shape, (10, 16, 4))  # 800 x 500

    def test_the_second_ctrl_c_is_a_keyboard_interrupt_too(self):
        # SA_RESETHAND made the second SIGINT after any render(output=...) kill Python.
        with tempfile.TemporaryDirectory() as tmp:
            code = (
                "import os, signal, shadecast, sys\n"
                f"shadecast.render({SPHERE!r}, output={os.path.join(tmp, 'x.exr')!r})\n"
                "for _ in range(2):\n"
                "    try:\n"
                "        os.kill(os.getpid(), signal.SIGINT)\n"
                "        for _ in range(10**6): pass\n"
                "    except KeyboardInterrupt:\n"
                "        print('interrupted')\n"
            )
            r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                               env=dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path)))
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertEqual(r.stdout.split(), ["interrupted", "interrupted"])

    def test_a_failed_render_removes_the_folders_it_made(self):
        with tempfile.TemporaryDirectory() as tmp:
            with self.assertRaises(shadecast.Error):
                shadecast.render(SPHERE, output=os.path.join(tmp, "out/new/sub/x.exr"), width=0)
            self.assertEqual(os.listdir(tmp), [])
            os.mkdir(os.path.join(tmp, "out"))  # a folder that was there stays
            with self.assertRaises(shadecast.Error):
                shadecast.render(SPHERE, output=os.path.join(tmp, "out/new/x.exr"), width=0)
            self.assertEqual(os.listdir(tmp), ["out"])
            self.assertEqual(os.listdir(os.path.join(tmp, "out")), [])

    def test_outputs_are_checked_against_the_inputs_first(self):
        with tempfile.TemporaryDirectory() as tmp:
            scene = os.path.join(tmp, "s.json")
            with open(scene, "w") as f:
                json.dump(SPHERE, f)
            before = open(scene).read()
            with self.assertRaises(shadecast.Error) as e:
                shadecast.render(scene, output=scene.replace(".json", ".exr"), preview=scene)
            self.assertIn("is the input file", str(e.exception))
            self.assertEqual(open(scene).read(), before)
            with self.assertRaises(shadecast.Error) as e:
                shadecast.render(scene, output=os.path.join(tmp, "x.exr"), preview=os.path.join(tmp, "./x.exr"))
            self.assertIn("is the same file as output", str(e.exception))

    def test_a_frame_too_big_for_memory_is_said_with_its_size(self):
        # 65536 x 65536 with every AOV: hundreds of GiB, beyond any machine this runs on.
        with self.assertRaises(shadecast.Error) as e:
            shadecast.render(SPHERE, width=65536, aov="z,n,p,id,terms")
        self.assertIn("65536 x 65536 frame needs about", str(e.exception))

    def test_nan_is_refused_or_never_holds(self):
        scene = json.loads(json.dumps(SPHERE))
        scene["ambient"] = [float("nan"), 0, 0]
        with self.assertRaises(shadecast.Error) as e:
            shadecast.load(scene, path="nan.json")
        self.assertIn("NaN or infinite", str(e.exception))
        mesh_scene = shadecast.load(os.path.join(SOURCE, "scenes/shading-phong.json"))
        rgba = np.array(shadecast.render(mesh_scene)["rgba"])
        self.assertTrue(shadecast.validate(mesh_scene, rgba)["held"])
        for bound in (float("nan"), float("inf")):
            with self.assertRaises(shadecast.Error) as e:
                shadecast.validate(mesh_scene, np.zeros_like(rgba), max_error=bound)
            self.assertIn("max_error", str(e.exception))
        rgba[16, 10:30, 1] = np.nan  # 20 pixels, one channel each
        report = shadecast.validate(mesh_scene, rgba)
        self.assertFalse(report["held"])
        self.assertEqual(report["nonfinite_pixels"], 20)
        self.assertIsNone(report["max_abs"])  # infinite: JSON has no inf
        with self.assertRaises(shadecast.Error) as e:
            shadecast.validate(mesh_scene, rgba, mode="bogus")
        self.assertTrue(str(e.exception).startswith("validate: mode: unknown mode"), str(e.exception))


class Version(unittest.TestCase):
    def test_version(self):
        self.assertEqual("shadecast " + shadecast.__version__, cli("--version").stdout.strip())


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
