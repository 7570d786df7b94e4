"""One render for the bench, through the compiled module; failures name the run."""

from __future__ import annotations

import importlib
from typing import Any, Dict, Optional

from .errors import BenchError


def compiled_nearfar():
    """The nearfar package with its compiled module, or a BenchError saying how to build it."""
    try:
        nf = importlib.import_module("nearfar")
        getattr(nf, "render")
        importlib.import_module("nearfar._nearfar")
    except (ImportError, AttributeError) as e:
        raise BenchError("nearfar bench renders through the compiled module nearfar._nearfar, which is not "
                         f"importable ({e}); build it (scripts/setup.sh) and run with PYTHONPATH=build/python") from e
    return nf


def render(nf, scene, what: str, integrator: str, spp: Optional[int], seed: int, threads: int,
           params: Dict[str, Any], aovs: bool = True):
    """``nearfar.render``; a bad setting raises BenchError naming ``what`` (scene and run), a
    cancelled render (Ctrl-C) KeyboardInterrupt."""
    try:
        r = nf.render(scene, integrator=integrator, spp=spp, seed=seed, threads=threads, aovs=aovs, **params)
    except nf.Error as e:
        raise BenchError(f"{what}: {e}") from e
    if r.cancelled:
        raise KeyboardInterrupt
    return r
