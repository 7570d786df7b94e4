"""What a render leaves unset comes from the scene file's ``render`` block, the same way for the
API (``nearfar.render``), the Python command line and the C++ one (apps/nearfar_main.cpp): pbrt's
cropwindow, PixelFilter and maxdepth. Without this a scene with a tent filter rendered from Python
and from the command line gave two different images for one seed.
"""

from __future__ import annotations

import json
from typing import Any, Dict, NamedTuple, Optional, Sequence, Tuple

from . import _nearfar


class Resolved(NamedTuple):
    crop: Optional[Tuple[int, int, int, int]]
    filter: str
    filter_radius: float
    filter_sigma: float
    params: Dict[str, Any]


def resolve(scene: "_nearfar.Scene", integrator: Optional[str], crop: Optional[Sequence[int]],
            filter: Optional[str], filter_radius: Optional[float], filter_sigma: Optional[float],
            params: Dict[str, Any]) -> Resolved:
    """The render's window, pixel filter and integrator parameters, each the caller's where given,
    else the scene's:

    - crop: the scene's crop window, else the whole image;
    - filter: the scene's filter type (with its radius and sigma unless given), else a box of
      radius 0.5 (``filter_radius`` where given);
    - max_depth: the scene's, when the integrator has that parameter and ``params`` does not set it.
    """
    defaults = scene.render_defaults
    if crop is None and defaults["crop"] is not None:
        crop = tuple(defaults["crop"])
    scene_filter = defaults["filter"]
    if filter is None and scene_filter is not None:
        name = scene_filter["type"]
        radius = scene_filter["radius"] if filter_radius is None else filter_radius
        sigma = scene_filter["sigma"] if filter_sigma is None else filter_sigma
    else:
        name = "box" if filter is None else filter
        radius = 0.5 if filter_radius is None else filter_radius
        sigma = 0.0 if filter_sigma is None else filter_sigma
    params = dict(params)
    if defaults["max_depth"] is not None and "max_depth" not in params:
        probe = _nearfar.RenderJob(scene, integrator, 1, 0, 1, None, "box", 0.5, False, json.dumps(params))
        if "max_depth" in probe.integrator_settings:
            params["max_depth"] = defaults["max_depth"]
    return Resolved(None if crop is None else tuple(crop), name, float(radius), float(sigma), params)
