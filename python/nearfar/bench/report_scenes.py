"""A bench's results as report pages: the same scene and image descriptions whether they come
from a bench that just ran or from a results.json read back (``report_from_results``)."""

from __future__ import annotations

import json
import os
from typing import Any, Dict, List, Optional

import numpy as np

from .. import compare, report
from .references import describe_reference
from .results_files import slug


def bench_report_image(key: str, run: Dict[str, Any], image: Any, metrics: Optional[compare.Metrics] = None,
                       records: Optional[np.ndarray] = None) -> report.ReportImage:
    """One run's image; ``metrics`` (with maps) when just measured, else the run's stored numbers
    (the report computes the maps)."""
    note = run.get("records_note")
    return report.ReportImage(
        key=key, label=run["label"], image=image, method=run["method"],
        metrics=metrics.as_dict() if metrics is not None else run["metrics"], time=run["time"],
        relmse_map=metrics.relmse_map if metrics is not None else None,
        flip_map=metrics.flip_map if metrics is not None else None,
        records=records, info={"records_note": note} if note else {})


def bench_report_scene(scene: Dict[str, Any], reference: Any, images: List[report.ReportImage]) -> report.ReportScene:
    """A results.json scene entry with its reference and run images; the reference-noise warning
    goes on the page."""
    noise = scene.get("reference_noise") or {}
    return report.ReportScene(
        name=scene["name"], reference=report.ReportImage("reference", "reference", reference),
        images=images, runs=scene["runs"], summary=scene.get("summary"),
        warnings=[noise["warning"]] if noise.get("warning") else [],
        info={"file": os.path.basename(scene["file"]), "reference": describe_reference(scene["reference"])})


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
            images.append(bench_report_image(f"{slug(r['method'])}-{i}", r,
                                             compare.read_image(os.path.join(base, r["image"])), records=rec))
        scenes.append(bench_report_scene(s, ref, images))
    out = output or os.path.join(base, "report.html")
    if results.get("settings", {}).get("flip") == "none":
        flip_mode = None
    return report.write_report(out, scenes, title=f"nearfar bench: {results.get('name', '')}",
                               meta={"results": os.path.basename(results_path), "created": results.get("created")},
                               flip_mode=flip_mode)
