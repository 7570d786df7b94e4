#!/usr/bin/env python3
"""The paper's claim, measured (issue 7): on scenes with high surface detail lit mostly indirectly,
against a converged `path` reference, the time, relative MSE and mean FLIP of

  - radiance_cache at its defaults,
  - irradiance_cache over a sweep of `accuracy` (its time at the radiance cache's error is
    interpolated in log-log between the two sweep points that bracket it: the equal-error time),
  - gather (brute force, same GI solution),

all at the same spp and seed, in one run on one machine. Prints a table per scene and writes
results.json (every phase time and counter) plus the images.

  PYTHONPATH=build/python .venv/bin/python bench/paper_claim.py \
      [--scenes default,displaced,breakfast] [--resolution 640x480] [--spp 2] \
      [--ref-spp 1024] [--out bench/results/paper_claim] [--refs-only]

Scenes: `default` (data/default: sunlit room, Stanford bunny), `displaced` (the same room with a
720k-triangle displaced floor, bench/scenes/make_displaced.py), `breakfast` (Bitterli's Breakfast
Room from ../shared, converted from pbrt-v4). References are rendered with `path` when missing and
cached under OUT/refs (that is the slow part: minutes to hours on 2 cores).
"""
from __future__ import annotations

import argparse
import json
import math
import pathlib
import subprocess
import sys
import time

import numpy as np

import nearfar
from nearfar import compare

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
    text = path.read_text()
    # convert writes its warnings as // comments at the top; the JSON reader accepts them, json does not.
    lines = [l for l in text.splitlines() if not l.lstrip().startswith("//")]
    d = json.loads("\n".join(lines))
    d["camera"]["resolution"] = [width, height]
    return nearfar.load_dict(d, base_dir=str(path.parent))


def render(scene, integrator: str, spp: int, seed: int, **params):
    r = nearfar.render(scene, integrator=integrator, spp=spp, seed=seed, aovs=False, **params)
    return r.image, r.stats


def metrics(image: np.ndarray, reference: np.ndarray) -> dict:
    return {"relmse": compare.relative_mse(image, reference), "flip": compare.mean_flip(image, reference, "hdr")}


def equal_error_time(sweep: list, target: float):
    """Time at which the sweep reaches `target` relMSE, interpolated in log-log; None if outside."""
    pts = sorted((p["relmse"], p["seconds"]) for p in sweep)
    for (e0, t0), (e1, t1) in zip(pts, pts[1:]):
        if e0 <= target <= e1 and e0 > 0 and e1 > e0:
            f = (math.log(target) - math.log(e0)) / (math.log(e1) - math.log(e0))
            return math.exp(math.log(t0) + f * (math.log(t1) - math.log(t0)))
    return None


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenes", default="default,displaced,breakfast")
    ap.add_argument("--resolution", default="640x480")
    ap.add_argument("--spp", type=int, default=2)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--ref-spp", type=int, default=1024)
    ap.add_argument("--accuracies", default="0.4,0.25,0.15,0.1")
    ap.add_argument("--gather-rays", type=int, default=256)
    ap.add_argument("--out", default=str(ROOT / "bench/results/paper_claim"))
    ap.add_argument("--refs-only", action="store_true", help="render the missing references and stop")
    args = ap.parse_args()
    width, height = (int(v) for v in args.resolution.lower().split("x"))
    out = pathlib.Path(args.out)
    (out / "refs").mkdir(parents=True, exist_ok=True)
    results = {"resolution": [width, height], "spp": args.spp, "seed": args.seed, "scenes": {}}

    for name in args.scenes.split(","):
        path = scene_file(name, out)
        scene = load_at(path, width, height)
        ref_path = out / "refs" / f"{name}_{width}x{height}_path{args.ref_spp}.exr"
        if ref_path.exists():
            reference = nearfar.read_image(str(ref_path))
        else:
            print(f"[{name}] rendering the path reference at {args.ref_spp} spp ...", flush=True)
            reference, ref_stats = render(scene, "path", args.ref_spp, 100000 + args.seed)
            nearfar.write_image(str(ref_path), reference)
            (ref_path.with_suffix(".json")).write_text(json.dumps(ref_stats, indent=1))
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
            slug = label.replace(" ", "_").replace("=", "")
            nearfar.write_image(str(out / f"{name}_{slug}.exr"), image)
            print(f"[{name}] {label:28s} {row['seconds']:9.2f} s  relMSE {m['relmse']:.5f}  FLIP {m['flip']:.4f}", flush=True)
            rows.append(row)
            return row

        rc = run("radiance_cache", "radiance_cache")
        sweep = [run(f"irradiance_cache a={a}", "irradiance_cache", accuracy=float(a)) for a in args.accuracies.split(",")]
        gather = run(f"gather rays={args.gather_rays}", "gather", rays=args.gather_rays)
        t_ic = equal_error_time(sweep, rc["relmse"])
        summary = {
            "radiance_cache_seconds": rc["seconds"],
            "radiance_cache_relmse": rc["relmse"],
            "radiance_cache_flip": rc["flip"],
            "irradiance_cache_seconds_at_equal_error": t_ic,
            "speedup_vs_irradiance_cache_at_equal_error": (t_ic / rc["seconds"]) if t_ic else None,
            "speedup_vs_gather": gather["seconds"] / rc["seconds"],
            "note": None if t_ic else "the radiance cache's error lies outside the irradiance cache sweep",
        }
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
