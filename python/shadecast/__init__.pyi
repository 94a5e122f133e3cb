# SPDX-License-Identifier: Apache-2.0
# Type hints of the shadecast package (docs/python.md), checked by the test
# python_types (mypy against tests/python_typed_example.py). The render options are
# the command line's (`shadecast render --help`), spelled with underscores; None means
# the option's default. The names each option takes are its table's
# (shadecast/base/named_values.h), held to them by tests/test_value_tables.cpp.
import os
from typing import Any, Dict, List, Literal, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
DEFAULT_MAX_ERROR: float
DEFAULT_EXR_COMPRESSION: str
__all__: List[str]

class Error(RuntimeError): ...
class FileNotFound(Error, FileNotFoundError): ...

Camera = Dict[str, Any]  # position, look_at, up, fov_y, width, height (docs/scene-format.md)
Light = Dict[str, Any]   # type, name, position, direction, color, attenuation, cutoff_deg, exponent

class Scene:
    """A loaded, prepared scene: render it many ways."""
    @property
    def path(self) -> str: ...
    @property
    def light_names(self) -> List[str]: ...
    @property
    def camera(self) -> Camera: ...
    @camera.setter
    def camera(self, camera: Camera) -> None: ...
    @property
    def lights(self) -> List[Light]: ...
    @lights.setter
    def lights(self, lights: List[Light]) -> None: ...
    def describe(self) -> str: ...
    def summary(self) -> str: ...

SceneLike = Union[str, os.PathLike[str], Dict[str, Any], Scene]
PathLike = Union[str, os.PathLike[str]]
# A list is the command line's comma-separated text (aov=["z", "n"]).
Names = Union[str, Sequence[str]]
# What render() returns: "rgba" (H, W, 4) float32, the AOVs and layers asked for, and
# "window" (x0, y0, full_width, full_height).
Frame = Dict[str, Any]
# The lossless EXR codecs (render --exr-compression); None: the default.
Compression = Literal["none", "rle", "zips", "zip", "piz"]

def option_names() -> List[str]: ...
def load(
    scene: SceneLike,
    path: Optional[PathLike] = ...,
    *,
    normals: Union[None, Literal["obj", "all", "faces"], float] = ...,
    missing_textures: Optional[Literal["error", "warn"]] = ...,
    overrides: Optional[Dict[str, Any]] = ...,
) -> Scene: ...
def to_srgb(rgba: Union[Frame, npt.NDArray[Any]], exposure: float = ...) -> npt.NDArray[np.uint8]: ...
def render(
    scene: SceneLike,
    output: Optional[PathLike] = ...,
    preview: Optional[PathLike] = ...,
    exr_compression: Optional[Compression] = ...,
    *,
    overrides: Optional[Dict[str, Any]] = ...,
    exposure: Optional[float] = ...,
    shading: Optional[Literal["none", "flat", "gouraud", "phong"]] = ...,
    specular: Optional[Literal["phong", "blinn"]] = ...,
    polygons: Optional[Literal["lecture", "triangles"]] = ...,
    flat_point: Optional[Literal["centroid", "first_vertex"]] = ...,
    texture_filter: Optional[Literal["trilinear", "bilinear", "no_mip"]] = ...,
    width: Optional[int] = ...,
    height: Optional[int] = ...,
    supersample: Optional[int] = ...,
    threads: Optional[int] = ...,
    aov: Optional[Names] = ...,
    kernel: Optional[Literal["auto", "generic"]] = ...,
    normals: Union[None, Literal["obj", "all", "faces"], float] = ...,
    missing_textures: Optional[Literal["error", "warn"]] = ...,
) -> Frame: ...
def render_with_stats(
    scene: SceneLike,
    output: Optional[PathLike] = ...,
    preview: Optional[PathLike] = ...,
    exr_compression: Optional[Compression] = ...,
    *,
    overrides: Optional[Dict[str, Any]] = ...,
    exposure: Optional[float] = ...,
    shading: Optional[Literal["none", "flat", "gouraud", "phong"]] = ...,
    specular: Optional[Literal["phong", "blinn"]] = ...,
    polygons: Optional[Literal["lecture", "triangles"]] = ...,
    flat_point: Optional[Literal["centroid", "first_vertex"]] = ...,
    texture_filter: Optional[Literal["trilinear", "bilinear", "no_mip"]] = ...,
    width: Optional[int] = ...,
    height: Optional[int] = ...,
    supersample: Optional[int] = ...,
    threads: Optional[int] = ...,
    aov: Optional[Names] = ...,
    kernel: Optional[Literal["auto", "generic"]] = ...,
    normals: Union[None, Literal["obj", "all", "faces"], float] = ...,
    missing_textures: Optional[Literal["error", "warn"]] = ...,
) -> Tuple[Frame, Dict[str, Any]]: ...
def validate(
    scene: SceneLike,
    image: Union[None, PathLike, Frame, npt.NDArray[np.float32]] = ...,
    max_error: Optional[float] = ...,
    mode: Optional[Names] = ...,
    *,
    overrides: Optional[Dict[str, Any]] = ...,
    shading: Optional[Literal["none", "flat", "gouraud", "phong"]] = ...,
    specular: Optional[Literal["phong", "blinn"]] = ...,
    polygons: Optional[Literal["lecture", "triangles"]] = ...,
    flat_point: Optional[Literal["centroid", "first_vertex"]] = ...,
    texture_filter: Optional[Literal["trilinear", "bilinear", "no_mip"]] = ...,
    width: Optional[int] = ...,
    height: Optional[int] = ...,
    supersample: Optional[int] = ...,
    threads: Optional[int] = ...,
    aov: Optional[Names] = ...,
    kernel: Optional[Literal["auto", "generic"]] = ...,
    normals: Union[None, Literal["obj", "all", "faces"], float] = ...,
    missing_textures: Optional[Literal["error", "warn"]] = ...,
) -> Dict[str, Any]: ...
