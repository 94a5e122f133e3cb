# SPDX-License-Identifier: Apache-2.0
"""ctest cli_habits: the command line as users of oiiotool, pbrt or Blender's expect it
(issue 24): one error style with the likely meaning of a typo, defaults in --help, `-`
as standard input and output, the loader's warnings in `info`, `validate --json` for
the OpenGL comparison, a progress bar with an ETA on a terminal only, and warnings for
input that is accepted but not used.

usage: test_cli_habits.py SHADECAST SOURCE_DIR"""

import hashlib
import json
import os
import pty
import re
import select
import subprocess
import sys
import tempfile
import unittest

BIN, SOURCE = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
SCENES = os.path.join(SOURCE, "scenes")


def shadecast(*args, cwd=None, stdin=None):
    return subprocess.run([BIN, *args], cwd=cwd, input=stdin, capture_output=True, text=True, timeout=300)


class ErrorStyle(unittest.TestCase):
    def assertUsageError(self, p, first_line):
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(p.stdout, "")
        self.assertEqual(p.stderr.splitlines()[0], first_line)

    def test_a_mistyped_command_is_named_with_the_nearest(self):
        self.assertUsageError(shadecast("rendr", "x.json"),
                              'shadecast: error: unknown command "rendr" (did you mean render?); '
                              "the commands are render, info, mesh, sheet, validate, assemble, scene")
        self.assertUsageError(shadecast("valdiate"),
                              'shadecast: error: unknown command "valdiate" (did you mean validate?); '
                              "the commands are render, info, mesh, sheet, validate, assemble, scene")
        # Nothing near enough: no guess.
        self.assertUsageError(shadecast("xyzzy"), 'shadecast: error: unknown command "xyzzy"; '
                              "the commands are render, info, mesh, sheet, validate, assemble, scene")

    def test_no_command(self):
        self.assertUsageError(shadecast(), "shadecast: error: no command given; "
                              "the commands are render, info, mesh, sheet, validate, assemble, scene")

    def test_a_mistyped_option_is_named_with_the_nearest(self):
        self.assertUsageError(shadecast("render", "s.json", "-o", "a.exr", "--widht", "3"),
                              "shadecast: error: render: unknown option --widht (did you mean --width?)")
        self.assertUsageError(shadecast("render", "s.json", "-o", "a.exr", "--stat"),
                              "shadecast: error: render: unknown option --stat (did you mean --stats?)")
        self.assertUsageError(shadecast("info", "s.json", "--jsno"),
                              "shadecast: error: info: unknown option --jsno (did you mean --json?)")

    def test_cli11s_own_errors_have_the_same_prefix(self):
        for args in (["render"], ["render", "s.json"], ["render", "s.json", "-o", "a.exr", "--width", "0"],
                     ["mesh", "cube", "-o", "c.obj"], ["render", "s.json", "-o", "a.exr", "--bvh", "slow"]):
            with self.subTest(args=args):
                p = shadecast(*args)
                self.assertEqual(p.returncode, 2, p.stderr)
                self.assertTrue(p.stderr.startswith(f"shadecast: error: {args[0]}: "), p.stderr)
                self.assertIn(f"Run 'shadecast {args[0]} --help' for the options.", p.stderr)

    def test_help_and_version_are_not_errors(self):
        # --help lists the six commands the usage errors name, each once, and nothing goes
        # to stderr; render --help offers each named option's values as the scene schema
        # lists them for its key; --version is the project's version in CMakeLists.txt.
        top = shadecast("--help")
        self.assertEqual((top.returncode, top.stderr), (0, ""))
        listed = re.findall(r"^  (\w+)\s{2,}\S", top.stdout.split("Subcommands:")[1], re.M)
        self.assertEqual(listed, ["render", "info", "mesh", "sheet", "validate", "assemble", "scene"])
        render = shadecast("render", "--help")
        self.assertEqual((render.returncode, render.stderr), (0, ""))
        with open(os.path.join(SOURCE, "docs/scene.schema.json")) as f:
            keys = json.load(f)["properties"]
        for option, key in (("--shading", "shading"), ("--polygons", "polygons"), ("--flat-point", "flat_point"),
                            ("--texture-filter", "texture_filter")):
            with self.subTest(option=option):
                form = re.search(re.escape(option) + r" (\S+)=the scene's", render.stdout).group(1)
                self.assertEqual(form.split("|"), keys[key]["enum"])
        with open(os.path.join(SOURCE, "CMakeLists.txt")) as f:
            version = re.search(r"project\(shadecast VERSION (\S+)", f.read()).group(1)
        v = shadecast("--version")
        self.assertEqual((v.returncode, v.stdout, v.stderr), (0, f"shadecast {version}\n", ""))


class ExitCodes(unittest.TestCase):
    """The README's table of exit codes is cli/exit_codes.h's, and each code is what the
    command line returns for its case."""

    def test_the_readme_table_is_the_header(self):
        with open(os.path.join(SOURCE, "src/cli/exit_codes.h")) as f:
            header = {int(v): n for n, v in re.findall(r"inline constexpr int exit_(\w+) = (\d+);", f.read())}
        with open(os.path.join(SOURCE, "README.md")) as f:
            section = f.read().split("## Exit codes")[1].split("\n## ")[0]
        table = [int(c) for c in re.findall(r"^\| (\d+) \|", section, re.M)]
        self.assertEqual(table, sorted(header))
        self.assertEqual(header, {0: "ok", 1: "bad_input", 2: "usage", 3: "bound_exceeded"})
        # main() returns them by name only.
        with open(os.path.join(SOURCE, "src/cli/main.cpp")) as f:
            self.assertEqual(re.findall(r"return \d+;", f.read()), [])

    def test_each_code_for_its_case(self):
        with tempfile.TemporaryDirectory() as tmp:
            scene = os.path.join(SCENES, "shading-flat.json")
            flat = os.path.join(tmp, "flat.exr")
            self.assertEqual(shadecast("render", scene, "-o", flat, "--quiet").returncode, 0)
            self.assertEqual(shadecast("info", os.path.join(tmp, "missing.json")).returncode, 1)
            self.assertEqual(shadecast("render", scene, "-o", flat, "--widht", "3").returncode, 2)
            # A flat image judged as Phong's exceeds the bound (no OpenGL needed).
            p = shadecast("validate", scene, "--image", flat, "--mode", "phong")
            self.assertEqual(p.returncode, 3, p.stdout + p.stderr)


class HelpDefaults(unittest.TestCase):
    def option_line(self, sub, option):
        text = shadecast(sub, "--help").stdout
        (line,) = [l for l in text.splitlines() if re.match(r"\s+(-\w,)?" + re.escape(option) + r"\b", l)]
        return line

    def test_defaults_are_shown(self):
        # Each default as the code has it (options.h / options.cpp), or where it comes from,
        # after CLI11's '=' (OPTION TYPE=DEFAULT).
        expected = [("render", "--threads", "=0"), ("render", "--bvh", "=auto"), ("render", "--kernel", "=auto"),
                    ("render", "--exr-compression", "=none"), ("render", "--shading", "=the scene's"),
                    ("render", "--supersample", "=the scene's"), ("validate", "--max-error", "=0.0001"),
                    ("validate", "--mode", "=all"), ("mesh", "--triangles", "=1000"), ("mesh", "--radius", "=1"),
                    ("mesh", "--minor-radius", "=0.35"), ("sheet", "--threads", "=0")]
        for sub, option, default in expected:
            with self.subTest(option=f"{sub} {option}"):
                self.assertIn(default, self.option_line(sub, option))


class StandardStreams(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def test_scene_from_stdin_resolves_meshes_against_the_working_folder(self):
        scene = os.path.join(SCENES, "shading-phong.json")
        with open(scene) as f:
            text = f.read()
        a, b = os.path.join(self.dir, "a.exr"), os.path.join(self.dir, "b.exr")
        self.assertEqual(shadecast("render", scene, "-o", a, "--width", "64", "--quiet").returncode, 0)
        # From scenes/, the scene's "meshes/..." is where the file says.
        p = shadecast("render", "-", "-o", b, "--width", "64", "--quiet", cwd=SCENES, stdin=text)
        self.assertEqual(p.returncode, 0, p.stderr)
        # The same frame, and the same provenance: the scene's hash is its text's.
        import OpenImageIO as oiio
        ia, ib = oiio.ImageInput.open(a), oiio.ImageInput.open(b)
        self.assertTrue((ia.read_image("float") == ib.read_image("float")).all())
        provenance = {x.name: x.value for x in ib.spec().extra_attribs if x.name.startswith("shadecast:")}
        self.assertEqual(provenance, {x.name: x.value for x in ia.spec().extra_attribs if x.name.startswith("shadecast:")})
        self.assertEqual(provenance["shadecast:scene_sha256"], hashlib.sha256(text.encode()).hexdigest())
        ia.close(), ib.close()
        # From elsewhere the mesh is not there, and the message says whose path it was.
        p = shadecast("render", "-", "-o", b, "--quiet", cwd=self.dir, stdin=text)
        self.assertEqual(p.returncode, 1)
        self.assertTrue(p.stderr.startswith("shadecast: error: "), p.stderr)
        self.assertIn("meshes/sphere_200_averaged.obj", p.stderr)

    def test_info_reads_stdin_and_names_it(self):
        p = shadecast("info", "-", "--json", stdin='{"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], '
                      '"up": [0, 1, 0], "fov_y": 40, "width": 8, "height": 6}, '
                      '"objects": [{"sphere": {"center": [0, 0, 0], "radius": 1}}], "lights": []}')
        self.assertEqual(p.returncode, 0, p.stderr)
        j = json.loads(p.stdout)
        self.assertEqual(j["scene"], "<stdin>")
        self.assertEqual(j["image"]["width"], 8)
        bad = shadecast("info", "-", stdin='{"camera": 1}')
        self.assertEqual(bad.returncode, 1)
        self.assertTrue(bad.stderr.startswith("shadecast: error: <stdin>: "), bad.stderr)

    def test_stats_json_to_stdout(self):
        scene = os.path.join(SCENES, "shading-phong.json")
        p = shadecast("render", scene, "-o", os.path.join(self.dir, "a.exr"), "--width", "32", "--aov", "z,face",
                      "--stats-json", "-", "--quiet")
        self.assertEqual(p.returncode, 0, p.stderr)
        j = json.loads(p.stdout)  # nothing else on stdout
        self.assertEqual(j["features"]["aovs"], ["z", "face"])  # --stats lists face; so does the JSON
        self.assertEqual(j["frames"][0]["width"], 32)
        self.assertFalse(os.path.exists(os.path.join(self.dir, "-")))

    def test_info_shows_the_loaders_warnings_once_each_naming_the_file_once(self):
        obj = os.path.join(self.dir, "tri.obj")
        with open(obj, "w") as f:
            f.write("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\ns 1\nf 1 2 3\n")  # s: no smoothing hint
        scene = os.path.join(self.dir, "s.json")
        with open(scene, "w") as f:
            json.dump({"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40,
                                  "width": 8, "height": 6}, "objects": [{"mesh": "tri.obj"}], "lights": []}, f)
        text = shadecast("info", scene)
        self.assertEqual(text.returncode, 0, text.stderr)
        (warning,) = [l for l in text.stderr.splitlines() if "`vt`" in l]
        self.assertTrue(warning.startswith("shadecast: warning: " + obj + ": skipped 2 `vt` statements"), warning)
        self.assertEqual(warning.count("tri.obj"), 1, warning)
        j = json.loads(shadecast("info", scene, "--json").stdout)
        self.assertEqual(j["warnings"], [warning[len("shadecast: warning: "):]])


class ValidateJson(unittest.TestCase):
    def test_the_opengl_comparison_as_json(self):
        scene = os.path.join(SCENES, "shading-flat.json")
        p = shadecast("validate", scene, "--mode", "flat,fixed", "--json", "-")
        if "no OpenGL" in p.stderr or "EGL" in p.stderr:
            self.skipTest(p.stderr)
        self.assertEqual(p.returncode, 0, p.stderr)
        j = json.loads(p.stdout)  # the text report went to stderr
        self.assertIn("bound: every compared pixel within 0.0001 x max(1, value)", p.stderr)
        self.assertEqual([m["mode"] for m in j["modes"]], ["flat", "fixed-function gouraud (blinn)"])
        self.assertEqual((j["scene"], j["max_error"], j["held"]), (scene, 1e-4, True))
        for m in j["modes"]:
            self.assertGreater(m["compared"], 0)
            self.assertLessEqual(m["max_abs"], 1e-4)
            self.assertEqual(m["held"], True)
        # The same report as a file, and exit 3 with held false when the bound is 0.
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "r.json")
            p = shadecast("validate", scene, "--mode", "gouraud", "--max-error", "0", "--json", out)
            self.assertEqual(p.returncode, 3, p.stderr)
            with open(out) as f:
                j = json.load(f)
            self.assertEqual((j["held"], j["modes"][0]["held"]), (False, False))
            self.assertGreater(j["modes"][0]["max_abs"], 0)


class Progress(unittest.TestCase):
    # Long enough to pass the bar's one-second threshold on any machine: one thread,
    # 144 samples a pixel (about 4 s on this project's AVX-512 machine; 36 took 1.0 s,
    # on the threshold itself, and the test failed whenever the machine was quiet).
    ARGS = ["render", os.path.join(SCENES, "showcase.json"), "--threads", "1", "--supersample", "12"]

    def test_on_a_terminal_the_bar_shows_elapsed_time_and_eta(self):
        with tempfile.TemporaryDirectory() as tmp:
            master, slave = pty.openpty()
            p = subprocess.Popen([BIN, *self.ARGS, "-o", os.path.join(tmp, "a.exr")], stderr=slave,
                                 stdout=subprocess.DEVNULL)
            os.close(slave)
            seen = b""
            while True:
                ready, _, _ = select.select([master], [], [], 300)
                if not ready:
                    break
                try:
                    chunk = os.read(master, 4096)
                except OSError:  # the child closed the terminal
                    break
                if not chunk:
                    break
                seen += chunk
            self.assertEqual(p.wait(), 0)
            os.close(master)
        text = seen.decode()
        self.assertRegex(text, r"rendering \[#* *\] +\d+%  \d+s elapsed, ETA \d+s")

    def test_silent_when_not_a_terminal(self):
        with tempfile.TemporaryDirectory() as tmp:
            p = shadecast(*self.ARGS, "-o", os.path.join(tmp, "a.exr"))
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertNotIn("rendering [", p.stderr)
        self.assertNotIn("\r", p.stderr)


class UnusedInput(unittest.TestCase):
    def test_minor_radius_of_a_sphere_is_said(self):
        with tempfile.TemporaryDirectory() as tmp:
            p = shadecast("mesh", "sphere", "-n", "80", "--minor-radius", "0.5", "-o", os.path.join(tmp, "s.obj"))
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("shadecast: warning: --minor-radius 0.5: a sphere has no tube; only a torus uses it", p.stderr)

    def test_a_torus_whose_tube_exceeds_its_radius_is_refused(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "t.obj")
            p = shadecast("mesh", "torus", "-n", "80", "--radius", "0.3", "--minor-radius", "0.5", "-o", out)
            self.assertEqual(p.returncode, 1)
            self.assertIn("shadecast: error: --minor-radius 0.5: exceeds the torus's major radius (--radius 0.3)",
                          p.stderr)
            self.assertFalse(os.path.exists(out))
            # A horn torus (the tube reaching the axis) is still a torus.
            self.assertEqual(shadecast("mesh", "torus", "-n", "80", "--radius", "0.5", "--minor-radius", "0.5",
                                       "-o", out).returncode, 0)


TRI_SCENE = """{"camera": {"position": [0, 0, 4], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40,
                       "width": 16, "height": 12},
            "shading": "phong", "objects": [{"mesh": "tri.obj"}],
            "lights": [{"type": "point", "position": [2, 2, 4], "color": [1, 1, 1]}]}"""


def scene_folder(tmp, scene=TRI_SCENE, obj="v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n"):
    with open(os.path.join(tmp, "tri.obj"), "w") as f:
        f.write(obj)
    with open(os.path.join(tmp, "s.json"), "w") as f:
        f.write(scene)
    return os.path.join(tmp, "s.json")


COMMANDS = "the commands are render, info, mesh, sheet, validate, assemble, scene"


class Suggestions(ErrorStyle):
    """Issue 32 item 8: --version's typos and other tools' spellings of it, `help`, and
    value typos, each with its likely meaning."""

    def test_version_typos_and_habits(self):
        for typed in ("--verison", "--versoin", "-V", "-v"):
            with self.subTest(typed=typed):
                self.assertUsageError(shadecast(typed), f"shadecast: error: unknown option {typed} "
                                      f"(did you mean --version?); {COMMANDS}")
        self.assertUsageError(shadecast("version"), 'shadecast: error: unknown command "version" '
                              f"(did you mean --version?); {COMMANDS}")
        self.assertUsageError(shadecast("help", "render", "sheet"), 'shadecast: error: unknown command "help" '
                              f"(did you mean --help?); {COMMANDS}")
        self.assertUsageError(shadecast("--hlep"), f"shadecast: error: unknown option --hlep "
                              f"(did you mean --help?); {COMMANDS}")

    def test_help_as_a_command_prints_the_help(self):
        for args, same_as in ((["help"], ["--help"]), (["help", "render"], ["render", "--help"]),
                              (["help", "validate"], ["validate", "--help"])):
            with self.subTest(args=args):
                p, q = shadecast(*args), shadecast(*same_as)
                self.assertEqual((p.returncode, p.stderr), (0, ""))
                self.assertEqual(p.stdout, q.stdout)
                self.assertIn("Usage:", p.stdout)

    def test_a_mistyped_value_is_named_with_the_nearest(self):
        # The tables' one message (named_values.h), from the options after the parse (exit 1) ...
        p = shadecast("render", "s.json", "-o", "a.exr", "--shading", "phnog")
        self.assertEqual(p.returncode, 1, p.stderr)
        self.assertEqual(p.stderr.splitlines()[0], 'shadecast: error: --shading: unknown mode "phnog" '
                         '(expected none, flat, gouraud or phong); did you mean "phong"?')
        p = shadecast("render", "s.json", "-o", "a.exr", "--texture-filter", "bilinaer")
        self.assertIn('did you mean "bilinear"?', p.stderr)
        # ... from CLI11's checks (exit 2) ...
        p = shadecast("render", "s.json", "-o", "a.exr", "--bvh", "fsat")
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn('unknown build "fsat" (expected auto, fast or quality); did you mean "fast"?', p.stderr)
        # ... and the scene file's keys; nothing near enough: no guess.
        with tempfile.TemporaryDirectory() as tmp:
            scene = scene_folder(tmp, TRI_SCENE.replace('"phong"', '"gourad"'))
            p = shadecast("info", scene)
            self.assertEqual(p.returncode, 1, p.stderr)
            self.assertIn('shading: unknown mode "gourad" (expected none, flat, gouraud or phong); '
                          'did you mean "gouraud"?', p.stderr)
        p = shadecast("render", "s.json", "-o", "a.exr", "--shading", "smooth")
        self.assertTrue(p.stderr.splitlines()[0].endswith("(expected none, flat, gouraud or phong)"), p.stderr)


class Refusals(ErrorStyle):
    def test_an_empty_value_is_refused_naming_the_option(self):
        # CLI11 takes '' as a value; it was read as "not given" (issue 33 family 4).
        for option in ("--normals", "--frames", "--tile", "--stats-json", "--preview", "--aov", "--exposure"):
            with self.subTest(option=option):
                self.assertUsageError(shadecast("render", "s.json", "-o", "a.exr", option, ""),
                                      f"shadecast: error: render: {option}: an empty value "
                                      "(give one, or leave the option out)")
        self.assertUsageError(shadecast("validate", "s.json", "--diff", ""),
                              "shadecast: error: validate: --diff: an empty value (give one, or leave the option out)")

    def test_a_width_beyond_64_bits_is_out_of_range(self):
        for width in ("18446744073709551616", "18446744073709551615", "9223372036854775808"):
            with self.subTest(width=width):
                p = shadecast("render", "s.json", "-o", "a.exr", "--width", width)
                self.assertEqual(p.returncode, 2, p.stderr)
                self.assertIn(f"{width}: must be an integer in [1, 65536]", p.stderr)
        with tempfile.TemporaryDirectory() as tmp:
            for width, shown in (("18446744073709551616", "1.8446744073709552e+19"),
                                 ("18446744073709551615", "18446744073709551615"), ("1e300", "1e+300")):
                with self.subTest(scene_width=width):
                    scene = scene_folder(tmp, TRI_SCENE.replace('"width": 16', f'"width": {width}'))
                    p = shadecast("info", scene)
                    self.assertEqual(p.returncode, 1, p.stderr)
                    self.assertIn(f"camera.width: must be in [1, 65536] (got {shown})", p.stderr)
            # A whole number written as a float is still not an integer.
            p = shadecast("info", scene_folder(tmp, TRI_SCENE.replace('"width": 16', '"width": 16.0')))
            self.assertIn("camera.width: must be an integer, not number", p.stderr)

    def test_help_and_version_into_a_full_device_fail(self):
        if not os.path.exists("/dev/full"):
            self.skipTest("no /dev/full")
        for args in (["--version"], ["--help"], ["render", "--help"], ["help"]):
            with self.subTest(args=args), open("/dev/full", "w") as full:
                p = subprocess.run([BIN, *args], stdout=full, stderr=subprocess.PIPE, text=True, timeout=60)
                self.assertEqual(p.returncode, 1, p.stderr)
                self.assertEqual(p.stderr, "shadecast: error: cannot write to standard output (No space left on device)\n")


class MissingTexturesEverywhere(unittest.TestCase):
    """The loader's refusal of a missing map suggests --missing-textures warn: every
    command that loads maps takes it (issue 33 family 10)."""

    def test_info_sheet_and_validate_take_what_the_refusal_suggests(self):
        with tempfile.TemporaryDirectory() as tmp:
            with open(os.path.join(tmp, "m.mtl"), "w") as f:
                f.write("newmtl a\nKd 0.5 0.5 0.5\nmap_Kd gone.png\n")
            obj = "mtllib m.mtl\nv -1 -1 0\nv 1 -1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl a\nf 1/1 2/2 3/3\n"
            scene = scene_folder(tmp, obj=obj)
            refused = shadecast("info", scene)
            self.assertEqual(refused.returncode, 1, refused.stderr)
            self.assertIn("(--missing-textures warn renders with the material's constant instead)", refused.stderr)
            for args in (["info", scene], ["sheet", scene, "-o", os.path.join(tmp, "sheet.png")],
                         ["validate", scene, "--mode", "flat"]):
                with self.subTest(command=args[0]):
                    p = shadecast(*args, "--missing-textures", "warn")
                    if args[0] == "validate":  # it says the loader's warnings nowhere; held or exceeded, not refused
                        self.assertIn(p.returncode, (0, 3), p.stderr)
                        self.assertNotIn("gone.png", p.stderr)
                        continue
                    self.assertEqual(p.returncode, 0, p.stderr)
                    self.assertIn("rendered with the material's constant alone (--missing-textures warn)", p.stderr)


class SmoothingHint(unittest.TestCase):
    BOX = "".join(f"v {x} {y} {z}\n" for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)) + \
        "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n"
    HINT = ("no smoothing groups and no normals: Gouraud and Phong average across every edge "
            "(--normals DEGREES keeps edges)")

    def info(self, obj, *args):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "box.obj")
            with open(path, "w") as f:
                f.write(obj)
            p = shadecast("info", path, *args)
            self.assertEqual(p.returncode, 0, p.stderr)
            return p, path  # the folder is gone: the path is only compared

    def test_said_for_an_obj_with_neither_s_nor_vn(self):
        p, path = self.info(self.BOX)
        self.assertEqual(p.stderr.count(self.HINT), 1, p.stderr)
        self.assertIn(f"shadecast: warning: {path}: {self.HINT}", p.stderr)
        p, path = self.info(self.BOX, "--json")
        self.assertIn(f"{path}: {self.HINT}", json.loads(p.stdout)["warnings"])

    def test_not_said_where_the_file_or_the_rule_keeps_edges(self):
        for obj, args in ((self.BOX.replace("f 1 3", "s 1\nf 1 3"), ()),
                          ("vn 0 0 1\n" + self.BOX, ()),
                          (self.BOX, ("--set", "normals=30")), (self.BOX, ("--set", "normals=faces"))):
            with self.subTest(obj=obj[:12], args=args):
                p, _ = self.info(obj, *args)
                self.assertNotIn("no smoothing groups", p.stderr)


class UnusedSettings(unittest.TestCase):
    """Accepted and not used: said once, naming the option and why, by one table
    (cli/unused_options.cpp); nothing said where it is used, or under --quiet."""

    def render(self, *args):
        with tempfile.TemporaryDirectory() as tmp:
            scene = scene_folder(tmp)
            p = shadecast("render", scene, *args, cwd=tmp)
            self.assertEqual(p.returncode, 0, p.stderr)
            return p.stderr

    def test_each_unused_setting_is_said_once(self):
        cases = [
            (["--flat-point", "first_vertex"], "--flat-point first_vertex: only flat shading uses it; this render is phong"),
            (["--shading", "flat", "--normals", "30"],
             "--normals 30: only Gouraud and Phong shading read vertex normals; this render is flat"),
            (["--shading", "none", "--specular", "blinn"], "--specular blinn: unlit shading (none) has no specular term"),
            (["--missing-textures", "warn"], "--missing-textures warn: no material of the scene names a texture file"),
            (["--texture-filter", "no_mip"], "--texture-filter no_mip: no material of the scene has a texture map"),
            (["--exposure", "1"], "--exposure 1: only a PNG or JPEG preview is exposed, and none is written; the EXR "
             "keeps the linear values (give --preview x.png)"),
        ]
        for args, warning in cases:
            with self.subTest(args=args):
                err = self.render("-o", "a.exr", *args)
                self.assertEqual(err.count("shadecast: warning: "), 1, err)
                self.assertIn(f"shadecast: warning: {warning}\n", err)
                self.assertNotIn("warning", self.render("-o", "a.exr", "--quiet", *args))

    def test_nothing_said_where_used(self):
        for args in (["--shading", "flat", "--flat-point", "first_vertex"], ["--normals", "30"],
                     ["--exposure", "1", "--preview", "p.png"], ["-o", "b.png", "--exposure", "-1"]):
            with self.subTest(args=args):
                out = [] if "-o" in args else ["-o", "a.exr"]
                self.assertNotIn("warning", self.render(*out, *args))


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
