"""nearfar: a CPU renderer for diffuse global illumination, from Python.

Scenes come from files (``load``) or from dicts with the same schema as the JSON scene format
(``load_dict``); ``render`` returns a ``RenderResult`` whose images are float32 NumPy arrays::

    import nearfar
    scene = nearfar.load("cbox.json")
    result = nearfar.render(scene, spp=64, max_depth=8)   # extra keywords: integrator parameters
    result.image            # (height, width, 3) float32, linear RGB
    result.write("cbox.exr")

Every input problem raises ``nearfar.Error`` (a RuntimeError) whose message names the file (or
"<dict>") and, for files, the line. Ctrl-C during ``render`` cancels it and raises
KeyboardInterrupt. The GIL is released while loading and rendering, so renders in several Python
threads run in parallel.
"""

from __future__ import annotations

import json as _json
import os as _os
import warnings as _warnings
from typing import Any, List, Mapping, Optional, Sequence, Union

import numpy as _np

from . import _nearfar
from ._nearfar import Error, RenderResult, Scene, __version__

__all__ = [
    "Error",
    "NearfarWarning",
    "RenderResult",
    "Scene",
    "__version__",
    "integrators",
    "load",
    "load_dict",
    "read_image",
    "render",
    "write_image",
]

PathLike = Union[str, "_os.PathLike[str]"]

# Shown as nearfar.Error etc. in tracebacks rather than nearfar._nearfar.Error.
for _cls in (Error, RenderResult, Scene):
    try:
        _cls.__module__ = "nearfar"
    except (AttributeError, TypeError):  # pragma: no cover - depends on the nanobind version
        pass


class NearfarWarning(UserWarning):
    """A warning from the library, e.g. an approximation made while loading a scene."""


def _issue_warnings(scene: Scene) -> Scene:
    for message in scene.warnings:
        _warnings.warn(message, NearfarWarning, stacklevel=3)
    return scene


def load(path: PathLike) -> Scene:
    """Loads a scene file (any supported format, chosen by extension) and builds it.

    Warnings logged while loading are issued as ``NearfarWarning`` (also kept in
    ``Scene.warnings``). Raises ``nearfar.Error``.
    """
    return _issue_warnings(_nearfar.load(_os.fspath(path)))


def _to_json(value: Any) -> Any:
    """json.dumps fallback: NumPy arrays and scalars, paths."""
    if isinstance(value, _np.ndarray):
        return value.tolist()
    if isinstance(value, _np.generic):
        return value.item()
    if isinstance(value, _os.PathLike):
        return _os.fspath(value)
    raise TypeError(f"cannot use a value of type {type(value).__name__} in a nearfar scene or parameter")


def _dumps(value: Any) -> str:
    return _json.dumps(value, default=_to_json, allow_nan=False)


def load_dict(d: Mapping[str, Any], base_dir: PathLike = ".") -> Scene:
    """Builds a scene from a dict with the schema of a JSON scene file.

    Relative paths inside (meshes, textures, environment maps) are resolved against ``base_dir``.
    NumPy arrays may stand in for lists (e.g. ``"positions"`` of a "triangles" shape). Errors name
    "<dict>", the object (e.g. ``shapes[0]``) and the key. Raises ``nearfar.Error``.
    """
    if not isinstance(d, Mapping):
        raise TypeError(f"load_dict expects a dict, got {type(d).__name__}")
    return _issue_warnings(_nearfar.load_json_text(_dumps(dict(d)), _os.fspath(base_dir)))


def render(
    scene: Union[Scene, PathLike],
    integrator: Optional[str] = None,
    spp: Optional[int] = None,
    seed: int = 0,
    threads: int = 0,
    crop: Optional[Sequence[int]] = None,
    filter: Optional[str] = None,
    filter_radius: Optional[float] = None,
    aovs: bool = True,
    filter_sigma: Optional[float] = None,
    client: Any = None,
    shared_path: Optional[PathLike] = None,
    **params: Any,
) -> RenderResult:
    """Renders ``scene`` and returns a ``RenderResult``.

    integrator:    name (see ``integrators()``); None: the scene's ``render.integrator``
                   (``Scene.default_integrator``, "path" unless the scene says otherwise).
    spp:           samples per pixel; None: the scene's ``render.spp`` (``Scene.default_spp``).
    seed:          the same seed gives the same image at any thread count.
    threads:       worker threads, 0: all cores.
    crop:          (x0, y0, x1, y1) pixel window, x1 and y1 exclusive; the result covers only it.
                   None: the scene's ``render.crop`` (pbrt's cropwindow), else the whole image.
    filter:        pixel filter "box", "tent", "gaussian", "mitchell" or "lanczos"; None: the
                   scene's ``render.filter``, else "box". ``filter_radius`` in pixels (None: the
                   scene filter's, else 0.5).
    aovs:          also compute the albedo, normal and depth images.
    filter_sigma:  the Gaussian filter's standard deviation in pixels (0: filter_radius / 3;
                   None: the scene filter's, else 0).
    client:        a ``dask.distributed.Client``: render on its cluster (nearfar.distributed; the
                   ``nearfar[distributed]`` extra); the image is bit-identical to the local one.
                   ``scene`` may then be a path; its files are shipped to every worker, unless
                   ``shared_path`` names where the workers read the scene file themselves.
    **params:      integrator parameters, e.g. ``max_depth=8``; unknown ones raise ``nearfar.Error``.
                   ``max_depth`` defaults to the scene's ``render.max_depth`` (pbrt's maxdepth)
                   for integrators that have it.

    What is left unset comes from the scene file as on the command line (render_defaults.py), so
    both give the same image for the same seed. The GIL is released while rendering. Ctrl-C
    (SIGINT) cancels the render (and, with a client, its tasks) and raises KeyboardInterrupt.
    Raises ``nearfar.Error`` for bad settings or parameters.
    """
    if crop is not None:
        crop = tuple(crop)
        if len(crop) != 4:
            raise ValueError(f"crop: expected (x0, y0, x1, y1), got {len(crop)} value(s)")
    if client is not None:
        from . import distributed
        return distributed.render(scene, client, integrator=integrator, spp=spp, seed=seed, threads=threads,
                                  crop=crop, filter=filter, filter_radius=filter_radius, aovs=aovs,
                                  filter_sigma=filter_sigma, params=_json.loads(_dumps(params)),
                                  shared_path=None if shared_path is None else _os.fspath(shared_path))
    if shared_path is not None:
        raise ValueError("shared_path is for renders with a client")
    if not isinstance(scene, Scene):
        scene = load(scene)
    from .render_defaults import resolve
    r = resolve(scene, integrator, crop, filter, filter_radius, filter_sigma, _json.loads(_dumps(params)))
    return _nearfar.render(
        scene,
        integrator,
        spp,
        seed,
        threads,
        r.crop,
        r.filter,
        r.filter_radius,
        aovs,
        _dumps(r.params),
        filter_sigma=r.filter_sigma,
    )


def integrators() -> List[str]:
    """Names of the available integrators, for ``render(integrator=...)``."""
    return list(_nearfar.integrators())


def read_image(path: PathLike) -> _np.ndarray:
    """Reads an image (.exr, .pfm, .png, .jpg, ...) as linear RGB, float32 (height, width, 3)."""
    return _nearfar.read_image(_os.fspath(path))


def write_image(path: PathLike, array: Any, exposure: float = 0.0) -> None:
    """Writes a (height, width, 3) linear RGB array by extension: .exr, .pfm, or .png (8-bit sRGB,
    after ``exposure`` stops). Any float array (or nested list) is converted to float32."""
    data = _np.ascontiguousarray(array, dtype=_np.float32)
    if data.ndim != 3 or data.shape[2] != 3:
        raise ValueError(f"write_image: expected an array of shape (height, width, 3), got {data.shape}")
    _nearfar.write_image(_os.fspath(path), data, float(exposure))
