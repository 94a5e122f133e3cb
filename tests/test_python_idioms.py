# SPDX-License-Identifier: Apache-2.0
"""ctest python_idioms: the module as a Python user expects it (issue 32 item 7, issue 33
families 4 and 10). Every render option is a keyword, from the command line's table;
a typo is Python's TypeError with a did-you-mean; help() lists the keywords and their
defaults; a missing file is a FileNotFoundError; a loaded Scene's camera and lights
are replaced without reading anything again (a 36-frame turntable, frames equal to the
command line's bit for bit); to_srgb is the PNG preview's transfer.

usage: test_python_idioms.py SHADECAST_BIN SOURCE_DIR   (PYTHONPATH: the build's python folder)"""

import inspect
import json
import math
import os
import pydoc
import re
import shutil
import subprocess
import sys
import tempfile
import unittest
import warnings

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import exr  # noqa: E402
import shadecast  # noqa: E402

CLI, SOURCE = (os.path.abspath(p) for p in sys.argv[1:3])
PHONG = os.path.join(SOURCE, "scenes/shading-phong.json")  # one mesh sphere, a point and a directional light
W = 40


def cli(*args):
    r = subprocess.run([CLI, *args], capture_output=True, text=True)
    return r


def cli_rgba(tmp, *args, frame=None):
    """`shadecast render ARGS -o x.exr`'s RGBA (with --cameras: frame `frame`'s), as OpenImageIO reads it."""
    out = os.path.join(tmp, "cli.exr" if frame is None else "cli-###.exr")
    r = cli("render", *args, "-o", out, "--quiet")
    if r.returncode != 0:
        raise AssertionError(r.stderr)
    c = exr.read_channels(out if frame is None else out.replace("###", f"{frame:03}"))
    return np.dstack([c[k] for k in "RGBA"])


def provenance(path):
    """The shadecast:* attributes of an EXR's header, as OpenImageIO reads them."""
    import OpenImageIO as oiio
    inp = oiio.ImageInput.open(path)
    spec = inp.spec()
    inp.close()
    return {a.name: a.value for a in spec.extra_attribs if a.name.startswith("shadecast:")}


def cli_render_options():
    """The long options `shadecast render --help` lists, as Python spells them."""
    text = cli("render", "--help").stdout
    return [n.replace("-", "_") for n in re.findall(r"^\s+(?:-\w,)?--([a-z][a-z-]*)", text, re.M)]


class Keywords(unittest.TestCase):
    def test_every_render_option_of_the_command_line_is_a_keyword(self):
        names = shadecast.option_names()
        # Not the render's own options: its outputs (exposure too, a keyword of render()
        # and render_with_stats() only) and what it prints.
        outputs = {"output", "preview", "exr_compression", "exposure", "quiet", "stats", "stats_json", "tile",
                   "cameras", "frame", "frames", "skip_existing", "bvh", "set", "help"}
        want = [n for n in cli_render_options() if n not in outputs]
        self.assertEqual(sorted(names), sorted(want))
        self.assertIn("normals", names)
        self.assertIn("missing_textures", names)
        self.assertFalse([n for n in names if "-" in n], names)
        params = inspect.signature(shadecast.render).parameters
        for n in names:
            self.assertEqual(params[n].kind, inspect.Parameter.KEYWORD_ONLY, n)

    def test_normals_is_the_command_lines_normals(self):
        with tempfile.TemporaryDirectory() as tmp:
            for rule in ("faces", 30):
                py = shadecast.render(PHONG, shading="gouraud", width=W, normals=rule)["rgba"]
                self.assertTrue(exr.same_bits(py, cli_rgba(tmp, PHONG, "--shading", "gouraud", "--width", str(W),
                                                           "--normals", str(rule))), rule)
            smooth = shadecast.render(PHONG, shading="gouraud", width=W)["rgba"]
            self.assertFalse(np.array_equal(smooth, py))  # the option is applied, not dropped

    def test_missing_textures_warn_renders_what_error_refuses(self):
        with tempfile.TemporaryDirectory() as tmp:
            with open(os.path.join(tmp, "quad.obj"), "w") as f:
                f.write("mtllib quad.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                        "usemtl m\nf 1/1 2/2 3/3 4/4\n")
            with open(os.path.join(tmp, "quad.mtl"), "w") as f:
                f.write("newmtl m\nKd 0.5 0.5 0.5\nmap_Kd gone.png\n")
            obj = os.path.join(tmp, "quad.obj")
            with self.assertRaisesRegex(shadecast.Error, "gone.png"):
                shadecast.render(obj, width=16)
            f = shadecast.render(obj, width=16, missing_textures="warn")
            self.assertTrue(exr.same_bits(f["rgba"], cli_rgba(tmp, obj, "--width", "16", "--missing-textures", "warn")))

    def test_overrides_are_the_command_lines_set(self):
        with tempfile.TemporaryDirectory() as tmp:
            py = shadecast.render(PHONG, width=W, overrides={"camera.fov_y": 30, "lights[0].color": [1, 0, 0]})
            want = cli_rgba(tmp, PHONG, "--width", str(W), "--set", "camera.fov_y=30", "--set", "lights[0].color=[1,0,0]")
            self.assertTrue(exr.same_bits(py["rgba"], want))
            self.assertFalse(np.array_equal(py["rgba"], shadecast.render(PHONG, width=W)["rgba"]))
        # A bad key: the command line's message for it, word for word after the option.
        r = cli("info", PHONG, "--set", "lights[5].color=[1,0,0]")
        with self.assertRaises(shadecast.Error) as e:
            shadecast.load(PHONG, overrides={"lights[5].color": [1, 0, 0]})
        self.assertIn(str(e.exception).split("lights[5].color")[-1], r.stderr)
        self.assertIn("lights has 2 items", str(e.exception))

    def test_an_output_records_the_command_lines_provenance(self):
        with tempfile.TemporaryDirectory() as tmp:
            mine, theirs = os.path.join(tmp, "py.exr"), os.path.join(tmp, "cli.exr")
            shadecast.render(PHONG, output=mine, width=W, normals=30,
                             overrides={"camera.fov_y": 30, "lights[0].color": [1, 0, 0]})
            r = cli("render", PHONG, "-o", theirs, "--width", str(W), "--normals", "30", "--set", "camera.fov_y=30",
                    "--set", "lights[0].color=[1,0,0]", "--quiet")
            self.assertEqual(r.returncode, 0, r.stderr)
            want = provenance(theirs)
            self.assertIn("set:camera.fov_y=30", want["shadecast:settings"])
            self.assertEqual(provenance(mine), want)
            # Other lights are recorded as --set lights=[...] would record them.
            scene = shadecast.load(PHONG)
            scene.lights = [dict(scene.lights[0], color=[0, 1, 0])]
            shadecast.render(scene, output=mine, width=W)
            self.assertIn('set:lights=[{"attenuation":[1,0,0],"color":[0,1,0],"position":[3,3,4],"type":"point"}]',
                          provenance(mine)["shadecast:settings"])

    def test_load_options_need_a_scene_that_is_read(self):
        scene = shadecast.load(PHONG)
        with self.assertRaisesRegex(TypeError, "normals="):
            shadecast.render(scene, normals="faces")
        with self.assertRaisesRegex(TypeError, "overrides="):
            shadecast.render(scene, overrides={"camera.fov_y": 30})


class Refusals(unittest.TestCase):
    def test_a_typo_is_a_type_error_with_the_python_spelling(self):
        with self.assertRaises(TypeError) as e:
            shadecast.render(PHONG, shadin="flat")
        self.assertTrue(str(e.exception).startswith("render() got an unexpected keyword argument"), str(e.exception))
        self.assertIn("did you mean 'shading'?", str(e.exception))
        self.assertIn("'shadin'", str(e.exception))
        self.assertNotIn("--", str(e.exception))
        with self.assertRaisesRegex(TypeError, "did you mean 'flat_point'"):
            shadecast.render(PHONG, **{"flat-point": "centroid"})
        with self.assertRaisesRegex(TypeError, "did you mean 'missing_textures'"):
            shadecast.validate(PHONG, image=np.zeros((4, 4, 4), np.float32), missing_texture="warn")

    def test_a_value_of_the_wrong_type_is_a_type_error(self):
        for kw in ({"width": "64"}, {"width": 64.0}, {"width": True}, {"threads": False}, {"shading": 3},
                   {"aov": ["z", 1]}, {"normals": True}, {"overrides": [("camera.fov_y", 30)]}):
            with self.assertRaises(TypeError, msg=kw):
                shadecast.render(PHONG, **kw)
        with self.assertRaisesRegex(TypeError, "max_error"):
            shadecast.validate(PHONG, image=np.zeros((4, 4, 4), np.float32), max_error=True)
        with self.assertRaisesRegex(TypeError, "path"):
            shadecast.load({"camera": {}}, path=5)

    def test_exr_compression_without_an_exr_is_warned(self):
        with tempfile.TemporaryDirectory() as tmp:
            for output in (None, os.path.join(tmp, "x.png")):
                with self.assertWarnsRegex(UserWarning, "exr_compression='zip' is not used"):
                    shadecast.render(PHONG, output=output, width=8, exr_compression="zip")
            with self.assertWarns(UserWarning) as w:
                shadecast.render(PHONG, width=8, exr_compression="zip")
            self.assertEqual(w.filename, __file__)  # said at the caller's line
            with warnings.catch_warnings():
                warnings.simplefilter("error")
                shadecast.render(PHONG, output=os.path.join(tmp, "x.exr"), width=8, exr_compression="zip")

    def test_a_missing_file_is_a_file_not_found_error(self):
        with tempfile.TemporaryDirectory() as tmp:
            gone = os.path.join(tmp, "gone.json")
            with self.assertRaises(FileNotFoundError) as e:
                shadecast.load(gone)
            self.assertIsInstance(e.exception, shadecast.Error)
            self.assertEqual(e.exception.filename, gone)
            self.assertEqual(str(e.exception), cli("info", gone).stderr.strip().removeprefix("shadecast: error: "))
            scene = os.path.join(tmp, "s.json")
            with open(scene, "w") as f:
                json.dump({"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40,
                                      "width": 8, "height": 8}, "objects": [{"mesh": "nope.obj"}], "lights": []}, f)
            with self.assertRaisesRegex(FileNotFoundError, "nope.obj"):
                shadecast.render(scene)
            # Not every error is one: a file that is there and bad is not.
            with open(scene, "w") as f:
                f.write("{")
            with self.assertRaises(shadecast.Error) as e:
                shadecast.load(scene)
            self.assertNotIsInstance(e.exception, FileNotFoundError)

    def test_a_dict_that_is_not_a_frame_is_said(self):
        with self.assertRaises(ValueError) as e:
            shadecast.validate(PHONG, image={"RGBA": np.zeros((4, 4, 4), np.float32)})
        self.assertIn('"rgba"', str(e.exception))
        self.assertNotIsInstance(e.exception, KeyError)

    def test_a_bad_path_does_not_print_the_scene(self):
        with open(PHONG) as f:
            d = json.load(f)
        with self.assertRaises(TypeError) as e:
            shadecast.load(d, path=5)
        self.assertNotIn("objects", str(e.exception))
        self.assertLess(len(str(e.exception)), 120)

    def test_more_threads_than_cpus_are_the_cpus_said_once_without_tbbs_warning(self):
        code = ("import warnings, shadecast\nwith warnings.catch_warnings(record=True) as w:\n"
                "    warnings.simplefilter('always')\n"
                "    shadecast.render(%r, width=8, threads=4096)\nprint('|'.join(str(x.message) for x in w))" % PHONG)
        r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertNotIn("TBB", r.stderr + r.stdout)
        cpus = len(os.sched_getaffinity(0))
        if cpus < 4096:
            self.assertEqual(r.stdout.strip(), f"threads=4096: this process may use {cpus} CPUs; using {cpus} threads")


class Help(unittest.TestCase):
    def test_help_lists_every_keyword_with_the_command_lines_default(self):
        text = pydoc.render_doc(shadecast.render, renderer=pydoc.plaintext)
        helptext = cli("render", "--help").stdout
        for name in shadecast.option_names():
            self.assertIn(f"{name}=None", text)  # the signature
            line = next(l for l in text.splitlines() if l.strip().startswith(name + ":"))
            # The default --help shows for the option, where it shows one.
            m = re.search(r"--%s\b[^\n]*\[([^\]]*)\]\s*$" % name.replace("_", "-"), helptext, re.M)
            if m and m.group(1):
                self.assertIn(f"(default: {m.group(1)})", line)
        self.assertIn("overrides=None", text)

    def test_the_signature_is_the_stubs(self):
        import ast
        with open(os.path.join(os.path.dirname(shadecast.__file__), "__init__.pyi")) as f:
            stub = {d.name: d for d in ast.parse(f.read()).body if isinstance(d, ast.FunctionDef)}
        for name in ("render", "render_with_stats", "validate"):
            sig = inspect.signature(getattr(shadecast, name)).parameters.values()
            self.assertEqual([p.name for p in sig if p.kind == inspect.Parameter.KEYWORD_ONLY],
                             [a.arg for a in stub[name].args.kwonlyargs], name)
            self.assertEqual([p.name for p in sig if p.kind != inspect.Parameter.KEYWORD_ONLY],
                             [a.arg for a in stub[name].args.args], name)


class Stats(unittest.TestCase):
    def test_features_are_a_dict_as_stats_json_writes_them(self):
        _, stats = shadecast.render_with_stats(PHONG, width=W, shading="gouraud")
        with tempfile.TemporaryDirectory() as tmp:
            js = os.path.join(tmp, "s.json")
            r = cli("render", PHONG, "--width", str(W), "--shading", "gouraud", "-o", os.path.join(tmp, "x.exr"),
                    "--stats-json", js, "--quiet")
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(js) as f:
                want = json.load(f)["features"]
        self.assertIsInstance(stats["features"], dict)
        self.assertEqual(stats["features"], want)
        self.assertEqual(stats["features"]["lights"], 2)


def orbit(camera, k, frames=36):
    """Frame k of a turntable: the camera turned k * 10 degrees about +Y through look_at."""
    (x, y, z), (cx, _, cz) = camera["position"], camera["look_at"]
    a = 2 * math.pi * k / frames
    dx, dz = x - cx, z - cz
    return dict(camera, position=[cx + dx * math.cos(a) + dz * math.sin(a), y, cz - dx * math.sin(a) + dz * math.cos(a)])


class CameraAndLights(unittest.TestCase):
    def test_a_turntable_of_36_frames_reads_nothing_again_and_is_the_command_lines(self):
        with tempfile.TemporaryDirectory() as tmp:
            # The scene and its mesh in a folder of their own, removed once loaded: a
            # frame that read either again would fail.
            os.mkdir(os.path.join(tmp, "meshes"))
            scene_path = os.path.join(tmp, "scene.json")
            shutil.copy(PHONG, scene_path)
            shutil.copy(os.path.join(SOURCE, "scenes/meshes/sphere_200_averaged.obj"), os.path.join(tmp, "meshes"))
            scene = shadecast.load(scene_path)
            first = scene.camera
            shutil.rmtree(os.path.join(tmp, "meshes"))
            os.remove(scene_path)
            with self.assertRaises(FileNotFoundError):  # the control: a reload would fail
                shadecast.load(scene_path)
            frames = []
            for k in range(36):
                scene.camera = orbit(first, k)
                frames.append(shadecast.render(scene, width=W)["rgba"].copy())
            self.assertEqual(len({f.tobytes() for f in frames}), 36)  # each frame its own view
            # `render --cameras` of the same cameras (its first the scene's own, the origin
            # positions are relative to, as Scene's are): frames k + 1.
            shutil.copy(PHONG, scene_path)
            os.mkdir(os.path.join(tmp, "meshes"))
            shutil.copy(os.path.join(SOURCE, "scenes/meshes/sphere_200_averaged.obj"), os.path.join(tmp, "meshes"))
            cams = os.path.join(tmp, "cams.json")
            with open(cams, "w") as f:
                json.dump([first] + [orbit(first, k) for k in range(36)], f)
            for k in (0, 9, 23):
                want = cli_rgba(tmp, scene_path, "--width", str(W), "--cameras", cams, "--frame", str(k + 1), frame=k + 1)
                self.assertTrue(exr.same_bits(frames[k], want), k)

    def test_a_camera_is_the_command_lines_set_and_leaves_the_scene_as_it_was(self):
        scene = shadecast.load(PHONG)
        with open(PHONG) as f:
            want = json.load(f)["camera"]
        self.assertEqual(scene.camera, {k: (v if not isinstance(v, list) else [float(x) for x in v])
                                        for k, v in want.items()})
        narrow = scene.with_camera(dict(scene.camera, fov_y=25, look_at=[0.25, 0, 0]))
        self.assertEqual(scene.camera["fov_y"], 36)  # a new value; this one unchanged
        self.assertEqual(narrow.camera["fov_y"], 25)
        with tempfile.TemporaryDirectory() as tmp:
            self.assertTrue(exr.same_bits(shadecast.render(narrow, width=W)["rgba"],
                                          cli_rgba(tmp, PHONG, "--width", str(W), "--set", "camera.fov_y=25",
                                                   "--set", "camera.look_at=[0.25,0,0]")))
        with self.assertRaisesRegex(shadecast.Error, "fov_y"):
            scene.camera = dict(scene.camera, fov_y=-1)
        self.assertEqual(scene.camera["fov_y"], 36)  # a refused camera changes nothing

    def test_lights_are_the_command_lines_set(self):
        scene = shadecast.load(PHONG)
        with open(PHONG) as f:
            file_lights = json.load(f)["lights"]
        lights = scene.lights
        self.assertEqual([l["type"] for l in lights], [l["type"] for l in file_lights])
        self.assertEqual(lights[0]["position"], [3.0, 3.0, 4.0])
        same = shadecast.render(scene.with_lights(lights), width=W)["rgba"]
        self.assertTrue(exr.same_bits(same, shadecast.render(scene, width=W)["rgba"]))  # read back exactly
        lights[0]["color"] = [1, 0, 0]
        lights[1]["direction"] = [-1, 0.5, -0.5]
        scene.lights = lights
        with tempfile.TemporaryDirectory() as tmp:
            want = cli_rgba(tmp, PHONG, "--width", str(W), "--set", "lights[0].color=[1,0,0]",
                            "--set", "lights[1].direction=[-1,0.5,-0.5]")
        self.assertTrue(exr.same_bits(shadecast.render(scene, width=W)["rgba"], want))
        with self.assertRaisesRegex(shadecast.Error, r"lights\[0\]\.color"):
            scene.lights = [{"type": "point", "position": [0, 0, 0], "color": [1, -1, 0]}]
        self.assertEqual(scene.light_names, ["0", "1"])


class Srgb(unittest.TestCase):
    def test_to_srgb_is_the_formula_in_double(self):
        x = np.concatenate([np.linspace(-0.25, 1.25, 200001), [np.nan, np.inf, -np.inf, 0.0031308, 1.0]])
        rgb = np.repeat(x.astype(np.float32)[:, None], 3, axis=1)
        for stops in (0, -2, 1.5):
            with self.subTest(exposure=stops):
                codes = shadecast.to_srgb(rgb, exposure=stops)
                self.assertEqual(codes.dtype, np.uint8)
                self.assertEqual(codes.shape, rgb.shape)
                c = np.nan_to_num(rgb[:, 0].astype(np.float64), nan=0.0, posinf=1.0, neginf=0.0) * 2.0 ** stops
                c = np.clip(c, 0, 1)
                c[np.isinf(rgb[:, 0]) & (rgb[:, 0] > 0)] = 0  # not finite: 0, as the preview writes it
                v = np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1 / 2.4) - 0.055) * 255
                want = np.floor(v + 0.5)
                # Exact wherever float's rounding cannot reach a half: within 1e-3 of one, one code either way.
                near_half = np.abs(v - np.floor(v) - 0.5) < 1e-3
                self.assertTrue(np.array_equal(codes[~near_half, 0], want[~near_half]))
                self.assertLessEqual(np.abs(codes[near_half, 0].astype(int) - want[near_half]).max(initial=0), 1)
        codes = shadecast.to_srgb(rgb)
        self.assertEqual(list(codes[-5:, 0]), [0, 0, 0, round(0.0031308 * 12.92 * 255), 255])

    def test_exposure_is_the_command_lines(self):
        # preview= at exposure= is `render --preview P --exposure EV`'s PNG byte for byte,
        # and to_srgb(frame, exposure=EV) its codes; the EXR is the frame unexposed.
        import OpenImageIO as oiio

        def codes(path):
            return np.asarray(oiio.ImageBuf(path).get_pixels(oiio.UINT8))
        with tempfile.TemporaryDirectory() as tmp:
            mine, theirs = os.path.join(tmp, "py.png"), os.path.join(tmp, "cli.png")
            f = shadecast.render(PHONG, width=W, preview=mine, exposure=1.5)
            r = cli("render", PHONG, "--width", str(W), "-o", os.path.join(tmp, "c.exr"), "--preview", theirs,
                    "--exposure", "1.5", "--quiet")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertTrue(np.array_equal(codes(mine), codes(theirs)))
            self.assertTrue(np.array_equal(shadecast.to_srgb(f, exposure=1.5), codes(mine)[..., :3]))
            self.assertFalse(np.array_equal(shadecast.to_srgb(f), codes(mine)[..., :3]))  # it was exposed
            self.assertTrue(np.array_equal(f["rgba"], shadecast.render(PHONG, width=W)["rgba"]))

    def test_exposure_is_checked_and_an_unused_one_said(self):
        with self.assertRaisesRegex(TypeError, "exposure: expected a number"):
            shadecast.render(PHONG, width=W, exposure=True)
        with self.assertRaisesRegex(TypeError, "did you mean 'exposure'"):
            shadecast.render(PHONG, width=W, exposre=1)
        with self.assertRaisesRegex(shadecast.Error, r"exposure 65: must be a number of stops in \[-64, 64\]"):
            shadecast.to_srgb(np.zeros((2, 2, 3), np.float32), exposure=65)
        with tempfile.TemporaryDirectory() as tmp:
            with self.assertRaisesRegex(shadecast.Error, "exposure inf"):
                shadecast.render(PHONG, width=W, preview=os.path.join(tmp, "p.png"), exposure=math.inf)
            self.assertEqual(os.listdir(tmp), [])
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                shadecast.render(PHONG, width=W, output=os.path.join(tmp, "x.exr"), exposure=1)
            self.assertIn("exposure=1.0 is not used", " ".join(str(w.message) for w in caught))

    def test_to_srgb_is_the_png_preview(self):
        import OpenImageIO as oiio
        with tempfile.TemporaryDirectory() as tmp:
            png = os.path.join(tmp, "x.png")
            f = shadecast.render(PHONG, width=W, preview=png)
            stored = np.asarray(oiio.ImageBuf(png).get_pixels(oiio.UINT8))
            self.assertTrue(np.array_equal(shadecast.to_srgb(f), stored[..., :3]))
            self.assertTrue(np.array_equal(shadecast.to_srgb(f["rgba"]), stored[..., :3]))


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
