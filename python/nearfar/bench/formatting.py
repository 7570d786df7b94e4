"""The bench's results as plain-text tables (what ``nearfar bench`` prints)."""

from __future__ import annotations

from typing import Any, Dict, List

from .. import compare
from .references import describe_reference


def _summary_table(sm: Dict[str, Any]) -> str:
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
    return compare.format_table(heads, rows)


def _seconds(t: Any) -> str:
    return "-" if t is None else f"{t:.3g}"


def _runs_table(runs: List[Dict[str, Any]]) -> str:
    """One row per run: time, every metric; the denoise share of the time and the error against
    the gather reference when some run has them."""
    denoised = any(r.get("denoise") for r in runs)
    vs_gather = any(r.get("metrics_vs_gather") for r in runs)
    heads = ["method", "setting", "time (s)"] + (["denoise (s)"] if denoised else []) + \
        [compare.METRIC_LABELS[k] for k in compare.METRICS] + (["relMSE vs gather", "FLIP vs gather"] if vs_gather else [])
    rows = []
    for r in runs:
        row = [r["method"], r["setting"], f"{r['time']:.3g}"]
        if denoised:
            row.append(_seconds(r.get("denoise_time")))
        row += [compare.format_value(k, r["metrics"][k]) for k in compare.METRICS]
        if vs_gather:
            g = r.get("metrics_vs_gather") or {}
            row += [compare.format_value(k, g.get(k)) if g else "-" for k in ("relmse", "flip")]
        rows.append(row)
    return compare.format_table(heads, rows, "ll" + "r" * (len(heads) - 2))


def format_results(results: Dict[str, Any]) -> str:
    """Per scene: the runs table, the equal-error / equal-time table, and the reference-noise
    estimate (a warning when it dominates some run's relMSE)."""
    out: List[str] = []
    for s in results["scenes"]:
        out.append(f"scene {s['name']} ({s['resolution'][0]}x{s['resolution'][1]}), reference: "
                   f"{describe_reference(s['reference'])}")
        out.append(_runs_table(s["runs"]))
        for g in s.get("gather_references") or []:
            out.append(f"gather reference ({g['rays']} rays, {g['spp']} spp, {g['params'].get('environment', '?')} "
                       f"environment; for {', '.join(g['runs'])}): {_seconds(g.get('time'))} s, against the "
                       f"reference relMSE {compare.format_value('relmse', g['metrics']['relmse'])}, FLIP "
                       f"{compare.format_value('flip', g['metrics']['flip'])}")
        noise = s.get("reference_noise")
        if noise:
            out.append(f"the reference's own noise: ~{noise['reference_relmse']:.3g} of every relMSE")
            if noise.get("warning"):
                out.append(f"WARNING: {noise['warning']}")
        sm = s.get("summary")
        if sm and (sm["equal_error"] or sm["equal_time"]):
            out.append("")
            out.append(_summary_table(sm))
        out.append("")
    return "\n".join(out)
