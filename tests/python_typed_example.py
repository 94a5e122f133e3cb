# SPDX-License-Identifier: Apache-2.0
"""An ordinary user's script, type-checked by the test python_types with mypy against
the package's stub (python/shadecast/__init__.pyi): it must pass as it is."""
from typing import Any, Dict, List, Optional

import shadecast


def gouraud_against_phong(path: str, width: Optional[int] = None) -> float:
    scene: shadecast.Scene = shadecast.load(path)
    phong = shadecast.render(scene, shading="phong", width=width, flat_point=None)
    gouraud = shadecast.render(scene, shading="gouraud", width=width, aov=["z", "n"], flat_point="centroid")
    return float(abs(gouraud["rgba"] - phong["rgba"]).max())


def report(path: str) -> Dict[str, Any]:
    frame, stats = shadecast.render_with_stats(path, polygons="triangles", supersample=2, threads=None)
    names: List[str] = shadecast.option_names()
    print(repr(shadecast.load(path)), stats["kernel"], names, frame["rgba"].shape)
    return shadecast.validate(path, image=frame, max_error=None, mode="phong")


def turntable(path: str, frames: int = 4) -> List[Any]:
    scene = shadecast.load(path, normals=30, missing_textures="warn", overrides={"camera.fov_y": 30})
    camera = scene.camera
    out = []
    for k in range(frames):
        scene.camera = dict(camera, fov_y=30 + k)
        out.append(shadecast.to_srgb(shadecast.render(scene, normals=None, width=32)))
    scene.lights = [dict(light, color=[1, 0, 0]) for light in scene.lights]
    return out


try:
    print(len(turntable("scenes/shading-phong.json")))
    print(gouraud_against_phong("scenes/shading-phong.json", 64), report("scenes/shading-phong.json")["held"])
except FileNotFoundError as e:
    print("no such file:", e.filename)
except shadecast.Error as e:
    print("shadecast:", e)
