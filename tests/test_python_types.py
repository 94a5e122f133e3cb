# SPDX-License-Identifier: Apache-2.0
"""ctest python_types: the module as Python users expect it (issue 24). Keywords are
spelled with underscores (flat_point=) and None means the default; repr(Scene) names
the path, the counts and the settings; and the type hints (python/shadecast/__init__.pyi,
with py.typed) pass Debian's mypy on an ordinary script and catch a wrong one.

usage: test_python_types.py SOURCE_DIR   (PYTHONPATH: the build's python folder)"""

import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import shadecast

SOURCE = os.path.abspath(sys.argv[1])
SCENE = os.path.join(SOURCE, "scenes/polygons.json")  # quads and n-gons: flat_point matters


class Keywords(unittest.TestCase):
    def test_flat_point_with_an_underscore_is_the_command_lines_flat_point(self):
        a = shadecast.render(SCENE, shading="flat", width=96, flat_point="first_vertex")["rgba"]
        c = shadecast.render(SCENE, shading="flat", width=96, flat_point="centroid")["rgba"]
        self.assertFalse(np.array_equal(a, c))  # the option is applied, not dropped
        with self.assertRaisesRegex(TypeError, "did you mean 'flat_point'"):  # Python's spelling only
            shadecast.render(SCENE, shading="flat", width=96, **{"flat-point": "first_vertex"})

    def test_none_is_the_default(self):
        with open(SCENE) as f:
            cam = json.load(f)["camera"]
        a = shadecast.render(SCENE, width=None, height=None, shading=None, aov=None, threads=None)
        self.assertEqual(a["rgba"].shape, (cam["height"], cam["width"], 4))
        b = shadecast.render(SCENE)
        self.assertTrue(np.array_equal(a["rgba"], b["rgba"]))

    def test_a_misspelt_keyword_is_refused_with_the_nearest_name(self):
        with self.assertRaisesRegex(TypeError, "unexpected keyword argument 'flat_pont'; did you mean 'flat_point'"):
            shadecast.render(SCENE, flat_pont="centroid")


class Repr(unittest.TestCase):
    def test_repr_names_the_path_counts_and_settings(self):
        path = os.path.join(SOURCE, "scenes/shading-phong.json")
        with open(path) as f:
            desc = json.load(f)
        obj = os.path.join(SOURCE, "scenes", desc["objects"][0]["mesh"])
        with open(obj) as f:
            triangles = sum(len(l.split()) - 3 for l in f if l.startswith("f "))  # a fan of each face
        cam = desc["camera"]
        text = repr(shadecast.load(path))
        self.assertTrue(text.startswith("<shadecast.Scene " + path + ": "), text)
        self.assertIn(f"1 object (1 mesh, 0 spheres), {triangles} triangles, {len(desc['lights'])} lights", text)
        self.assertIn(f"{desc['shading']} shading, phong specular, {cam['width']} x {cam['height']}, supersample 1",
                      text)


MYPY = shutil.which("mypy")


@unittest.skipUnless(MYPY, "Debian's mypy is not installed (scripts/install-deps.sh installs it)")
class TypeHints(unittest.TestCase):
    def mypy(self, source):
        with tempfile.TemporaryDirectory() as tmp:
            script = os.path.join(tmp, "example.py")
            with open(script, "w") as f:
                f.write(source)
            p = subprocess.run([MYPY, "--strict", "--no-incremental", "--cache-dir", os.path.join(tmp, "cache"), script],
                               capture_output=True, text=True, env=dict(os.environ, MYPYPATH=os.environ["PYTHONPATH"]))
        return p.returncode, p.stdout + p.stderr

    def test_the_stub_is_installed_beside_the_module(self):
        folder = os.path.dirname(shadecast.__file__)
        self.assertTrue(os.path.isfile(os.path.join(folder, "__init__.pyi")))
        self.assertTrue(os.path.isfile(os.path.join(folder, "py.typed")))

    def test_the_stubs_keywords_are_the_render_options(self):
        # The stub writes render()'s, render_with_stats()'s and validate()'s keyword-only
        # arguments out by hand; they must be the options table's, in its order.
        import ast
        with open(os.path.join(os.path.dirname(shadecast.__file__), "__init__.pyi")) as f:
            stub = ast.parse(f.read())
        # render()'s two also take the preview's exposure.
        want = ["overrides", *shadecast.option_names()]
        functions = {d.name: d for d in stub.body if isinstance(d, ast.FunctionDef)}
        for name, extra in (("render", ["exposure"]), ("render_with_stats", ["exposure"]), ("validate", [])):
            self.assertEqual([a.arg for a in functions[name].args.kwonlyargs], [want[0], *extra, *want[1:]], name)

    def test_an_ordinary_script_type_checks(self):
        with open(os.path.join(SOURCE, "tests/python_typed_example.py")) as f:
            code, out = self.mypy(f.read())
        self.assertEqual(code, 0, out)

    def test_a_wrong_call_is_caught(self):
        code, out = self.mypy('import shadecast\nshadecast.render("s.json", width="wide")\n'
                              'shadecast.render("s.json", flat_pont="centroid")\n')
        self.assertNotEqual(code, 0, out)
        self.assertIn('"width"', out)
        self.assertIn('"flat_pont"', out)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
