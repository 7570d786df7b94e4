"""Running a spec: every scene's reference, then every method at every sweep value; each run
measured against the reference and saved (image, records, stats) as it finishes.

Time is the render's ``total`` phase (prepare + image; without scene loading), plus the denoise
time for a denoised method (``path+oidn``; denoise.py), the fastest of ``repeats`` renders; every
phase is kept in results.json. Cache methods named by the spec's ``gather_reference`` are also
measured against a many-ray gather from their own GI solution (gather_references.py).
"""

from __future__ import annotations

import os
import shutil
import sys
import time
import warnings
from typing import Any, Callable, Dict, List, Optional

import numpy as np

from .. import compare, report
from .analysis import reference_noise_check, summarize
from .denoise import denoise_description, load_pyoidn, oidn_denoise, warm_up
from .gather_references import SceneGatherReferences, metrics_pair
from .records import records_of_render
from .references import get_reference
from .renders import compiled_nearfar, render
from .report_scenes import bench_report_image, bench_report_scene
from .results_files import RESULTS_FORMAT, finite_stats, slug, write_json
from .scenes import load_scene
from .spec import default_cache_dir, load_spec, normalize_spec


def stderr_log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def _settings(m: Dict[str, Any], value: Any):
    """(spp, params, setting, label) of a method at one sweep value."""
    params = dict(m["params"])
    spp = m["spp"]
    if m["knob"] == "spp":
        spp = value
    elif m["knob"] is not None:
        params[m["knob"]] = value
    setting = f"{m['knob']}={value}" if m["knob"] else "default"
    label = f"{m['name']} {setting}" if m["knob"] else m["name"]
    return spp, params, setting, label


def _render_timed(nf, spec, scene, what, m, spp, params, pyoidn):
    """The first of ``repeats`` renders (denoised when the method says so), its image, and per
    repeat (total, render, denoise) seconds."""
    times, r, img = [], None, None
    for _ in range(spec["repeats"]):
        rr = render(nf, scene, what, m["integrator"], spp, spec["seed"], spec["threads"], params)
        t_render = float(rr.stats["phases"]["total"])
        out, t_denoise = (oidn_denoise(pyoidn, rr.image, rr.aovs) if m["denoise"] else (None, 0.0))
        times.append((t_render + t_denoise, t_render, t_denoise))
        if r is None:
            r, img = rr, (out if out is not None else np.asarray(rr.image, dtype=np.float32))
    return r, img, times


def _run_setting(nf, spec, s, scene, camera, m, value, ref_img, img_dir, out_dir, flip_mode, log, key,
                 pyoidn=None, gather_refs: Optional[SceneGatherReferences] = None):
    """Renders one method at one sweep value; returns (run dict, its report image named ``key``)."""
    spp, params, setting, label = _settings(m, value)
    what = f"scene {s['name']}, {label}"
    r, img, times = _render_timed(nf, spec, scene, what, m, spp, params, pyoidn)
    fastest = min(times)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        met = compare.evaluate(img, ref_img, flip_mode=flip_mode, maps=True, name=what)
    for wmsg in caught:
        log(f"warning: {wmsg.message}")
    base = f"{slug(m['name'])}-{slug(setting)}"
    img_path = os.path.join(img_dir, base + ".exr")
    noisy_path = None
    if m["denoise"]:
        noisy_path = os.path.join(img_dir, base + ".noisy.exr")
        r.write(noisy_path)
        nf.write_image(img_path, img)
    else:
        r.write(img_path)
    rec_note, rec = records_of_render(r, camera)
    rec_path = None
    if rec is not None:
        rec_path = os.path.join(img_dir, base + ".records.npy")
        np.save(rec_path, rec)
    stats = finite_stats({k: v for k, v in r.stats.items() if k in ("spp", "settings", "phases", "counters")})
    run = {"scene": s["name"], "method": m["name"], "integrator": m["integrator"],
           "knob": m["knob"], "value": value, "setting": setting, "label": label,
           "spp": stats.get("spp", spp), "seed": spec["seed"], "params": params,
           "settings": stats.get("settings"), "time": fastest[0], "times": [t[0] for t in times],
           "render_time": fastest[1], "denoise_time": fastest[2] if m["denoise"] else None,
           "denoise": denoise_description(m["denoise"]) if m["denoise"] else None,
           "noisy_image": os.path.relpath(noisy_path, out_dir) if noisy_path else None,
           "phases": stats.get("phases", {}), "counters": stats.get("counters", {}),
           "metrics": met.as_dict(), "image": os.path.relpath(img_path, out_dir),
           "aovs": sorted(r.aovs), "records": os.path.relpath(rec_path, out_dir) if rec_path else None,
           "records_note": rec_note, "gather_reference": None, "metrics_vs_gather": None}
    if gather_refs is not None and gather_refs.applies_to(m["name"]):
        g_img, g_entry = gather_refs.for_run(run["settings"], run["spp"], label)
        run["gather_reference"] = g_entry["key"]
        run["metrics_vs_gather"] = metrics_pair(img, g_img, flip_mode)
    log(f"[{s['name']}] {label}: {run['time']:.3g} s"
        + (f" ({run['render_time']:.3g} s render + {run['denoise_time']:.3g} s denoise)" if m["denoise"] else "")
        + ", " + ", ".join(f"{compare.METRIC_LABELS[k]} {compare.format_value(k, met.as_dict()[k])}"
                           for k in compare.METRICS)
        + (f"; vs gather: relMSE {compare.format_value('relmse', run['metrics_vs_gather']['relmse'])}, FLIP "
           f"{compare.format_value('flip', run['metrics_vs_gather']['flip'])}" if run["metrics_vs_gather"] else ""))
    return run, bench_report_image(key, run, img, met, rec)


def _bench_scene(nf, spec, s, cache, refresh_reference, out_dir, flip_mode, results, log, pyoidn=None):
    """Runs one scene (appending its entry to results as it goes); returns its report scene."""
    scene, camera = load_scene(nf, s)
    w, h = scene.resolution
    img_dir = os.path.join(out_dir, "images", slug(s["name"]))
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
    gather_refs = None
    if spec.get("gather_reference"):
        gather_refs = SceneGatherReferences(nf, spec, s, scene, ref_img, cache, refresh_reference, img_dir, out_dir,
                                            flip_mode, log)
        sres["gather_references"] = gather_refs.entries
    images = []
    for m in spec["methods"]:
        for value in m["values"]:
            run, image = _run_setting(nf, spec, s, scene, camera, m, value, ref_img, img_dir, out_dir, flip_mode, log,
                                      key=f"{slug(m['name'])}-{len(images)}", pyoidn=pyoidn,
                                      gather_refs=gather_refs)
            sres["runs"].append(run)
            images.append(image)
    sres["summary"] = summarize(sres["runs"], [m["name"] for m in spec["methods"]], spec["metric"],
                                spec["baseline"], spec["target_errors"], spec["target_times"])
    noise = ref_info.get("noise")
    sres["reference_noise"] = reference_noise_check(sres["runs"], noise["reference_relmse"]) if noise else None
    if sres["reference_noise"] and sres["reference_noise"]["warning"]:
        log(f"[{s['name']}] warning: {sres['reference_noise']['warning']}")
    return bench_report_scene(sres, ref_img, images)


def run_bench(spec_path: str, output: Optional[str] = None, cache_dir: Optional[str] = None,
              refresh_reference: bool = False, make_report: bool = True,
              log: Callable[[str], None] = stderr_log) -> Dict[str, Any]:
    """Runs a spec; writes <output>/results.json, images/ and report.html; returns the results."""
    spec = normalize_spec(load_spec(spec_path), spec_path)
    nf = compiled_nearfar()
    pyoidn = None
    if any(m["denoise"] for m in spec["methods"]):
        pyoidn = load_pyoidn()  # fails before any render when pyoidn is missing
        warm_up(pyoidn)
    out_dir = os.path.abspath(output) if output else spec["output"]
    cache = cache_dir or spec["cache"] or default_cache_dir()
    os.makedirs(out_dir, exist_ok=True)
    flip_mode = None if spec["flip"] == "none" else spec["flip"]
    results: Dict[str, Any] = {
        "format": RESULTS_FORMAT, "name": spec["name"], "spec": os.path.abspath(spec_path),
        "created": time.strftime("%Y-%m-%dT%H:%M:%S%z"), "nearfar_version": getattr(nf, "__version__", None),
        "host": {"cpus": os.cpu_count(), "threads": spec["threads"]},
        "settings": {k: spec[k] for k in ("seed", "threads", "repeats", "metric", "baseline", "flip",
                                          "target_errors", "target_times", "reference", "gather_reference")},
        "definitions": {"relmse_eps": compare.RELMSE_EPS,
                        "time": "stats.phases.total (prepare + image) + denoise_time for denoised methods, seconds",
                        "ssim": "display-encoded luminance, 11x11 Gaussian sigma 1.5",
                        "flip": "mean FLIP by flip-evaluator" if flip_mode else "not computed",
                        "reference_relmse": "the reference's own noise in every relMSE, from an independent "
                                            "render at reference.noise_spp (docs/bench.md)"},
        "scenes": [], "interrupted": False,
    }
    report_scenes: List[report.ReportScene] = []
    results_path = os.path.join(out_dir, "results.json")
    try:
        for s in spec["scenes"]:
            report_scenes.append(_bench_scene(nf, spec, s, cache, refresh_reference, out_dir, flip_mode, results, log,
                                              pyoidn))
    except KeyboardInterrupt:
        results["interrupted"] = True
        write_json(results_path, results)
        log(f"interrupted; partial results in {results_path}")
        raise
    write_json(results_path, results)
    results["results_path"] = results_path
    if make_report:
        path = os.path.join(out_dir, "report.html")
        report.write_report(path, report_scenes, title=f"nearfar bench: {spec['name']}",
                            meta={"spec": os.path.basename(spec_path), "created": results["created"],
                                  "cpus": os.cpu_count()}, flip_mode=flip_mode)
        results["report_path"] = path
    return results
