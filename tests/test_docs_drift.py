# SPDX-License-Identifier: Apache-2.0
"""ctest docs_drift: the docs test (test_docs.py) fails when a page drifts from the
program. Each case writes a page into a copy of the source tree, first as the program
behaves (the docs test must pass it), then broken on purpose (it must fail, saying why).

usage: test_docs_drift.py BUILD_DIR SOURCE_DIR"""

import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

BUILD, SOURCE = (os.path.abspath(p) for p in sys.argv[1:3])
DOCS_TEST = os.path.join(SOURCE, "tests", "test_docs.py")

# A command whose words are known without the program: a plane of 8 triangles is a
# 2 x 2 grid of squares, each cut in two, on 3 x 3 vertices.
MESH = "```sh run\nbuild/shadecast mesh plane -n 8 -o out/plane.obj\n```\n"  # out/: the examples' folder


def page(body):
    return "# A page\n\nSome prose.\n\n" + body + "\nMore prose.\n"


# (name, the page as the program behaves, the page broken, what the failure must say)
CASES = [
    ("an output that drifts",
     page(MESH + "```text output\nwrote out/plane.obj (8 triangles, 9 vertices)\n```\n"),
     page(MESH + "```text output\nwrote out/plane.obj (18 triangles, 9 vertices)\n```\n"),
     r"expected:\nwrote out/plane.obj \(18 triangles"),
    ("a wildcard and a measured number",
     page(MESH + "```text output\nwrote ... (~8 triangles, ~9 vertices)\n```\n"),
     page(MESH + "```text output\nwrote ... (~8 squares, ~9 vertices)\n```\n"),
     r"got:\nwrote out/plane.obj"),
    ("a command that writes outside the examples' folder",
     page(MESH),
     page(MESH.replace("out/plane.obj", "plane.obj")),
     r"its commands wrote outside out/ \(the examples' folder\): plane.obj"),
    ("an exit status that drifts",
     page("```sh run exit=1\nbuild/shadecast info no-such-scene.json\n```\n"),
     page("```sh run\nbuild/shadecast info no-such-scene.json\n```\n"),
     r"exit status 1, the page says 0"),
    ("a synopsis that leaves an option out",
     page("```sh usage\nbuild/shadecast info SCENE.json [--set KEY=VALUE] [--json] [--missing-textures error|warn]\n```\n"),
     page("```sh usage\nbuild/shadecast info SCENE.json [--set KEY=VALUE] [--missing-textures error|warn]\n```\n"),
     r"shadecast info: --json is in --help, not in the synopsis"),
    ("a synopsis with an option the program lacks",
     page("```sh usage\nbuild/shadecast mesh sphere|torus|plane -n N [--radius R] [--minor-radius r] [--no-normals] "
          "-o FILE.obj\n```\n"),
     page("```sh usage\nbuild/shadecast mesh sphere|torus|plane -n N [--radius R] [--minor-radius r] [--no-normals] "
          "[--seed S] -o FILE.obj\n```\n"),
     r"--seed is in the synopsis, not in --help"),
    ("a block left unmarked",
     page("```sh run\ntrue\n```\n"),
     page("```sh\ntrue\n```\n"),
     r"block with no marker"),
    ("a Python example whose output drifts",
     page("```python run\nimport shadecast\nprint(shadecast.option_names()[:2])\n```\n"
          "```text output\n['shading', 'specular']\n```\n"),
     page("```python run\nimport shadecast\nprint(shadecast.option_names()[:2])\n```\n"
          "```text output\n['shading', 'specular_model']\n```\n"),
     r"\['shading', 'specular_model'\]"),
    ("a scene example the loader refuses",
     page('```json run\n{"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, '
          '"width": 8, "height": 8}, "objects": [{"sphere": {"center": [0, 0, 0], "radius": 1}}], "lights": []}\n```\n'),
     page('```json run\n{"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, '
          '"width": 8, "height": 8}, "shading": "phnog", "objects": [{"sphere": {"center": [0, 0, 0], "radius": 1}}], "lights": []}\n```\n'),
     r"exit status 1, the page says 0.*shading"),
]


class DocsTestFailsOnDrift(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="shadecast-drift-")
        cls.source = os.path.join(cls.tmp.name, "src")
        shutil.copytree(SOURCE, cls.source, ignore=lambda d, names: [
            n for n in names if d == SOURCE and (n.startswith("build") or n == ".git")])

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def docs_test(self, text):
        with open(os.path.join(self.source, "docs", "drift.md"), "w") as f:
            f.write(text)
        return subprocess.run([sys.executable, DOCS_TEST, BUILD, self.source, "docs/drift.md"],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=300)

    def test_each_drift_fails(self):
        for name, good, broken, why in CASES:
            with self.subTest(case=name):
                passed = self.docs_test(good)
                self.assertEqual(passed.returncode, 0, passed.stdout)
                failed = self.docs_test(broken)
                self.assertNotEqual(failed.returncode, 0, failed.stdout)
                self.assertRegex(failed.stdout, re.compile(why, re.S))

    def test_a_real_page_broken_on_purpose_fails(self):
        # docs/spec.md's scene, with its shading mode misspelt as a user might.
        with open(os.path.join(SOURCE, "docs", "spec.md")) as f:
            spec = f.read()
        self.assertEqual(self.docs_test(spec).returncode, 0)
        broken = spec.replace('"shading": "phong"', '"shading": "phnog"', 1)
        self.assertNotEqual(broken, spec)
        failed = self.docs_test(broken)
        self.assertNotEqual(failed.returncode, 0, failed.stdout)
        self.assertIn('phnog', failed.stdout)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
