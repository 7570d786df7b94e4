"""Reading a bench spec: JSON (comments allowed) or TOML, checked, with defaults filled in.

The format is documented in docs/bench.md; ``normalize_spec`` is its executable definition
(every key, default and check). Misspelled keys fail with a "did you mean" hint.
"""

from __future__ import annotations

import difflib
import os
import warnings
from typing import Any, Dict, List, Optional, Sequence

from .. import compare, jsonc
from .denoise import DENOISERS
from .errors import BenchError
from .gather_references import CACHE_INTEGRATORS, DEFAULT_GATHER_RAYS

DEFAULT_REFERENCE = {"integrator": "path", "spp": 1024, "params": {}}
# The reference-noise image gets 1/16 of the reference's samples unless the spec says otherwise.
NOISE_SPP_FRACTION = 16

TOP_KEYS = ["name", "output", "seed", "threads", "repeats", "reference", "metric", "baseline",
            "target_errors", "target_times", "flip", "cache", "gather_reference", "scenes", "methods"]
REFERENCE_KEYS = ["integrator", "spp", "seed", "params", "noise_spp"]
SCENE_KEYS = ["name", "file", "resolution", "reference"]
METHOD_KEYS = ["name", "integrator", "spp", "params", "sweep", "denoise"]
GATHER_REFERENCE_KEYS = ["rays", "params", "methods"]


def _toml_loads(text: str, path: str) -> Dict[str, Any]:
    try:
        import tomllib  # Python 3.11+
    except ImportError:  # pragma: no cover - Python < 3.11
        try:
            import tomli as tomllib
        except ImportError as e:
            raise BenchError(f"{path}: TOML specs need Python 3.11 or the 'tomli' package") from e
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise BenchError(f"{path}: {e}") from e


def load_spec(path: str) -> Dict[str, Any]:
    """Reads a JSON (comments allowed) or TOML spec (by extension) into a dict, unvalidated."""
    path = os.fspath(path)
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError as e:
        raise BenchError(f"{path}: {e.strerror}") from e
    if path.lower().endswith(".toml"):
        return _toml_loads(text, path)
    try:
        spec = jsonc.loads(text, path)
    except jsonc.JsonError as e:
        raise BenchError(str(e)) from e
    if not isinstance(spec, dict):
        raise BenchError(f"{path}: the spec must be an object")
    return spec


def _check_keys(d: Dict[str, Any], allowed: Sequence[str], where: str) -> None:
    for k in d:
        if k not in allowed:
            close = difflib.get_close_matches(k, allowed, n=1)
            hint = f"; did you mean '{close[0]}'?" if close else f"; known: {', '.join(allowed)}"
            raise BenchError(f"{where}: unknown key '{k}'{hint}")


def _positive_list(v: Any, where: str) -> Optional[List[float]]:
    if v is None:
        return None
    if isinstance(v, (int, float)):
        v = [v]
    if not isinstance(v, list) or not all(isinstance(x, (int, float)) and x > 0 for x in v):
        raise BenchError(f"{where}: expected a positive number or a list of them")
    return [float(x) for x in v]


def default_cache_dir() -> str:
    """$NEARFAR_CACHE_DIR, else $XDG_CACHE_HOME/nearfar/references or ~/.cache/nearfar/references."""
    if os.environ.get("NEARFAR_CACHE_DIR"):
        return os.environ["NEARFAR_CACHE_DIR"]
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return os.path.join(base, "nearfar", "references")


def _reference(raw: Any, seed: int, where: str) -> Dict[str, Any]:
    ref = raw
    if not isinstance(ref, dict):
        raise BenchError(f"{where}: reference must be an object")
    _check_keys(ref, REFERENCE_KEYS, f"{where}: reference")
    out = {
        "integrator": str(ref.get("integrator", DEFAULT_REFERENCE["integrator"])),
        "spp": int(ref.get("spp", DEFAULT_REFERENCE["spp"])),
        "seed": int(ref.get("seed", seed + 1000)),
        "params": dict(ref.get("params", {})),
    }
    if out["spp"] < 1:
        raise BenchError(f"{where}: reference.spp must be at least 1")
    out["noise_spp"] = int(ref.get("noise_spp", max(1, out["spp"] // NOISE_SPP_FRACTION)))
    if out["noise_spp"] < 0:
        raise BenchError(f"{where}: reference.noise_spp must be 0 (no estimate) or positive")
    if out["seed"] == seed:
        warnings.warn(f"{where}: the reference uses the methods' seed, so its noise is correlated with theirs",
                      RuntimeWarning, stacklevel=3)
    return out


def _scene(s: Any, w: str, path) -> Dict[str, Any]:
    if isinstance(s, str):
        s = {"file": s}
    if not isinstance(s, dict) or "file" not in s:
        raise BenchError(f"{w}: expected a file name or an object with 'file'")
    _check_keys(s, SCENE_KEYS, w)
    res = s.get("resolution")
    if res is not None and not (isinstance(res, list) and len(res) == 2 and all(isinstance(x, int) and x > 0 for x in res)):
        raise BenchError(f"{w}: resolution must be [width, height]")
    f = path(s["file"])
    if not os.path.isfile(f):
        raise BenchError(f"{w}: no such scene file: {f}")
    if res is not None and not f.lower().endswith(".json"):
        raise BenchError(f"{w}: resolution can only be overridden for .json scenes")
    return {"name": str(s.get("name", os.path.splitext(os.path.basename(f))[0])), "file": f, "resolution": res,
            "reference": path(s["reference"]) if s.get("reference") else None}


def _method(m: Any, w: str) -> Dict[str, Any]:
    if not isinstance(m, dict) or "integrator" not in m:
        raise BenchError(f"{w}: expected an object with 'integrator'")
    _check_keys(m, METHOD_KEYS, w)
    sweep = m.get("sweep", {})
    if not isinstance(sweep, dict) or len(sweep) > 1:
        raise BenchError(f"{w}: sweep must be an object with one knob, e.g. {{\"spp\": [1, 4, 16]}}")
    knob, values = (next(iter(sweep.items())) if sweep else (None, [None]))
    if not isinstance(values, list) or not values:
        raise BenchError(f"{w}: sweep.{knob} must be a non-empty list")
    if knob == "spp" and not all(isinstance(v, int) and v > 0 for v in values):
        raise BenchError(f"{w}: sweep.spp values must be positive integers")
    params = m.get("params", {})
    if not isinstance(params, dict):
        raise BenchError(f"{w}: params must be an object")
    if knob is not None and knob != "spp" and knob in params:
        raise BenchError(f"{w}: '{knob}' is both swept and in params")
    spp = m.get("spp")
    if spp is not None and (not isinstance(spp, int) or spp < 1):
        raise BenchError(f"{w}: spp must be a positive integer")
    if knob == "spp" and spp is not None:
        raise BenchError(f"{w}: spp is swept; do not also give 'spp'")
    integrator, denoise = _denoised(m, w)
    return {"name": str(m.get("name", f"{integrator}+{denoise}" if denoise else integrator)), "integrator": integrator,
            "spp": spp, "params": dict(params), "knob": knob, "values": list(values), "denoise": denoise}


def _denoised(m: Dict[str, Any], w: str):
    """(integrator, denoiser or None): "path+oidn" is "path" with denoise "oidn"."""
    integrator, denoise = str(m["integrator"]), m.get("denoise")
    for d in DENOISERS:
        if integrator.endswith(f"+{d}"):
            if denoise not in (None, d):
                raise BenchError(f"{w}: integrator '{integrator}' already says denoise '{d}', not '{denoise}'")
            integrator, denoise = integrator[:-len(d) - 1], d
    if denoise is not None and denoise not in DENOISERS:
        raise BenchError(f"{w}: denoise must be one of {', '.join(DENOISERS)}, got '{denoise}'")
    return integrator, denoise


def _gather_reference(raw: Any, methods: List[Dict[str, Any]], where: str) -> Optional[Dict[str, Any]]:
    """The optional gather_reference block: {rays, params, methods}; None without it."""
    if raw is None:
        return None
    w = f"{where}: gather_reference"
    if not isinstance(raw, dict):
        raise BenchError(f"{w}: expected an object, e.g. {{\"rays\": 1024}}")
    _check_keys(raw, GATHER_REFERENCE_KEYS, w)
    rays = raw.get("rays", DEFAULT_GATHER_RAYS)
    if not isinstance(rays, int) or isinstance(rays, bool) or rays < 1:
        raise BenchError(f"{w}: rays must be a positive integer")
    params = raw.get("params", {})
    if not isinstance(params, dict) or "rays" in params:
        raise BenchError(f"{w}: params must be an object of gather parameters (rays is its own key)")
    names = [m["name"] for m in methods]
    default = [m["name"] for m in methods if m["integrator"] in CACHE_INTEGRATORS and not m["denoise"]]
    chosen = raw.get("methods", default)
    if not isinstance(chosen, list) or not all(isinstance(n, str) for n in chosen):
        raise BenchError(f"{w}: methods must be a list of method names")
    for n in chosen:
        if n not in names:
            raise BenchError(f"{w}: '{n}' is not a method ({', '.join(names)})")
    return {"rays": rays, "params": dict(params), "methods": list(chosen)}


def normalize_spec(raw: Dict[str, Any], spec_path: str = "<spec>") -> Dict[str, Any]:
    """Checks a spec and fills in defaults; paths become absolute (relative to the spec)."""
    where = os.path.basename(spec_path)
    base = os.path.dirname(os.path.abspath(spec_path)) if spec_path != "<spec>" else os.getcwd()
    _check_keys(raw, TOP_KEYS, where)

    def path(p: str) -> str:
        return os.path.normpath(os.path.join(base, os.path.expanduser(str(p))))

    stem = os.path.splitext(os.path.basename(spec_path))[0] if spec_path != "<spec>" else "bench"
    spec: Dict[str, Any] = {
        "name": str(raw.get("name", stem)),
        "output": path(raw.get("output", f"{stem}-results")),
        "seed": int(raw.get("seed", 1)),
        "threads": int(raw.get("threads", 0)),
        "repeats": int(raw.get("repeats", 1)),
        "metric": str(raw.get("metric", "relmse")),
        "flip": str(raw.get("flip", "hdr")).lower(),
        "cache": path(raw["cache"]) if "cache" in raw else None,
        "target_errors": _positive_list(raw.get("target_errors"), f"{where}: target_errors"),
        "target_times": _positive_list(raw.get("target_times"), f"{where}: target_times"),
    }
    if spec["metric"] not in compare.METRICS:
        raise BenchError(f"{where}: metric must be one of {', '.join(compare.METRICS)}, got '{spec['metric']}'")
    if spec["flip"] not in ("hdr", "ldr", "none"):
        raise BenchError(f"{where}: flip must be 'hdr', 'ldr' or 'none'")
    if spec["metric"] == "flip" and spec["flip"] == "none":
        raise BenchError(f"{where}: metric 'flip' needs flip 'hdr' or 'ldr'")
    if spec["repeats"] < 1:
        raise BenchError(f"{where}: repeats must be at least 1")
    spec["reference"] = _reference(raw.get("reference", {}), spec["seed"], where)

    scenes = raw.get("scenes")
    if not isinstance(scenes, list) or not scenes:
        raise BenchError(f"{where}: 'scenes' must be a non-empty list")
    spec["scenes"] = [_scene(s, f"{where}: scenes[{i}]", path) for i, s in enumerate(scenes)]
    names = [s["name"] for s in spec["scenes"]]
    if len(set(names)) != len(names):
        raise BenchError(f"{where}: scene names must be unique, got {names}")

    methods = raw.get("methods")
    if not isinstance(methods, list) or not methods:
        raise BenchError(f"{where}: 'methods' must be a non-empty list")
    spec["methods"] = [_method(m, f"{where}: methods[{i}]") for i, m in enumerate(methods)]
    mnames = [m["name"] for m in spec["methods"]]
    if len(set(mnames)) != len(mnames):
        raise BenchError(f"{where}: method names must be unique (give 'name'), got {mnames}")
    spec["gather_reference"] = _gather_reference(raw.get("gather_reference"), spec["methods"], where)
    spec["baseline"] = str(raw.get("baseline", mnames[0]))
    if spec["baseline"] not in mnames:
        raise BenchError(f"{where}: baseline '{spec['baseline']}' is not a method ({', '.join(mnames)})")
    return spec
