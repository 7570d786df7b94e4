"""Equal error, equal time and the reference's own noise: the numbers a bench derives from its
runs' (time, error) points. Pure functions of plain data; bench/paper_claim.py uses them too.

Interpolation is piecewise linear in log(time)-log(error) along a method's sweep, sorted by
time. Qualifiers say where a value is a bound rather than an interpolation: "≤" and "≥" at the
ends of the sweep, ">" when no run reaches the target (see each function).
"""

from __future__ import annotations

import math
from typing import Any, Dict, List, Optional, Sequence, Tuple

from .. import compare

Points = List[Tuple[float, float]]  # (time, error), sorted by time


def sweep_points(runs: Sequence[Dict[str, Any]], method: str, metric: str) -> Points:
    """One method's (time, error) points from run dicts with method, time and metrics; the
    metric as an error (1 - SSIM for SSIM); runs without a positive finite time and error are
    left out (log-log needs both)."""
    pts = []
    for r in runs:
        if r.get("method") != method:
            continue
        t = r.get("time")
        e = compare.as_error(metric, (r.get("metrics") or {}).get(metric))
        if t is not None and e is not None and t > 0 and e > 0 and math.isfinite(t) and math.isfinite(e):
            pts.append((float(t), float(e)))
    return sorted(pts)


def _log_lerp(x: float, x0: float, x1: float, y0: float, y1: float) -> float:
    f = (math.log(x) - math.log(x0)) / (math.log(x1) - math.log(x0))
    return math.exp(math.log(y0) + f * (math.log(y1) - math.log(y0)))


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
            return _log_lerp(target, e0, e1, t0, t1), ""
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
            return _log_lerp(target, t0, t1, e0, e1), ""
    return pts[-1][1], ""  # a single run at exactly the target time


def _round_sig(x: float, digits: int, up: bool) -> float:
    """x rounded to ``digits`` significant digits, up or down."""
    scale = 10.0 ** (math.floor(math.log10(x)) - digits + 1)
    q = x / scale
    q = math.ceil(q - 1e-9) if up else math.floor(q + 1e-9)
    return float(f"{q * scale:.{digits}g}")


def default_targets(per_method: Dict[str, Points]) -> Tuple[List[float], List[float]]:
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


def _ratio(baseline: Dict[str, Any], method: Dict[str, Any], key: str) -> Optional[float]:
    """baseline[key] / method[key] where both are interpolated values (no qualifier), else None."""
    ok = baseline.get(key) and method.get(key) and not baseline.get("qualifier") and not method.get("qualifier")
    return baseline[key] / method[key] if ok else None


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
    per = {m: sweep_points(runs, m, metric) for m in methods}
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
        out["equal_error"].append({"target": target, "methods": res,
                                   "speedup": {m: _ratio(b, res[m], "time") for m in methods}})
    for target in tt:
        res = {m: dict(zip(("error", "qualifier"), error_at_time(per[m], target))) for m in methods}
        b = res.get(baseline, {})
        out["equal_time"].append({"target": target, "methods": res,
                                  "ratio": {m: _ratio(b, res[m], "error") for m in methods}})
    if out["equal_error"]:
        first = out["equal_error"][0]["methods"]
        # matrix[mi][mj]: how much faster mi is than mj (time of mj / time of mi)
        matrix = {mi: {mj: _ratio(first[mj], first[mi], "time") for mj in methods} for mi in methods}
        out["pairwise"] = {"target": out["equal_error"][0]["target"], "matrix": matrix}
    return out


# --------------------------------------------------------------------------------------------
# The reference's own noise

def reference_relmse(path_relmse: float, path_spp: int, reference_spp: int) -> float:
    """The reference's own share of every relMSE measured against it. An independent unbiased
    image at ``path_spp`` (same integrator, another seed) has relMSE(image, reference) =
    v/path_spp + v/reference_spp for the per-sample relative variance v; the reference adds
    v/reference_spp to every method's relMSE, whatever the method."""
    v = path_relmse / (1.0 / path_spp + 1.0 / reference_spp)
    return v / reference_spp


def reference_noise_check(runs: Sequence[Dict[str, Any]], share: float) -> Dict[str, Any]:
    """Which runs' relMSE is mostly the reference's noise (``share`` more than half of it): their
    ranking by relMSE ranks the reference's noise. Returns {reference_relmse, dominated (labels),
    runs, best_relmse, warning (None when no run is dominated)}."""
    rel = [(r.get("label", r.get("method")), (r.get("metrics") or {}).get("relmse")) for r in runs]
    rel = [(label, e) for label, e in rel if e is not None and math.isfinite(e)]
    dominated = [label for label, e in rel if share > 0.5 * e]
    best = min((e for _, e in rel), default=None)
    warning = None
    if dominated:
        warning = (f"the reference's own noise adds about {share:.3g} to every relMSE, more than half of "
                   f"the relMSE of {len(dominated)} of {len(rel)} runs (best relMSE {best:.3g}): those are "
                   "ranked by the reference's noise, not their own; render the reference with more spp "
                   "(its share falls as 1/spp)")
    return {"reference_relmse": share, "dominated": dominated, "runs": len(rel), "best_relmse": best,
            "warning": warning}
