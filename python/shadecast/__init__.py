# SPDX-License-Identifier: Apache-2.0
"""shadecast: the ray-cast shader of the classic illumination model, from Python.

    import shadecast
    f = shadecast.render("scenes/showcase.json", shading="gouraud", width=320, aov="z,n,lights")
    f["rgba"]     # (H, W, 4) float32, the bits `shadecast render -o x.exr` writes

See docs/python.md. The keyword arguments of render() and validate() are the command
line's render options (`shadecast render --help`), spelled with underscores
(flat_point= for --flat-point), with its checks and messages; None means the default.
"""

import difflib as _difflib
import inspect as _inspect
import json as _json
import numbers as _numbers
import os as _os
import re as _re
import sys as _sys
import warnings as _warnings

from . import _shadecast
from ._shadecast import Error, Scene

__version__ = _shadecast.__version__
__license__ = "Apache-2.0"
DEFAULT_MAX_ERROR: float = _shadecast.DEFAULT_MAX_ERROR  # validate's bound (docs/validation.md)
DEFAULT_EXR_COMPRESSION: str = _shadecast.DEFAULT_EXR_COMPRESSION  # render --exr-compression's default
__all__ = ["Error", "FileNotFound", "Scene", "load", "render", "render_with_stats", "validate", "option_names",
           "to_srgb", "DEFAULT_MAX_ERROR", "DEFAULT_EXR_COMPRESSION", "__version__"]


class FileNotFound(Error, FileNotFoundError):
    """A scene file, or an OBJ it names, that does not exist: both a shadecast.Error
    (the command line's message) and a FileNotFoundError (.errno ENOENT, .filename).
    A missing texture map is the MTL's error (missing_textures="warn" renders without it)."""

    def __str__(self):
        return str(self.args[0]) if self.args else ""


_shadecast.set_file_not_found(FileNotFound)

# The command line's options table (options/render_options.h; `shadecast render --help`),
# one dict per option: name, help, value_form, default, and load (True: an option of how
# the scene is read, normals and missing_textures, not of the render). Every keyword,
# its check, help() and the signatures below come from it.
_TABLE = _shadecast.option_table()


def _python_name(name):
    return name.replace("-", "_")


_OPTIONS = {_python_name(o["name"]): o for o in _TABLE}
_LOAD_OPTIONS = [n for n, o in _OPTIONS.items() if o["load"]]
_INT_FORM = _re.compile(r"INT in \[(-?\d+) - (-?\d+)\]")


def option_names():
    """The options render(), render_with_stats() and validate() take as keywords, in
    Python's spelling (flat_point for --flat-point), in the command line's order."""
    return list(_OPTIONS)


def _check_value(function, name, value):
    # The value's Python type, by the form --help shows for it (the table's): TypeError
    # for the wrong one. bool is not a number here (True would be 1).
    form = _OPTIONS[name]["value_form"]
    number = isinstance(value, _numbers.Real) and not isinstance(value, bool)
    words = isinstance(value, (list, tuple)) and all(isinstance(v, str) for v in value)
    if _INT_FORM.match(form):
        ok, want = isinstance(value, _numbers.Integral) and not isinstance(value, bool), "an int"
    elif form == "LIST":
        ok, want = isinstance(value, str) or words, "a str or a list of str"
    elif "degrees" in form:  # normals: a rule's name or a crease angle
        ok, want = isinstance(value, str) or number, "a str or a number (degrees)"
    else:
        ok, want = isinstance(value, str), "a str"
    if not ok:
        raise TypeError(f"{function}(): {name}: expected {want} ({form}), not {type(value).__name__}")


def _check_keywords(function, given, allowed):
    # TypeError as Python's own for an unknown keyword, with the nearest known one.
    for name in given:
        if name not in allowed:
            near = _difflib.get_close_matches(_python_name(name), allowed, n=1)
            hint = f"; did you mean '{near[0]}'?" if near else ""
            raise TypeError(f"{function}() got an unexpected keyword argument '{name}'{hint}")


def _warn(text):
    # A UserWarning at the caller's line, the first frame outside this module.
    level, frame = 2, _sys._getframe(1)  # stacklevel 1 is this function, 2 its caller
    while frame is not None and frame.f_globals.get("__name__") == __name__:
        level, frame = level + 1, frame.f_back
    _warnings.warn(text, UserWarning, stacklevel=level)


def _cpus():
    try:
        return len(_os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return _os.cpu_count() or 0


def _split(function, options, allowed):
    """The keywords checked, as (render options, load options), None dropped."""
    _check_keywords(function, options, allowed)
    render, load = {}, {}
    for name, value in options.items():
        if value is None or name == "overrides":
            continue
        _check_value(function, name, value)
        (load if name in _LOAD_OPTIONS else render)[name] = value
    threads, cpus = render.get("threads"), _cpus()
    bound = _INT_FORM.match(_OPTIONS["threads"]["value_form"])
    # More threads than CPUs: as the command line does, the CPUs, said (TBB's own warning
    # would say it in its words, on stderr).
    if isinstance(threads, int) and cpus and cpus < threads <= int(bound.group(2)):
        _warn(f"threads={threads}: this process may use {cpus} CPUs; using {cpus} threads")
        render["threads"] = cpus
    return render, load


def _overrides(overrides):
    # {"camera.fov_y": 30} as --set camera.fov_y=30 (its value as JSON text).
    if overrides is None:
        return []
    if not isinstance(overrides, dict):
        raise TypeError(f"overrides: expected a dict of scene keys, not {type(overrides).__name__}")
    out = []
    for key, value in overrides.items():
        if not isinstance(key, str):
            raise TypeError(f"overrides: a key is a str such as 'camera.fov_y', not {type(key).__name__}")
        try:
            out.append((key, _json.dumps(value, allow_nan=False)))
        except (TypeError, ValueError) as e:
            raise TypeError(f"overrides: {key}: not a JSON value ({e})") from None
    return out


def load(scene, path=None, *, normals=None, missing_textures=None, overrides=None):
    """A Scene from a scene file's or a bare OBJ's path, a dict in the scene format, or a Scene.

    A dict's mesh paths are resolved against the folder of `path` (default: the current
    folder); `path` also names it in error messages. `normals`, `missing_textures` and
    `overrides` are how it is read (`render --normals`, `--missing-textures`, `--set`);
    a Scene is already read, so it takes none of them.
    """
    if path is not None and not isinstance(path, (str, _os.PathLike)):
        raise TypeError(f"load(): path: expected a str or os.PathLike, not {type(path).__name__}")
    path = None if path is None else _os.fspath(path)
    _, options = _split("load", {"normals": normals, "missing_textures": missing_textures}, _LOAD_OPTIONS)
    sets = _overrides(overrides)
    if isinstance(scene, Scene):
        if options or sets:
            given = ", ".join(f"{n}=" for n in [*options, *(["overrides"] if sets else [])])
            raise TypeError(f"load(): {given} apply when a scene is read; give a path or a dict, not a loaded Scene")
        return scene
    normals_text = "" if "normals" not in options else str(options["normals"])
    missing_text = options.get("missing_textures", "")
    if isinstance(scene, dict):
        try:
            # allow_nan=False: json.dumps writes NaN, which no JSON parser (nor the scene
            # format) takes; say it here rather than as a JSON syntax error.
            text = _json.dumps(scene, allow_nan=False)
        except ValueError:
            raise Error(f"{path or '<dict>'}: a number is NaN or infinite; the scene format takes finite numbers") from None
        return _shadecast.parse_scene(text, path or "<dict>", sets, normals_text, missing_text)
    if isinstance(scene, (str, _os.PathLike)):
        return _shadecast.load_scene(_os.fspath(scene), sets, normals_text, missing_text)
    raise TypeError(f"scene: expected a path, a dict or a shadecast.Scene, not {type(scene).__name__}")


def to_srgb(rgba, exposure=0):
    """Linear RGB(A) as display sRGB: an (..., 3) uint8 array of the codes a PNG preview
    of it holds (`render --preview`, `preview=`): times 2^exposure (`--exposure EV`,
    `exposure=`), clamped to [0, 1], IEC 61966-2-1's curve, rounded to nearest; alpha
    dropped. `rgba`: an (..., 3) or (..., 4) array or a frame from render(). For
    matplotlib's imshow."""
    if isinstance(rgba, dict):
        rgba = _frame_rgba("to_srgb", rgba)
    import numpy as np
    a = np.asarray(rgba)
    if a.ndim < 1 or a.shape[-1] not in (3, 4):
        raise ValueError(f"to_srgb(): expected an (..., 3) or (..., 4) array, not shape {a.shape}")
    return _shadecast.to_srgb8(np.ascontiguousarray(a[..., :3], dtype=np.float32), _stops("to_srgb", exposure))


def _stops(function, exposure):
    # An exposure in stops: a real number (bool is not), in the library's range.
    if isinstance(exposure, bool) or not isinstance(exposure, _numbers.Real):
        raise TypeError(f"{function}(): exposure: expected a number of stops, not {type(exposure).__name__}")
    _shadecast.check_exposure(float(exposure))
    return float(exposure)


def _frame_rgba(function, frame):
    if "rgba" not in frame:
        raise ValueError(f"{function}(): a dict is a frame from render(), with an \"rgba\" array; this one has "
                         f"{sorted(map(str, frame)) or 'no keys'}")
    return frame["rgba"]


def _option_text(value):
    # The command line's text for a value: lists are comma-separated (aov=["z", "n"]).
    if isinstance(value, (list, tuple)):
        return ",".join(value)
    return str(value)


def _call(work, options):
    # The options as the library takes them: the command line's names and text (its
    # checks and messages, "--width 0: must be an integer in [1, 65536]").
    return work([(name.replace("_", "-"), _option_text(value)) for name, value in options.items()])


def _scene_of(function, scene, load_options, overrides):
    if isinstance(scene, Scene) and (load_options or overrides is not None):
        given = ", ".join(f"{n}=" for n in [*load_options, *(["overrides"] if overrides is not None else [])])
        raise TypeError(f"{function}(): {given} apply when a scene is read; give a path or a dict, or "
                        f"shadecast.load(path, {given.replace('=', '=...')}) once")
    return load(scene, overrides=overrides, **load_options)


def render_with_stats(scene, output=None, preview=None, exr_compression=None, *, overrides=None, **options):
    """render(), and what `render --stats` says about it: kernel, features (a dict, as
    `render --stats-json` writes them), times and isa."""
    return _render("render_with_stats", scene, output, preview, exr_compression, overrides, options)


def _render(function, scene, output, preview, exr_compression, overrides, options):
    _check_keywords(function, options, _RENDER_KEYWORDS)
    exposure = options.pop("exposure", None)
    render_options, load_options = _split(function, options, _KEYWORDS)
    for name, value in (("output", output), ("preview", preview)):
        if value is not None and not isinstance(value, (str, _os.PathLike)):
            raise TypeError(f"{function}(): {name}: expected a str or os.PathLike, not {type(value).__name__}")
    if exr_compression is not None and not isinstance(exr_compression, str):
        raise TypeError(f"{function}(): exr_compression: expected a str, not {type(exr_compression).__name__}")
    output, preview = (None if p is None else _os.fspath(p) for p in (output, preview))
    if exr_compression is not None and not (output or "").lower().endswith(".exr"):
        # Accepted and not used, said (as the command line says of its unused options).
        _warn(f"exr_compression={exr_compression!r} is not used: only an EXR output= is compressed (output={output!r})")
    outputs = [p for p in (output, preview) if p is not None]
    exr_compression = DEFAULT_EXR_COMPRESSION if exr_compression is None else exr_compression
    if exposure is None:
        exposure = 0.0
    else:
        exposure = _stops(function, exposure)
        if not any(p.lower().endswith((".png", ".jpg", ".jpeg")) for p in outputs):
            _warn(f"exposure={exposure!r} is not used: only a PNG or JPEG output= or preview= is exposed")
    scene = _scene_of(function, scene, load_options, overrides)
    # Before any work: not an input of the scene, not each other (as the command line).
    _shadecast.check_outputs(scene, [(p, n) for p, n in ((output, "output"), (preview, "preview")) if p is not None])
    created = []  # the folders this call makes, outermost first: removed again if it fails
    try:
        for path in outputs:
            missing = []
            parent = _os.path.dirname(path)
            while parent and not _os.path.exists(parent):
                missing.append(parent)
                parent = _os.path.dirname(parent)
            for folder in reversed(missing):
                _os.mkdir(folder)
                created.append(folder)
        frame, stats = _call(lambda o: _shadecast.render(scene, o, outputs, exr_compression, exposure), render_options)
        stats["features"] = _json.loads(stats["features"])
        return frame, stats
    except BaseException:
        for folder in reversed(created):
            try:
                _os.rmdir(folder)
            except OSError:
                pass  # something else was put there meanwhile: left as it is
        raise


def render(scene, output=None, preview=None, exr_compression=None, *, overrides=None, **options):
    """Renders `scene` (a path, a dict or a Scene) and returns a dict of numpy arrays.

    `output`, `preview`, `exr_compression` and `exposure` write the frame too, as
    `shadecast render -o OUTPUT --preview PREVIEW --exr-compression C --exposure EV`
    does (.exr, .png, .jpg).
    `overrides={"camera.fov_y": 30}` sets scene keys before the scene is read, as
    `--set camera.fov_y=30` does.

    "rgba" (H, W, 4) float32 always; with aov=...: "Z" (H, W), "N" and "P" (H, W, 3),
    "id" and "face" (H, W) uint32, "ambient", "diffuse", "specular" and "light.<name>" (H, W, 3).
    The arrays are views of the renderer's own buffers (no copy). "window" is
    (x0, y0, full_width, full_height). Raises shadecast.Error with the command line's
    message on bad input, TypeError for an unknown keyword or a value of the wrong type.
    """
    return _render("render", scene, output, preview, exr_compression, overrides, options)[0]


def validate(scene, image=None, max_error=None, mode=None, *, overrides=None, **options):
    """`shadecast validate`: the report as a dict, with report["held"] (the command
    line's exit 0; exceeded: exit 3).

    With `image` (a file: EXR, PNG, JPEG, TIFF; a dict from render(); an (H, W, 4)
    array): `validate SCENE --image IMAGE --json`, the image judged against the ray
    caster in `mode` (default the scene's). Without: the ray caster against OpenGL,
    per mode; `mode` is a name or a list of them (none, flat, gouraud, phong, fixed),
    default all, and report["modes"] has one entry per mode.
    """
    render_options, load_options = _split("validate", options, _KEYWORDS)
    if max_error is not None and (isinstance(max_error, bool) or not isinstance(max_error, _numbers.Real)):
        raise TypeError(f"validate(): max_error: expected a number, not {type(max_error).__name__}")
    scene = _scene_of("validate", scene, load_options, overrides)
    # None: the default bound (shadecast/validate/bounds.h); NaN and inf are refused by the library.
    max_error = _shadecast.DEFAULT_MAX_ERROR if max_error is None else float(max_error)
    if image is None:
        modes = [] if mode is None else [mode] if isinstance(mode, str) else list(mode)
        held, text = _call(lambda o: _shadecast.validate_raster(scene, o, modes, max_error), render_options)
    else:
        if mode is not None:
            render_options["shading"] = mode
        try:
            if isinstance(image, (str, _os.PathLike)):
                held, text = _call(lambda o: _shadecast.validate_file(scene, o, _os.fspath(image), max_error),
                                   render_options)
            else:
                rgba = _frame_rgba("validate", image) if isinstance(image, dict) else image
                held, text = _call(lambda o: _shadecast.validate_pixels(scene, o, rgba, max_error), render_options)
        except Error as e:
            # The one parser's message, under this function's name for the option.
            if mode is None or not str(e).startswith("--shading"):
                raise
            raise Error("validate: mode" + str(e)[len("--shading"):]) from None
    report = _json.loads(text)
    report["held"] = held
    return report


# The keywords the three functions take, and what help() shows of them: the table's.
_KEYWORDS = ["overrides", *_OPTIONS]
# render()'s and render_with_stats()'s keywords: validate's and the preview's exposure.
_RENDER_KEYWORDS = ["overrides", "exposure", *_OPTIONS]


def _keyword_help(keywords):
    lines = ["", "Keyword options (None, or left out: the default; the command line's, spelled with '_'):",
             "    overrides: a dict of scene keys set before the scene is read, as --set KEY=VALUE "
             "({'camera.fov_y': 30, 'lights[0].color': [1, 0, 0]})"]
    if "exposure" in keywords:
        lines.append("    exposure: EV (default: 0). The stops a PNG/JPEG output or preview is exposed at, "
                     "as --exposure EV (the EXR is unchanged)")
    for name, o in _OPTIONS.items():
        default = f" (default: {o['default']})" if o["default"] else ""
        lines.append(f"    {name}: {o['value_form']}{default}. {o['help']}")
    return "\n".join("    " + l if l else l for l in lines)  # the docstrings' own indent, for inspect.cleandoc


def _signed(function, keywords):
    # help() and inspect.signature() show the keywords (the .pyi stub spells them out
    # for mypy; tests/test_python_types.py holds the two to the table).
    params = list(_inspect.signature(function).parameters.values())[:-2]  # up to **options
    kw = _inspect.Parameter.KEYWORD_ONLY
    params += [_inspect.Parameter(name, kw, default=None) for name in keywords]
    function.__signature__ = _inspect.Signature(params)
    function.__doc__ += _keyword_help(keywords)


for _f, _k in ((render, _RENDER_KEYWORDS), (render_with_stats, _RENDER_KEYWORDS), (validate, _KEYWORDS)):
    _signed(_f, _k)
