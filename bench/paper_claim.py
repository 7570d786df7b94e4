#!/usr/bin/env python3
"""The paper's claim, measured (issue 7): on scenes with high surface detail lit mostly indirectly,
against a converged `path` reference, the time, relative MSE and mean FLIP of

  - radiance_cache at its defaults,
  - irradiance_cache over a sweep of `accuracy`, once per `--ic-rays` value (gather rays per
    record); its time at the radiance cache's error is interpolated in log-log between the two
    points of one sweep that bracket it, the fastest over the sweeps (the equal-error time), and
    the fastest setting at or below that error is reported too,
  - gather (brute force, same GI solution),

all at the same spp and seed, in one run on one machine. Prints a table per scene and writes
results.json (every phase time and counter) plus the images.

  PYTHONPATH=build/python .venv/bin/python bench/paper_claim.py \
      [--scenes default,displaced,breakfast] [--resolution 640x480] [--spp 2] \
      [--ref-spp 1024] [--out bench/results/paper_claim] [--refs-only]
  PYTHONPATH=build/python .venv/bin/python bench/paper_claim.py \
      --rescore OUT/results.json --ref-spp 4096   # the saved images against a better reference

Scenes: `default` (data/default: sunlit room, Stanford bunny), `displaced` (the same room with a
720k-triangle displaced floor, bench/scenes/make_displaced.py), `breakfast` (Bitterli's Breakfast
Room from ../shared, converted from pbrt-v4). References are rendered with `path` when missing and
cached under OUT/refs (that is the slow part: minutes to hours on 2 cores).
"""
from __future__ import annotations

import argparse
import json
import pathlib
import subprocess
import sys
import time

import numpy as np

import nearfar
from nearfar import compare, jsonc
from nearfar.bench import analysis

ROOT = pathlib.Path(__file__).resolve().parents[1]


def scene_file(name: str, out: pathlib.Path) -> pathlib.Path:
    if name == "default":
        return ROOT / "data/default/scene.json"
    if name == "displaced":
        path = out / "scenes/displaced.json"
        if not path.exists():
            subprocess.run([sys.executable, str(ROOT / "bench/scenes/make_displaced.py"), str(path.parent)], check=True)
        return path
    if name == "breakfast":
        path = out / "scenes/breakfast/breakfast.json"
        if not path.exists():
            path.parent.mkdir(parents=True, exist_ok=True)
            src = ROOT.parent / "shared/scenes/breakfast-room/scene-v4.pbrt"
            subprocess.run([str(ROOT / "build/apps/nearfar"), "convert", str(src), str(path)], check=True)
        return path
    raise SystemExit(f"unknown scene '{name}'; expected default, displaced or breakfast")


def load_at(path: pathlib.Path, width: int, height: int):
    d = jsonc.load(path)  # convert writes its warnings as // comments, which json rejects
    d["camera"]["resolution"] = [width, height]
    return nearfar.load_dict(d, base_dir=str(path.parent))


def render(scene, integrator: str, spp: int, seed: int, **params):
    r = nearfar.render(scene, integrator=integrator, spp=spp, seed=seed, aovs=False, **params)
    return r.image, r.stats


def metrics(image: np.ndarray, reference: np.ndarray) -> dict:
    return {"relmse": compare.relative_mse(image, reference), "flip": compare.mean_flip(image, reference, "hdr")}


def equal_error_time(sweep: list, target: float):
    """Time at which the sweep reaches `target` relMSE, interpolated in log-log along increasing
    time (the bench's time_to_error); None where the target is outside the sweep."""
    t, qualifier = analysis.time_to_error([(p["seconds"], p["relmse"]) for p in sweep], target)
    return None if qualifier else t


def path_reference(name: str, scene, out: pathlib.Path, width: int, height: int, spp: int, seed: int):
    """The path reference OUT/refs/<name>_<W>x<H>_path<spp>.exr, rendered (seed 100000 + seed) and
    cached there when missing. `scene` is the loaded scene or a function that loads it."""
    ref_path = out / "refs" / f"{name}_{width}x{height}_path{spp}.exr"
    if ref_path.exists():
        return ref_path, nearfar.read_image(str(ref_path))
    print(f"[{name}] rendering the path reference at {spp} spp ...", flush=True)
    reference, stats = render(scene() if callable(scene) else scene, "path", spp, 100000 + seed)
    nearfar.write_image(str(ref_path), reference)
    ref_path.with_suffix(".json").write_text(json.dumps(stats, indent=1))
    return ref_path, reference


def summarize(rc: dict, sweeps: list, gather: dict) -> dict:
    """The radiance cache against the irradiance-cache sweeps (one per rays count) and gather."""
    sweep = [p for sw in sweeps for p in sw]
    times = [t for t in (equal_error_time(sw, rc["relmse"]) for sw in sweeps) if t is not None]
    t_ic = min(times) if times else None
    at_or_below = [p for p in sweep if p["relmse"] <= rc["relmse"]]
    fastest = min(at_or_below, key=lambda p: p["seconds"]) if at_or_below else None
    return {
        "radiance_cache_seconds": rc["seconds"],
        "radiance_cache_relmse": rc["relmse"],
        "radiance_cache_flip": rc["flip"],
        "irradiance_cache_seconds_at_equal_error": t_ic,
        "speedup_vs_irradiance_cache_at_equal_error": (t_ic / rc["seconds"]) if t_ic else None,
        "speedup_vs_gather": gather["seconds"] / rc["seconds"],
        "note": None if t_ic else "the radiance cache's error lies outside the irradiance cache sweep",
        "irradiance_cache_best_relmse": min(p["relmse"] for p in sweep),
        "irradiance_cache_fastest_at_or_below": (
            {"method": fastest["method"], "seconds": fastest["seconds"], "relmse": fastest["relmse"],
             "speedup": fastest["seconds"] / rc["seconds"]} if fastest else None),
    }


def rescore(results_path: pathlib.Path, ref_spp: int, seed: int) -> int:
    """Scores the images a run saved (its results.json rows) against a path reference at ref_spp,
    rendered into the run's refs/ when missing; writes rescored_<scene>_path<ref_spp>.json."""
    results = json.loads(results_path.read_text())
    out = results_path.parent
    width, height = results["resolution"]
    for name, entry in results["scenes"].items():
        ref_path, reference = path_reference(name, lambda: load_at(pathlib.Path(entry["file"]), width, height),
                                             out, width, height, ref_spp, seed)
        old = nearfar.read_image(entry["reference"])
        rescored = {"reference": str(ref_path), "old_reference": entry["reference"],
                    "old_vs_new_reference_relmse": compare.relative_mse(old, reference), "rows": []}
        print(f"[{name}] relMSE(old reference, new reference) = {rescored['old_vs_new_reference_relmse']:.5f}")
        for r in entry["rows"]:
            image = nearfar.read_image(str(out / f"{name}_{image_slug(r['method'])}.exr"))
            row = {"method": r["method"], "seconds": r["seconds"], **metrics(image, reference)}
            rescored["rows"].append(row)
            print(f"[{name}] {row['method']:28s} {row['seconds']:9.2f} s  relMSE {row['relmse']:.5f}  "
                  f"FLIP {row['flip']:.4f}", flush=True)
        rows = rescored["rows"]
        by_rays: dict = {}
        for row, r in zip(rows, entry["rows"]):
            if r["integrator"] == "irradiance_cache":
                by_rays.setdefault(r["params"].get("rays"), []).append(row)
        integrators = [r["integrator"] for r in entry["rows"]]
        rescored["summary"] = summarize(rows[integrators.index("radiance_cache")], list(by_rays.values()),
                                        rows[integrators.index("gather")])
        print(f"[{name}] summary: {json.dumps(rescored['summary'])}", flush=True)
        (out / f"rescored_{name}_path{ref_spp}.json").write_text(json.dumps(rescored, indent=1))
    return 0


def image_slug(label: str) -> str:
    return label.replace(" ", "_").replace("=", "")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenes", default="default,displaced,breakfast")
    ap.add_argument("--resolution", default="640x480")
    ap.add_argument("--spp", type=int, default=2)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--ref-spp", type=int, default=1024)
    ap.add_argument("--accuracies", default="0.4,0.25,0.15,0.1")
    ap.add_argument("--ic-rays", default="512", help="irradiance-cache rays per record, one sweep each")
    ap.add_argument("--gather-rays", type=int, default=256)
    ap.add_argument("--out", default=str(ROOT / "bench/results/paper_claim"))
    ap.add_argument("--refs-only", action="store_true", help="render the missing references and stop")
    ap.add_argument("--floor-spp", type=int, default=64,
                    help="spp of an independent path image that estimates the reference's own noise (0: skip)")
    ap.add_argument("--rescore", metavar="RESULTS_JSON",
                    help="score a finished run's saved images against a path reference at --ref-spp")
    args = ap.parse_args()
    if args.rescore:
        return rescore(pathlib.Path(args.rescore), args.ref_spp, args.seed)
    width, height = (int(v) for v in args.resolution.lower().split("x"))
    out = pathlib.Path(args.out)
    (out / "refs").mkdir(parents=True, exist_ok=True)
    results = {"resolution": [width, height], "spp": args.spp, "seed": args.seed, "scenes": {}}

    for name in args.scenes.split(","):
        path = scene_file(name, out)
        scene = load_at(path, width, height)
        ref_path, reference = path_reference(name, scene, out, width, height, args.ref_spp, args.seed)
        if args.refs_only:
            continue
        rows = []

        def run(label, integrator, **params):
            t0 = time.perf_counter()
            image, stats = render(scene, integrator, args.spp, args.seed, **params)
            wall = time.perf_counter() - t0
            m = metrics(image, reference)
            row = {"method": label, "integrator": integrator, "params": params, "seconds": stats["phases"]["total"],
                   "wall_seconds": wall, "phases": stats["phases"], "counters": stats["counters"], **m}
            nearfar.write_image(str(out / f"{name}_{image_slug(label)}.exr"), image)
            print(f"[{name}] {label:28s} {row['seconds']:9.2f} s  relMSE {m['relmse']:.5f}  FLIP {m['flip']:.4f}", flush=True)
            rows.append(row)
            return row

        floor = None
        if args.floor_spp > 0:
            img, st = render(scene, "path", args.floor_spp, 200000 + args.seed)
            e = compare.relative_mse(img, reference)
            floor = {"path_spp": args.floor_spp, "path_seconds": st["phases"]["total"], "path_relmse": e,
                     "path_flip": compare.mean_flip(img, reference, "hdr"),
                     "reference_relmse": analysis.reference_relmse(e, args.floor_spp, args.ref_spp)}
            print(f"[{name}] path {args.floor_spp} spp: {floor['path_seconds']:.2f} s relMSE {e:.5f} FLIP "
                  f"{floor['path_flip']:.4f}; the reference's own noise adds ~{floor['reference_relmse']:.5f} "
                  f"to every relMSE", flush=True)
        rc = run("radiance_cache", "radiance_cache")
        sweeps = []
        for ic_rays in (int(v) for v in args.ic_rays.split(",")):
            suffix = "" if ic_rays == 512 else f" rays={ic_rays}"
            sweeps.append([run(f"irradiance_cache a={a}{suffix}", "irradiance_cache", accuracy=float(a), rays=ic_rays)
                           for a in args.accuracies.split(",")])
        gather = run(f"gather rays={args.gather_rays}", "gather", rays=args.gather_rays)
        summary = summarize(rc, sweeps, gather)
        summary["reference_noise"] = floor
        results["scenes"][name] = {"file": str(path), "reference": str(ref_path), "rows": rows, "summary": summary}
        print(f"[{name}] summary: {json.dumps(summary)}", flush=True)
        (out / "results.json").write_text(json.dumps(results, indent=1))

    print("\nscene        method                        time (s)    relMSE     FLIP")
    for name, s in results["scenes"].items():
        for r in s["rows"]:
            print(f"{name:12s} {r['method']:28s} {r['seconds']:9.2f} {r['relmse']:9.5f} {r['flip']:8.4f}")
    print(f"results: {out / 'results.json'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
