# Type hints of the shadecast package (docs/python.md), checked by the test
# python_types (mypy against tests/python_typed_example.py). The render options are
# the command line's (`shadecast render --help`), spelled with underscores; None means
# the option's default.
import os
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
DEFAULT_MAX_ERROR: float
__all__: List[str]

class Error(RuntimeError): ...

class Scene:
    """A loaded, prepared scene: render it many ways."""
    @property
    def path(self) -> str: ...
    @property
    def light_names(self) -> List[str]: ...
    def describe(self) -> str: ...
    def summary(self) -> str: ...

SceneLike = Union[str, os.PathLike[str], Dict[str, Any], Scene]
PathLike = Union[str, os.PathLike[str]]
# A list is the command line's comma-separated text (aov=["z", "n"]).
Names = Union[str, Sequence[str]]
# What render() returns: "rgba" (H, W, 4) float32, the AOVs and layers asked for, and
# "window" (x0, y0, full_width, full_height).
Frame = Dict[str, Any]

def option_names() -> List[str]: ...
def load(scene: SceneLike, path: Optional[str] = ...) -> Scene: ...
def render(
    scene: SceneLike,
    output: Optional[PathLike] = ...,
    preview: Optional[PathLike] = ...,
    exr_compression: Optional[str] = ...,
    *,
    shading: Optional[str] = ...,
    specular: Optional[str] = ...,
    polygons: Optional[str] = ...,
    flat_point: Optional[str] = ...,
    texture_filter: Optional[str] = ...,
    width: Optional[int] = ...,
    height: Optional[int] = ...,
    supersample: Optional[int] = ...,
    threads: Optional[int] = ...,
    aov: Optional[Names] = ...,
    kernel: Optional[str] = ...,
) -> Frame: ...
def render_with_stats(
    scene: SceneLike,
    output: Optional[PathLike] = ...,
    preview: Optional[PathLike] = ...,
    exr_compression: Optional[str] = ...,
    *,
    shading: Optional[str] = ...,
    specular: Optional[str] = ...,
    polygons: Optional[str] = ...,
    flat_point: Optional[str] = ...,
    texture_filter: Optional[str] = ...,
    width: Optional[int] = ...,
    height: Optional[int] = ...,
    supersample: Optional[int] = ...,
    threads: Optional[int] = ...,
    aov: Optional[Names] = ...,
    kernel: Optional[str] = ...,
) -> Tuple[Frame, Dict[str, Any]]: ...
def validate(
    scene: SceneLike,
    image: Union[None, PathLike, Frame, npt.NDArray[np.float32]] = ...,
    max_error: Optional[float] = ...,
    mode: Optional[Names] = ...,
    *,
    shading: Optional[str] = ...,
    specular: Optional[str] = ...,
    polygons: Optional[str] = ...,
    flat_point: Optional[str] = ...,
    texture_filter: Optional[str] = ...,
    width: Optional[int] = ...,
    height: Optional[int] = ...,
    supersample: Optional[int] = ...,
    threads: Optional[int] = ...,
    aov: Optional[Names] = ...,
    kernel: Optional[str] = ...,
) -> Dict[str, Any]: ...
