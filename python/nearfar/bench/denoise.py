"""Denoising a render with Intel Open Image Denoise (OIDN), for the `path+oidn` competitor.

``pyoidn`` (PyPI; requirements-dev.txt) is a bench/dev dependency only, imported on first use;
without it a denoised method fails with ``MissingDependency`` ("pip install pyoidn").

What is run, the same for the bench and bench/paper_claim.py: OIDN's "RT" filter (the generic
ray-tracing denoiser) in HDR mode (``hdr=True``: the input is linear radiance, not display
values), with the render's albedo and normal AOVs as auxiliary images (nearfar averages them
over each pixel's samples: albedo in [0, 1], world-space normals in [-1, 1]; not marked clean,
``cleanAux=False``, so OIDN prefilters them), ``quality="high"``, OIDN's default (automatic)
input scale, on the CPU device with OIDN's default thread count (every core). The process's
first denoise also creates OIDN's device; ``warm_up`` does that on a tiny image, outside any
timing, as a render's time leaves out loading the renderer.

Denoise time is the wall time of one ``pyoidn.denoise`` call (filter set-up for the image size,
prefiltering the AOVs, the network).
"""

from __future__ import annotations

import importlib
import time
from typing import Any, Dict, Mapping, Tuple

import numpy as np

from .errors import BenchError, MissingDependency

DENOISERS = ("oidn",)
OIDN_OPTIONS = {"filter": "RT", "hdr": True, "clean_aux": False, "quality": "high", "aux": ["albedo", "normal"]}
INSTALL_HINT = "pip install pyoidn"


def load_pyoidn():
    """The pyoidn module, or MissingDependency naming the pip install."""
    try:
        return importlib.import_module("pyoidn")
    except ImportError as e:
        raise MissingDependency(f"denoising with OIDN needs Intel Open Image Denoise's Python bindings, which "
                                f"are not importable ({e}): {INSTALL_HINT}") from e


def warm_up(pyoidn) -> None:
    """Creates OIDN's process-wide device (the first call's one-time cost) on an 8 x 8 image."""
    tiny = np.full((8, 8, 3), 0.5, np.float32)
    pyoidn.denoise(tiny, tiny, tiny, hdr=True)


def _aux(aovs: Mapping[str, Any], name: str, shape) -> np.ndarray:
    if name not in aovs:
        raise BenchError(f"OIDN needs the render's '{name}' AOV (render with aovs=True)")
    a = np.ascontiguousarray(np.asarray(aovs[name], dtype=np.float32))
    if a.shape != shape:
        raise BenchError(f"the '{name}' AOV is {a.shape}, the image {shape}")
    return a


def oidn_denoise(pyoidn, image: Any, aovs: Mapping[str, Any]) -> Tuple[np.ndarray, float]:
    """(denoised image, seconds) of a linear HDR render with its albedo and normal AOVs, by the
    settings in OIDN_OPTIONS. Non-finite and negative values are set to 0 first (OIDN's HDR mode
    takes non-negative radiance)."""
    color = np.asarray(image, dtype=np.float32)
    color = np.ascontiguousarray(np.where(np.isfinite(color), np.maximum(color, 0.0), 0.0), dtype=np.float32)
    albedo = _aux(aovs, "albedo", color.shape)
    normal = _aux(aovs, "normal", color.shape)
    t0 = time.perf_counter()
    out = pyoidn.denoise(color, albedo, normal, hdr=OIDN_OPTIONS["hdr"], clean_aux=OIDN_OPTIONS["clean_aux"],
                         quality=OIDN_OPTIONS["quality"], filter_type=OIDN_OPTIONS["filter"])
    return np.asarray(out, dtype=np.float32), time.perf_counter() - t0


def denoise_description(denoiser: str) -> Dict[str, Any]:
    """What results.json records about a denoiser: its name and options."""
    return {"denoiser": denoiser, **OIDN_OPTIONS}
