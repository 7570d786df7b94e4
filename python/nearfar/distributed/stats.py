"""The statistics of a distributed render, made to equal a local render's counters.

A local render adds the integrator's counters once, after the image (``Integrator::report``).
Here every tile task returns the integrator's counters before and after its pixels (on its own
worker, one task at a time), and the counters the tiles changed are merged from those:
additive counters are summed over the tasks' differences, ``*_max`` counters take the largest
value, and the ratios below are recomputed from their integer numerators and denominators, each
recovered exactly from the reported ratio (the numerators stay far below 2^51). The result is
the local render's value bit for bit; the counters no tile changed (the build's) are the same on
every worker and are taken from one of them. A task that was run twice (a worker died) is
counted once: only the results the client received are merged.
"""

from __future__ import annotations

from typing import Callable, Dict, List, Tuple

Counters = Dict[str, float]

_RC_LOOKUPS = "radiance_cache.lookups"
_RC_MEANS = {  # key -> scale of its integer numerator (sums in millionths for the form factors)
    "radiance_cache.near_triangles_mean": 1,
    "radiance_cache.near_contributing_mean": 1,
    "radiance_cache.near_nodes_mean": 1,
    "radiance_cache.near_sum_f_mean": 1_000_000,
    "radiance_cache.near_double_counted_f_mean": 1_000_000,
}


def _rc_numerator(key: str) -> Callable[[Counters], int]:
    scale = _RC_MEANS[key]
    return lambda c: round(c.get(key, 0.0) * max(1.0, c.get(_RC_LOOKUPS, 0.0)) * scale)


def _rc_final(key: str) -> Callable[[int, Counters], float]:
    scale = _RC_MEANS[key]
    if scale == 1:
        return lambda total, c: float(total) / max(1.0, c.get(_RC_LOOKUPS, 0.0))
    return lambda total, c: float(total) * 1e-6 / max(1.0, c.get(_RC_LOOKUPS, 0.0))


def _ic_covered(c: Counters) -> float:
    return c.get("irradiance_cache.lookups", 0.0) - c.get("irradiance_cache.uncovered_lookups", 0.0)


# key -> (integer numerator of a counters dict, the merged value from the summed numerator)
RATIOS: Dict[str, Tuple[Callable[[Counters], int], Callable[[int, Counters], float]]] = {
    **{k: (_rc_numerator(k), _rc_final(k)) for k in _RC_MEANS},
    "irradiance_cache.records_per_lookup": (
        lambda c: round(c.get("irradiance_cache.records_per_lookup", 0.0) * _ic_covered(c)),
        lambda total, c: float(total) / _ic_covered(c) if _ic_covered(c) > 0 else 0.0),
    "irradiance_cache.lookups_per_record": (
        lambda c: 0,
        lambda total, c: (c.get("irradiance_cache.lookups", 0.0) / c["irradiance_cache.records"]
                          if c.get("irradiance_cache.records", 0.0) > 0 else 0.0)),
}


def merge_counters(base: Counters, tiles: List[Tuple[Counters, Counters]]) -> Counters:
    """``base``: the integrator's counters after its build; ``tiles``: (before, after) per tile."""
    changed = set()
    for before, after in tiles:
        for k, v in after.items():
            if before.get(k) != v:
                changed.add(k)
    merged = dict(base)
    ratios = []
    for k in sorted(changed):
        if k in RATIOS:
            ratios.append(k)
        elif k.endswith("_max"):
            merged[k] = max(after.get(k, 0.0) for _, after in tiles)
        else:
            merged[k] = base.get(k, 0.0) + sum(after.get(k, 0.0) - before.get(k, 0.0) for before, after in tiles)
    for k in ratios:  # after the additive counters they divide by
        numerator, final = RATIOS[k]
        total = numerator(base) + sum(numerator(after) - numerator(before) for before, after in tiles)
        merged[k] = final(total, merged)
    return merged
