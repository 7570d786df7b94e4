"""``nearfar bench SPEC``: render scenes with sweeps of integrator settings, measure time and
error against a reference, and write ``results.json`` and ``report.html``.

A spec is a JSON or TOML file (``.toml``; Python 3.11's tomllib, or the tomli package)::

    {
      "name": "cbox sweep",
      "output": "cbox-results",              # default: <spec stem>-results next to the spec
      "seed": 1, "threads": 0, "repeats": 1,  # repeats: the time is the fastest of N renders
      "reference": {"integrator": "path", "spp": 1024, "seed": 1001, "params": {}},
      "metric": "relmse",                     # for equal error / equal time: relmse rmse ssim flip
      "baseline": "path",                     # speed-ups are relative to it (default: first method)
      "target_errors": [0.01], "target_times": [2.0],   # optional, see summarize()
      "flip": "hdr",                          # or "none" to skip FLIP (it is the slowest metric)
      "cache": "~/.cache/nearfar/references", # reference images, see below
      "scenes": [{"name": "cbox", "file": "cbox.json", "resolution": [64, 48]},
                 {"file": "other.json", "reference": "other_ref.exr"}],
      "methods": [{"name": "path", "integrator": "path", "params": {"max_depth": 8},
                   "sweep": {"spp": [1, 4, 16, 64]}}]
    }

Relative paths are relative to the spec file. A sweep has one knob: ``spp`` or any integrator
parameter (then ``spp`` of the method, else the scene's, is used for every point). ``resolution``
overrides the camera's (JSON scenes only).

References: a scene's ``reference`` image if given, else a render with the ``reference``
settings (path tracing at high spp), cached as EXR under the cache directory (``cache`` in the
spec, ``--cache``, $NEARFAR_CACHE_DIR, else $XDG_CACHE_HOME/nearfar/references or
~/.cache/nearfar/references). The cache key is a SHA-256 of the scene file's bytes, the
resolution, the reference integrator, spp, seed and parameters; files the scene references
(meshes, textures) are not hashed: use ``--refresh-reference`` after changing them. The
reference seed differs from the methods' seed so that their noise is independent.

Record positions: a render AOV whose name contains "record" (e.g. "records" from the cache
integrators; (H, W) or (H, W, 3), > 0 where a record is) is saved next to the image as .npy and
shown in the report over the image.

Time is the render's ``total`` phase (prepare + image; without scene loading), seconds on this
machine; every phase is kept in results.json.
"""

from __future__ import annotations

import argparse
import difflib
import hashlib
import importlib
import json
import math
import os
import re
import shutil
import sys
import time
import warnings
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np

from . import compare, report

RESULTS_FORMAT = 1
DEFAULT_REFERENCE = {"integrator": "path", "spp": 1024, "params": {}}


class BenchError(ValueError):
    """A bad spec, a failed render, or a missing compiled module."""


# --------------------------------------------------------------------------------------------
# Spec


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
    """Reads a JSON or TOML spec (by extension) into a dict, unvalidated."""
    path = os.fspath(path)
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError as e:
        raise BenchError(f"{path}: {e.strerror}") from e
    if path.lower().endswith(".toml"):
        return _toml_loads(text, path)
    try:
        spec = json.loads(text)
    except json.JSONDecodeError as e:
        raise BenchError(f"{path}:{e.lineno}:{e.colno}: {e.msg}") from e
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


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9._-]+", "_", str(text)).strip("_") or "x"


def default_cache_dir() -> str:
    if os.environ.get("NEARFAR_CACHE_DIR"):
        return os.environ["NEARFAR_CACHE_DIR"]
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return os.path.join(base, "nearfar", "references")


def normalize_spec(raw: Dict[str, Any], spec_path: str = "<spec>") -> Dict[str, Any]:
    """Checks a spec and fills in defaults; paths become absolute (relative to the spec)."""
    where = os.path.basename(spec_path)
    base = os.path.dirname(os.path.abspath(spec_path)) if spec_path != "<spec>" else os.getcwd()
    _check_keys(raw, ["name", "output", "seed", "threads", "repeats", "reference", "metric", "baseline",
                      "target_errors", "target_times", "flip", "cache", "scenes", "methods"], where)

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

    ref = raw.get("reference", {})
    if not isinstance(ref, dict):
        raise BenchError(f"{where}: reference must be an object")
    _check_keys(ref, ["integrator", "spp", "seed", "params"], f"{where}: reference")
    spec["reference"] = {
        "integrator": str(ref.get("integrator", DEFAULT_REFERENCE["integrator"])),
        "spp": int(ref.get("spp", DEFAULT_REFERENCE["spp"])),
        "seed": int(ref.get("seed", spec["seed"] + 1000)),
        "params": dict(ref.get("params", {})),
    }
    if spec["reference"]["spp"] < 1:
        raise BenchError(f"{where}: reference.spp must be at least 1")
    if spec["reference"]["seed"] == spec["seed"]:
        warnings.warn(f"{where}: the reference uses the methods' seed, so its noise is correlated with theirs",
                      RuntimeWarning, stacklevel=2)

    scenes = raw.get("scenes")
    if not isinstance(scenes, list) or not scenes:
        raise BenchError(f"{where}: 'scenes' must be a non-empty list")
    spec["scenes"] = []
    for i, s in enumerate(scenes):
        w = f"{where}: scenes[{i}]"
        if isinstance(s, str):
            s = {"file": s}
        if not isinstance(s, dict) or "file" not in s:
            raise BenchError(f"{w}: expected a file name or an object with 'file'")
        _check_keys(s, ["name", "file", "resolution", "reference"], w)
        res = s.get("resolution")
        if res is not None and not (isinstance(res, list) and len(res) == 2 and all(isinstance(x, int) and x > 0 for x in res)):
            raise BenchError(f"{w}: resolution must be [width, height]")
        f = path(s["file"])
        if not os.path.isfile(f):
            raise BenchError(f"{w}: no such scene file: {f}")
        if res is not None and not f.lower().endswith(".json"):
            raise BenchError(f"{w}: resolution can only be overridden for .json scenes")
        spec["scenes"].append({"name": str(s.get("name", os.path.splitext(os.path.basename(f))[0])),
                               "file": f, "resolution": res,
                               "reference": path(s["reference"]) if s.get("reference") else None})
    names = [s["name"] for s in spec["scenes"]]
    if len(set(names)) != len(names):
        raise BenchError(f"{where}: scene names must be unique, got {names}")

    methods = raw.get("methods")
    if not isinstance(methods, list) or not methods:
        raise BenchError(f"{where}: 'methods' must be a non-empty list")
    spec["methods"] = []
    for i, m in enumerate(methods):
        w = f"{where}: methods[{i}]"
        if not isinstance(m, dict) or "integrator" not in m:
            raise BenchError(f"{w}: expected an object with 'integrator'")
        _check_keys(m, ["name", "integrator", "spp", "params", "sweep"], w)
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
        spec["methods"].append({"name": str(m.get("name", m["integrator"])), "integrator": str(m["integrator"]),
                                "spp": spp, "params": dict(params), "knob": knob, "values": list(values)})
    mnames = [m["name"] for m in spec["methods"]]
    if len(set(mnames)) != len(mnames):
        raise BenchError(f"{where}: method names must be unique (give 'name'), got {mnames}")
    spec["baseline"] = str(raw.get("baseline", mnames[0]))
    if spec["baseline"] not in mnames:
        raise BenchError(f"{where}: baseline '{spec['baseline']}' is not a method ({', '.join(mnames)})")
    return spec


# --------------------------------------------------------------------------------------------
# Equal error and equal time


def _points(runs: Sequence[Dict[str, Any]], method: str, metric: str) -> List[Tuple[float, float]]:
    pts = []
    for r in runs:
        if r.get("method") != method:
            continue
        t = r.get("time")
        e = compare.as_error(metric, (r.get("metrics") or {}).get(metric))
        if t is not None and e is not None and t > 0 and e > 0 and math.isfinite(t) and math.isfinite(e):
            pts.append((float(t), float(e)))
    return sorted(pts)


def time_to_error(points: Sequence[Tuple[float, float]], target: float) -> Tuple[Optional[float], str]:
    """Time a method needs to reach ``target`` error, from its (time, error) sweep: piecewise
    linear in log-log along increasing time, at the first crossing. Returns (time, qualifier):
    "" interpolated; "≤" the fastest run is already at or below the target (the time is its
    time); ">" no run reaches it (the time is the longest run's); (None, "") without points."""
    pts = sorted(points)
    if not pts:
        return None, ""
    if pts[0][1] <= target:
        return pts[0][0], "≤"
    for (t0, e0), (t1, e1) in zip(pts, pts[1:]):
        if e0 > target >= e1:
            if t1 == t0:
                return t0, ""
            f = (math.log(target) - math.log(e0)) / (math.log(e1) - math.log(e0))
            return math.exp(math.log(t0) + f * (math.log(t1) - math.log(t0))), ""
    return pts[-1][0], ">"


def error_at_time(points: Sequence[Tuple[float, float]], target: float) -> Tuple[Optional[float], str]:
    """A method's error at time ``target``, interpolated in log-log between the runs around it.
    Outside the sweep: the fastest run's error with "≥" (target below it) or the slowest run's with
    "≤" (target above it)."""
    pts = sorted(points)
    if not pts:
        return None, ""
    if target < pts[0][0]:
        return pts[0][1], "≥"
    if target > pts[-1][0]:
        return pts[-1][1], "≤"
    for (t0, e0), (t1, e1) in zip(pts, pts[1:]):
        if t0 <= target <= t1:
            if t1 == t0:
                return min(e0, e1), ""
            f = (math.log(target) - math.log(t0)) / (math.log(t1) - math.log(t0))
            return math.exp(math.log(e0) + f * (math.log(e1) - math.log(e0))), ""
    return pts[-1][1], ""  # a single run at exactly the target time


def _round_sig(x: float, digits: int, up: bool) -> float:
    """x rounded to ``digits`` significant digits, up or down."""
    scale = 10.0 ** (math.floor(math.log10(x)) - digits + 1)
    q = x / scale
    q = math.ceil(q - 1e-9) if up else math.floor(q + 1e-9)
    return float(f"{q * scale:.{digits}g}")


def default_targets(per_method: Dict[str, List[Tuple[float, float]]]) -> Tuple[List[float], List[float]]:
    """Target error: the lowest error every method reaches (max over methods of their smallest
    error), rounded up to 2 digits. Target time: inside every method's time range if they overlap
    (geometric middle of the overlap), else the shortest longest run; rounded down to 2 digits."""
    pm = [p for p in per_method.values() if p]
    if not pm:
        return [], []
    e = max(min(x[1] for x in p) for p in pm)
    lo = max(p[0][0] for p in pm)
    hi = min(p[-1][0] for p in pm)
    t = math.sqrt(lo * hi) if lo <= hi else hi
    return [_round_sig(e, 2, up=True)], [_round_sig(t, 2, up=False)]


def summarize(runs: Sequence[Dict[str, Any]], methods: Sequence[str], metric: str = "relmse",
              baseline: Optional[str] = None, target_errors: Optional[Sequence[float]] = None,
              target_times: Optional[Sequence[float]] = None) -> Dict[str, Any]:
    """Equal-error and equal-time views of one scene's runs. For each target error: every
    method's time to reach it and the speed-up time(baseline) / time(method); for each target
    time: every method's error then and the ratio error(baseline) / error(method) (> 1: the method
    is better). Ratios only where both values are interpolated (no qualifier). ``pairwise``: the
    speed-up of every method over every other at the first target error."""
    methods = list(methods)
    baseline = baseline or (methods[0] if methods else None)
    per = {m: _points(runs, m, metric) for m in methods}
    de, dt = default_targets(per)
    te = list(target_errors) if target_errors else de
    tt = list(target_times) if target_times else dt
    out: Dict[str, Any] = {"metric": metric, "baseline": baseline, "methods": methods,
                           "equal_error": [], "equal_time": [], "pairwise": None,
                           "targets_from": {"errors": "spec" if target_errors else "default",
                                            "times": "spec" if target_times else "default"}}
    for target in te:
        res = {m: dict(zip(("time", "qualifier"), time_to_error(per[m], target))) for m in methods}
        b = res.get(baseline, {})
        speedup = {}
        for m in methods:
            ok = b.get("time") and res[m]["time"] and not b.get("qualifier") and not res[m]["qualifier"]
            speedup[m] = b["time"] / res[m]["time"] if ok else None
        out["equal_error"].append({"target": target, "methods": res, "speedup": speedup})
    for target in tt:
        res = {m: dict(zip(("error", "qualifier"), error_at_time(per[m], target))) for m in methods}
        b = res.get(baseline, {})
        ratio = {}
        for m in methods:
            ok = b.get("error") and res[m]["error"] and not b.get("qualifier") and not res[m]["qualifier"]
            ratio[m] = b["error"] / res[m]["error"] if ok else None
        out["equal_time"].append({"target": target, "methods": res, "ratio": ratio})
    if out["equal_error"]:
        first = out["equal_error"][0]["methods"]
        matrix: Dict[str, Dict[str, Optional[float]]] = {}
        for mi in methods:
            matrix[mi] = {}
            for mj in methods:
                a, b2 = first[mi], first[mj]
                ok = a["time"] and b2["time"] and not a["qualifier"] and not b2["qualifier"]
                matrix[mi][mj] = b2["time"] / a["time"] if ok else None  # how much faster mi is than mj
        out["pairwise"] = {"target": out["equal_error"][0]["target"], "matrix": matrix}
    return out


# --------------------------------------------------------------------------------------------
# Running


def _nearfar():
    try:
        nf = importlib.import_module("nearfar")
        getattr(nf, "render")
        importlib.import_module("nearfar._nearfar")
    except (ImportError, AttributeError) as e:
        raise BenchError("nearfar bench renders through the compiled module nearfar._nearfar, which is not "
                         f"importable ({e}); build it (scripts/setup.sh) and run with PYTHONPATH=build/python") from e
    return nf


def _file_sha256(path: str) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def reference_key(scene_file: str, resolution: Sequence[int], reference: Dict[str, Any]) -> str:
    """The reference cache key: SHA-256 of the scene file's bytes, resolution and the reference
    render settings (integrator, spp, seed, params)."""
    doc = {"scene_sha256": _file_sha256(scene_file), "resolution": list(resolution),
           "integrator": reference["integrator"], "spp": reference["spp"], "seed": reference["seed"],
           "params": reference["params"], "filter": "box"}
    return hashlib.sha256(json.dumps(doc, sort_keys=True, default=str).encode()).hexdigest()


def _load_scene(nf, s: Dict[str, Any]):
    if s["resolution"] is None:
        return nf.load(s["file"])
    with open(s["file"], encoding="utf-8") as f:
        d = json.load(f)
    d.setdefault("camera", {})["resolution"] = list(s["resolution"])
    return nf.load_dict(d, base_dir=os.path.dirname(s["file"]))


def _render(nf, scene, what: str, integrator: str, spp: Optional[int], seed: int, threads: int,
            params: Dict[str, Any]):
    try:
        return nf.render(scene, integrator=integrator, spp=spp, seed=seed, threads=threads, **params)
    except nf.Error as e:
        raise BenchError(f"{what}: {e}") from e


def _records_aov(aovs: Dict[str, Any]) -> Tuple[Optional[str], Optional[np.ndarray]]:
    for name in sorted(aovs):
        if "record" in name.lower():
            return name, np.asarray(aovs[name])
    return None, None


# The cache integrators show their records in a debug view (dots at record centres); the
# report's record overlay is that view's dots as a mask.
_RECORD_VIEWS = {
    "irradiance_cache": ("irradiance_cache_records", {}),
    "radiance_cache": ("radiance_cache", {"view": "records"}),
}


def _records_from_view(nf, scene, what: str, integrator: str, seed: int, threads: int,
                       params: Dict[str, Any]) -> Tuple[Optional[str], Optional[np.ndarray]]:
    if integrator not in _RECORD_VIEWS:
        return None, None
    view, extra = _RECORD_VIEWS[integrator]
    view_params = {k: v for k, v in params.items() if k != "view"}
    view_params.update(extra)
    r = _render(nf, scene, what + " (records view)", view, 1, seed, threads, view_params)
    img = np.asarray(r.image, dtype=np.float32)
    # Record centres are drawn saturated red-orange; everything else is dimmed albedo or rings.
    mask = ((img[..., 0] > 0.85) & (img[..., 1] < 0.35) & (img[..., 2] < 0.35)).astype(np.float32)
    return f"{view} view", mask


def _stderr(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def _write_json(path: str, doc: Any) -> None:
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(doc, f, indent=1, allow_nan=False, default=_json_default)
        f.write("\n")
    os.replace(tmp, path)


def _json_default(v: Any) -> Any:
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, tuple):
        return list(v)
    raise TypeError(f"cannot store {type(v).__name__} in results.json")


def _finite_stats(obj: Any) -> Any:
    """Stats with NaN/inf replaced by None (JSON has neither)."""
    if isinstance(obj, dict):
        return {k: _finite_stats(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_finite_stats(v) for v in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def get_reference(nf, spec: Dict[str, Any], s: Dict[str, Any], scene, cache_dir: Optional[str], refresh: bool,
                  log: Callable[[str], None]) -> Tuple[np.ndarray, Dict[str, Any]]:
    """The scene's reference image and a description (source, cache file, key, time)."""
    w, h = scene.resolution
    if s["reference"]:
        img = compare.read_image(s["reference"])
        if img.shape[:2] != (h, w):
            raise BenchError(f"scene {s['name']}: reference {s['reference']} is {img.shape[1]}x{img.shape[0]}, "
                             f"the scene renders {w}x{h}")
        return img, {"source": "file", "image": s["reference"]}
    ref = spec["reference"]
    key = reference_key(s["file"], (w, h), ref)
    info: Dict[str, Any] = {"source": "render", "key": key, "integrator": ref["integrator"], "spp": ref["spp"],
                            "seed": ref["seed"], "params": ref["params"]}
    path = None
    if cache_dir:
        os.makedirs(cache_dir, exist_ok=True)
        path = os.path.join(cache_dir, f"{_slug(s['name'])}-{w}x{h}-{key[:16]}.exr")
        meta_path = path[:-4] + ".json"
        info["image"] = path
        if os.path.isfile(path) and not refresh:
            img = compare.read_image(path)
            if img.shape[:2] == (h, w):
                info["cached"] = True
                if os.path.isfile(meta_path):
                    with open(meta_path, encoding="utf-8") as f:
                        info["time"] = json.load(f).get("time")
                log(f"[{s['name']}] reference from cache {path}")
                return img, info
    log(f"[{s['name']}] rendering the reference: {ref['integrator']} {ref['spp']} spp, {w}x{h} ...")
    t0 = time.perf_counter()
    r = _render(nf, scene, f"scene {s['name']}, reference", ref["integrator"], ref["spp"], ref["seed"],
                spec["threads"], ref["params"])
    if r.cancelled:
        raise KeyboardInterrupt
    img = np.asarray(r.image, dtype=np.float32)
    info.update(cached=False, time=r.stats.get("phases", {}).get("total", time.perf_counter() - t0))
    if path:
        nf.write_image(path, img)
        _write_json(path[:-4] + ".json", {"scene": s["file"], "resolution": [w, h], **{k: info[k] for k in (
            "key", "integrator", "spp", "seed", "params", "time")}, "stats": _finite_stats(r.stats)})
    log(f"[{s['name']}] reference done in {info['time']:.3g} s")
    return img, info


def run_bench(spec_path: str, output: Optional[str] = None, cache_dir: Optional[str] = None,
              refresh_reference: bool = False, make_report: bool = True,
              log: Callable[[str], None] = _stderr) -> Dict[str, Any]:
    """Runs a spec; writes <output>/results.json, images/ and report.html; returns the results."""
    spec = normalize_spec(load_spec(spec_path), spec_path)
    nf = _nearfar()
    out_dir = os.path.abspath(output) if output else spec["output"]
    cache = cache_dir or spec["cache"] or default_cache_dir()
    os.makedirs(out_dir, exist_ok=True)
    flip_mode = None if spec["flip"] == "none" else spec["flip"]
    results: Dict[str, Any] = {
        "format": RESULTS_FORMAT, "name": spec["name"], "spec": os.path.abspath(spec_path),
        "created": time.strftime("%Y-%m-%dT%H:%M:%S%z"), "nearfar_version": getattr(nf, "__version__", None),
        "host": {"cpus": os.cpu_count(), "threads": spec["threads"]},
        "settings": {k: spec[k] for k in ("seed", "threads", "repeats", "metric", "baseline", "flip",
                                          "target_errors", "target_times", "reference")},
        "definitions": {"relmse_eps": compare.RELMSE_EPS, "time": "stats.phases.total (prepare + image), seconds",
                        "ssim": "display-encoded luminance, 11x11 Gaussian sigma 1.5",
                        "flip": "mean FLIP by flip-evaluator" if flip_mode else "not computed"},
        "scenes": [], "interrupted": False,
    }
    report_scenes = []
    results_path = os.path.join(out_dir, "results.json")
    try:
        for s in spec["scenes"]:
            scene = _load_scene(nf, s)
            w, h = scene.resolution
            img_dir = os.path.join(out_dir, "images", _slug(s["name"]))
            os.makedirs(img_dir, exist_ok=True)
            ref_img, ref_info = get_reference(nf, spec, s, scene, cache, refresh_reference, log)
            ref_copy = os.path.join(img_dir, "reference.exr")
            if ref_info.get("image") and os.path.isfile(ref_info["image"]) and ref_info["image"].endswith(".exr"):
                shutil.copyfile(ref_info["image"], ref_copy)
            else:
                nf.write_image(ref_copy, ref_img)
            sres: Dict[str, Any] = {"name": s["name"], "file": s["file"], "resolution": [w, h],
                                    "reference": dict(ref_info, copy=os.path.relpath(ref_copy, out_dir)), "runs": []}
            results["scenes"].append(sres)
            rimages = []
            for m in spec["methods"]:
                for value in m["values"]:
                    params = dict(m["params"])
                    spp = m["spp"]
                    if m["knob"] == "spp":
                        spp = value
                    elif m["knob"] is not None:
                        params[m["knob"]] = value
                    setting = f"{m['knob']}={value}" if m["knob"] else "default"
                    label = f"{m['name']} {setting}" if m["knob"] else m["name"]
                    what = f"scene {s['name']}, {label}"
                    times, r = [], None
                    for _ in range(spec["repeats"]):
                        rr = _render(nf, scene, what, m["integrator"], spp, spec["seed"], spec["threads"], params)
                        if rr.cancelled:
                            raise KeyboardInterrupt
                        times.append(float(rr.stats["phases"]["total"]))
                        if r is None:
                            r = rr
                    img = np.asarray(r.image, dtype=np.float32)
                    with warnings.catch_warnings(record=True) as caught:
                        warnings.simplefilter("always")
                        met = compare.evaluate(img, ref_img, flip_mode=flip_mode, maps=True, name=what)
                    for wmsg in caught:
                        log(f"warning: {wmsg.message}")
                    base = f"{_slug(m['name'])}-{_slug(setting)}"
                    img_path = os.path.join(img_dir, base + ".exr")
                    r.write(img_path)
                    rec_name, rec = _records_aov(r.aovs)
                    if rec is None:
                        rec_name, rec = _records_from_view(nf, scene, what, m["integrator"], spec["seed"],
                                                           spec["threads"], params)
                    rec_path = None
                    if rec is not None:
                        rec_path = os.path.join(img_dir, base + "." + _slug(rec_name) + ".npy")
                        np.save(rec_path, rec)
                    stats = _finite_stats(r.stats)
                    run = {"scene": s["name"], "method": m["name"], "integrator": m["integrator"],
                           "knob": m["knob"], "value": value, "setting": setting, "label": label,
                           "spp": stats.get("spp", spp), "seed": spec["seed"], "params": params,
                           "settings": stats.get("settings"), "time": min(times), "times": times,
                           "phases": stats.get("phases", {}), "counters": stats.get("counters", {}),
                           "metrics": met.as_dict(), "image": os.path.relpath(img_path, out_dir),
                           "aovs": sorted(r.aovs), "records": os.path.relpath(rec_path, out_dir) if rec_path else None}
                    sres["runs"].append(run)
                    log(f"[{s['name']}] {label}: {run['time']:.3g} s, "
                        + ", ".join(f"{compare.METRIC_LABELS[k]} {compare.format_value(k, met.as_dict()[k])}"
                                    for k in compare.METRICS))
                    rimages.append(report.ReportImage(
                        key=f"{_slug(m['name'])}-{len(rimages)}", label=label, image=img, method=m["name"],
                        metrics=met.as_dict(), time=run["time"], relmse_map=met.relmse_map, flip_map=met.flip_map,
                        records=rec, info={"records_note": rec_name} if rec_name else {}))
            sres["summary"] = summarize(sres["runs"], [m["name"] for m in spec["methods"]], spec["metric"],
                                        spec["baseline"], spec["target_errors"], spec["target_times"])
            if make_report:
                report_scenes.append(report.ReportScene(
                    name=s["name"], reference=report.ReportImage("reference", "reference", ref_img),
                    images=rimages, runs=sres["runs"], summary=sres["summary"],
                    info={"file": os.path.basename(s["file"]),
                          "reference": _reference_note(ref_info)}))
    except KeyboardInterrupt:
        results["interrupted"] = True
        _write_json(results_path, results)
        log(f"interrupted; partial results in {results_path}")
        raise
    _write_json(results_path, results)
    results["results_path"] = results_path
    if make_report:
        path = os.path.join(out_dir, "report.html")
        report.write_report(path, report_scenes, title=f"nearfar bench: {spec['name']}",
                            meta={"spec": os.path.basename(spec_path), "created": results["created"],
                                  "cpus": os.cpu_count()}, flip_mode=flip_mode)
        results["report_path"] = path
    return results


def _reference_note(info: Dict[str, Any]) -> str:
    if info.get("source") == "file":
        return os.path.basename(info["image"])
    return f"{info['integrator']} {info['spp']} spp" + (" (cached)" if info.get("cached") else "")


def report_from_results(results_path: str, output: Optional[str] = None, flip_mode: Optional[str] = "hdr") -> str:
    """Rebuilds report.html from a results.json and the images next to it."""
    with open(results_path, encoding="utf-8") as f:
        results = json.load(f)
    base = os.path.dirname(os.path.abspath(results_path))
    scenes = []
    for s in results["scenes"]:
        ref = compare.read_image(os.path.join(base, s["reference"]["copy"]))
        images = []
        for i, r in enumerate(s["runs"]):
            rec = np.load(os.path.join(base, r["records"])) if r.get("records") else None
            images.append(report.ReportImage(key=f"{_slug(r['method'])}-{i}", label=r["label"],
                                             image=compare.read_image(os.path.join(base, r["image"])),
                                             method=r["method"], metrics=r["metrics"], time=r["time"], records=rec))
        scenes.append(report.ReportScene(name=s["name"], reference=report.ReportImage("reference", "reference", ref),
                                         images=images, runs=s["runs"], summary=s.get("summary"),
                                         info={"file": os.path.basename(s["file"]),
                                               "reference": _reference_note(s["reference"])}))
    out = output or os.path.join(base, "report.html")
    if results.get("settings", {}).get("flip") == "none":
        flip_mode = None
    report.write_report(out, scenes, title=f"nearfar bench: {results.get('name', '')}",
                        meta={"results": os.path.basename(results_path), "created": results.get("created")},
                        flip_mode=flip_mode)
    return out


# --------------------------------------------------------------------------------------------
# Text output


def format_results(results: Dict[str, Any]) -> str:
    out = []
    for s in results["scenes"]:
        out.append(f"scene {s['name']} ({s['resolution'][0]}x{s['resolution'][1]}), reference: "
                   f"{_reference_note(s['reference'])}")
        rows = [[r["method"], r["setting"], f"{r['time']:.3g}"] +
                [compare.format_value(k, r["metrics"][k]) for k in compare.METRICS] for r in s["runs"]]
        out.append(compare.format_table(["method", "setting", "time (s)", "relMSE", "RMSE", "SSIM", "FLIP"], rows,
                                        "llrrrrr"))
        sm = s.get("summary")
        if sm and (sm["equal_error"] or sm["equal_time"]):
            metric = compare.METRIC_LABELS[sm["metric"]] if sm["metric"] != "ssim" else "1-SSIM"
            heads = ["method"]
            for ee in sm["equal_error"]:
                heads += [f"time to {metric} {ee['target']:.3g}", f"speed-up vs {sm['baseline']}"]
            for et in sm["equal_time"]:
                heads += [f"{metric} at {et['target']:.3g} s", f"ratio {sm['baseline']}/method"]
            rows = []
            for m in sm["methods"]:
                row = [m]
                for ee in sm["equal_error"]:
                    d = ee["methods"][m]
                    row.append("-" if d["time"] is None else f"{d['qualifier']}{d['time']:.3g} s")
                    sp = ee["speedup"][m]
                    row.append("-" if sp is None else f"{sp:.3g}x")
                for et in sm["equal_time"]:
                    d = et["methods"][m]
                    row.append("-" if d["error"] is None else f"{d['qualifier']}{d['error']:.3g}")
                    ra = et["ratio"][m]
                    row.append("-" if ra is None else f"{ra:.3g}x")
                rows.append(row)
            out.append("")
            out.append(compare.format_table(heads, rows))
        out.append("")
    return "\n".join(out)


# --------------------------------------------------------------------------------------------
# Command line


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("spec", help="bench spec (.json or .toml)")
    p.add_argument("-o", "--output", help="output directory (default: the spec's 'output', else <spec>-results)")
    p.add_argument("--cache", help="reference cache directory (default: the spec's 'cache', $NEARFAR_CACHE_DIR, "
                                   "~/.cache/nearfar/references)")
    p.add_argument("--refresh-reference", action="store_true", help="render the references again")
    p.add_argument("--no-report", action="store_true", help="write results.json only")
    p.add_argument("--json", action="store_true", help="print results.json instead of tables")


def run(args: argparse.Namespace) -> int:
    try:
        results = run_bench(args.spec, args.output, args.cache, args.refresh_reference, not args.no_report)
    except BenchError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130
    if args.json:
        print(json.dumps({k: v for k, v in results.items() if k not in ("results_path", "report_path")},
                         indent=1, default=_json_default))
    else:
        print(format_results(results))
    print(f"wrote {results['results_path']}" + (f" and {results['report_path']}" if "report_path" in results else ""),
          file=sys.stderr)
    return 0


def main(argv: Optional[List[str]] = None) -> int:
    p = argparse.ArgumentParser(prog="nearfar bench", description=__doc__.split("\n\n")[0])
    add_arguments(p)
    return run(p.parse_args(argv))


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
