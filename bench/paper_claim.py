#!/usr/bin/env python3
"""The paper's claim, measured (issues 7 and 14): on scenes with high surface detail lit mostly
indirectly, against a converged `path` reference, the time, relative MSE and mean FLIP of

  - radiance_cache at its defaults,
  - irradiance_cache over a sweep of `accuracy`, once per `--ic-rays` value (gather rays per
    record); its time at the radiance cache's error is interpolated in log-log between the two
    points of one sweep that bracket it, the fastest over the sweeps (the equal-error time), and
    the fastest setting at or below that error is reported too,
  - gather (brute force, same GI solution),
  - path+oidn: `path` at each `--oidn-spp` count, denoised by Intel Open Image Denoise (the RT
    filter in HDR mode with the albedo and normal AOVs; nearfar/bench/denoise.py); its time is
    the render's plus the denoise's, both reported. Its time at the radiance cache's mean FLIP
    is interpolated in log-log over the spp list (nearfar.bench.analysis.time_to_error): the
    "x times faster than path+oidn at equal mean FLIP" figure,

all at the same spp and seed, in one run on one machine. Each cache is also measured against a
brute-force gather of `--gather-ref-rays` rays from its own GI solution (same photon-map, direct
and environment settings, spp and seed; nearfar/bench/gather_references.py): its own error,
without the GI solution's bias; that gather's error against the path reference is the floor the
caches approach. Prints a table per scene and writes results.json (every phase time and counter)
plus the images.

  PYTHONPATH=build/python .venv/bin/python bench/paper_claim.py \
      [--scenes default,displaced,breakfast] [--resolution 640x480] [--spp 2] \
      [--ref-spp 1024] [--oidn-spp 16,64,256] [--gather-ref-rays 1024] \
      [--out bench/results/paper_claim] [--refs-only]
  PYTHONPATH=build/python .venv/bin/python bench/paper_claim.py \
      --rescore OUT/results.json --ref-spp 4096   # the saved images against a better reference

Scenes (bench/paper_scenes.py): default, displaced, breakfast (the default list), sponza,
dragon_room, displaced_3m, displaced_10m. References (path, and the gather references) are
rendered when missing and cached under OUT/refs (the path references are the slow part: minutes
to hours on 2 cores). path+oidn needs `pip install pyoidn` (requirements-dev.txt); without it
the script stops at once with exit code 2 (`--oidn-spp ""` skips path+oidn).
"""
from __future__ import annotations

import argparse
import hashlib
import json
import pathlib
import sys
import time

import numpy as np

import nearfar
from nearfar import compare
from nearfar.bench import CACHE_INTEGRATORS, MissingDependency, OIDN_OPTIONS, analysis, gather_params, load_pyoidn
from nearfar.bench.denoise import oidn_denoise, warm_up
from paper_scenes import NAMES, ROOT, load_at, scene_file


def render(scene, integrator: str, spp: int, seed: int, aovs: bool = False, **params):
    return nearfar.render(scene, integrator=integrator, spp=spp, seed=seed, aovs=aovs, **params)


def metrics(image: np.ndarray, reference: np.ndarray) -> dict:
    return {"relmse": compare.relative_mse(image, reference), "flip": compare.mean_flip(image, reference, "hdr")}


def equal_error_time(sweep: list, target: float, key: str = "relmse"):
    """Time at which the sweep reaches `target` error (`key`: relmse or flip), interpolated in
    log-log along increasing time (the bench's time_to_error); None where the target is outside
    the sweep."""
    t, qualifier = analysis.time_to_error([(p["seconds"], p[key]) for p in sweep], target)
    return None if qualifier else t


def path_reference(name: str, scene, out: pathlib.Path, width: int, height: int, spp: int, seed: int):
    """The path reference OUT/refs/<name>_<W>x<H>_path<spp>.exr, rendered (seed 100000 + seed) and
    cached there when missing. `scene` is the loaded scene or a function that loads it."""
    ref_path = out / "refs" / f"{name}_{width}x{height}_path{spp}.exr"
    if ref_path.exists():
        return ref_path, nearfar.read_image(str(ref_path))
    print(f"[{name}] rendering the path reference at {spp} spp ...", flush=True)
    r = render(scene() if callable(scene) else scene, "path", spp, 100000 + seed)
    nearfar.write_image(str(ref_path), r.image)
    ref_path.with_suffix(".json").write_text(json.dumps(r.stats, indent=1))
    return ref_path, r.image


def gather_reference(name: str, scene, out: pathlib.Path, width: int, height: int, spp: int, seed: int,
                     params: dict):
    """The gather reference OUT/refs/<name>_<W>x<H>_gather<rays>_spp<spp>_seed<seed>_<hash>.exr
    (hash: of the gather parameters), rendered at the caches' spp and seed and cached when missing.
    Returns (path, image, seconds)."""
    digest = hashlib.sha256(json.dumps(params, sort_keys=True).encode()).hexdigest()[:8]
    path = out / "refs" / f"{name}_{width}x{height}_gather{params['rays']}_spp{spp}_seed{seed}_{digest}.exr"
    meta = path.with_suffix(".json")
    if path.exists() and meta.exists():
        return path, nearfar.read_image(str(path)), json.loads(meta.read_text())["seconds"]
    print(f"[{name}] rendering the gather reference: {params['rays']} rays, {spp} spp, "
          f"environment={params.get('environment')} ...", flush=True)
    r = render(scene() if callable(scene) else scene, "gather", spp, seed, **params)
    nearfar.write_image(str(path), r.image)
    meta.write_text(json.dumps({"params": params, "spp": spp, "seed": seed, "seconds": r.stats["phases"]["total"],
                                "stats": r.stats}, indent=1))
    return path, r.image, r.stats["phases"]["total"]


def path_oidn_at_flip(oidn_rows: list, flip: float) -> dict:
    """path+oidn's time at mean FLIP `flip`, log-log over its spp list, with the qualifier of
    analysis.time_to_error ("" interpolated, "≤" its fewest spp already reach it, ">" its most
    spp do not)."""
    t, qualifier = analysis.time_to_error([(r["seconds"], r["flip"]) for r in oidn_rows], flip)
    return {"seconds": t, "qualifier": qualifier}


def summarize(rc: dict, sweeps: list, gather: dict, oidn_rows: list, gather_ref: dict | None) -> dict:
    """The radiance cache against the irradiance-cache sweeps (one per rays count), gather and
    path+oidn; with its own error against the gather reference when there is one."""
    sweep = [p for sw in sweeps for p in sw]
    times = [t for t in (equal_error_time(sw, rc["relmse"]) for sw in sweeps) if t is not None]
    t_ic = min(times) if times else None
    at_or_below = [p for p in sweep if p["relmse"] <= rc["relmse"]]
    fastest = min(at_or_below, key=lambda p: p["seconds"]) if at_or_below else None
    summary = {
        "radiance_cache_seconds": rc["seconds"],
        "radiance_cache_relmse": rc["relmse"],
        "radiance_cache_flip": rc["flip"],
        "irradiance_cache_seconds_at_equal_error": t_ic,
        "speedup_vs_irradiance_cache_at_equal_error": (t_ic / rc["seconds"]) if t_ic else None,
        "speedup_vs_gather": gather["seconds"] / rc["seconds"],
        "note": None if t_ic else "the radiance cache's error lies outside the irradiance cache sweep",
        "irradiance_cache_best_relmse": min(p["relmse"] for p in sweep) if sweep else None,
        "irradiance_cache_fastest_at_or_below": (
            {"method": fastest["method"], "seconds": fastest["seconds"], "relmse": fastest["relmse"],
             "speedup": fastest["seconds"] / rc["seconds"]} if fastest else None),
    }
    if oidn_rows:
        at = path_oidn_at_flip(oidn_rows, rc["flip"])
        summary["path_oidn_seconds_at_equal_flip"] = at["seconds"]
        summary["path_oidn_qualifier"] = at["qualifier"]
        # With a qualifier the time is a bound (the nearest run's), and so is the speed-up.
        summary["speedup_vs_path_oidn_at_equal_flip"] = at["seconds"] / rc["seconds"] if at["seconds"] else None
        summary["path_oidn_note"] = {"": None, "≤": "path+oidn's fewest spp already reach the radiance cache's FLIP "
                                     "(the speed-up is an upper bound)",
                                     ">": "path+oidn's most spp do not reach the radiance cache's FLIP (the "
                                     "speed-up is a lower bound)"}[at["qualifier"]]
    if gather_ref:
        summary["gather_reference"] = gather_ref
        summary["radiance_cache_relmse_vs_gather"] = rc.get("relmse_vs_gather")
        summary["radiance_cache_flip_vs_gather"] = rc.get("flip_vs_gather")
        # the target: the radiance cache's FLIP within 10% of the gather's (both against path)
        summary["radiance_cache_flip_over_gather_reference_flip"] = rc["flip"] / gather_ref["flip"]
    return summary


def split_rows(rows: list, integrators: list):
    """(radiance_cache row, irradiance-cache sweeps by rays, gather row, path+oidn rows)."""
    by_rays: dict = {}
    for row, integrator in zip(rows, integrators):
        if integrator == "irradiance_cache":
            by_rays.setdefault(row["params"].get("rays"), []).append(row)
    oidn = [row for row, integrator in zip(rows, integrators) if integrator == "path+oidn"]
    return (rows[integrators.index("radiance_cache")], list(by_rays.values()), rows[integrators.index("gather")], oidn)


def rescore(results_path: pathlib.Path, ref_spp: int, seed: int) -> int:
    """Scores the images a run saved (its results.json rows) against a path reference at ref_spp,
    rendered into the run's refs/ when missing; writes rescored_<scene>_path<ref_spp>.json. The
    errors against the gather reference do not depend on the path reference and are kept."""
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
            row = {"method": r["method"], "seconds": r["seconds"], "params": r["params"], **metrics(image, reference),
                   **{k: r[k] for k in ("relmse_vs_gather", "flip_vs_gather") if k in r}}
            rescored["rows"].append(row)
            print(f"[{name}] {row['method']:28s} {row['seconds']:9.2f} s  relMSE {row['relmse']:.5f}  "
                  f"FLIP {row['flip']:.4f}", flush=True)
        gather_ref = entry["summary"].get("gather_reference")
        if gather_ref:
            gather_ref = dict(gather_ref, **metrics(nearfar.read_image(gather_ref["image"]), reference))
        rescored["summary"] = summarize(*split_rows(rescored["rows"], [r["integrator"] for r in entry["rows"]]),
                                        gather_ref)
        print(f"[{name}] summary: {json.dumps(rescored['summary'])}", flush=True)
        (out / f"rescored_{name}_path{ref_spp}.json").write_text(json.dumps(rescored, indent=1))
    return 0


def image_slug(label: str) -> str:
    return label.replace(" ", "_").replace("=", "").replace("+", "_")


def spp_list(text: str) -> list:
    return [int(v) for v in text.split(",") if v.strip() and int(v) > 0]


def parse_args():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenes", default="default,displaced,breakfast", help=f"comma-separated: {', '.join(NAMES)}")
    ap.add_argument("--resolution", default="640x480")
    ap.add_argument("--spp", type=int, default=2)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--ref-spp", type=int, default=1024)
    ap.add_argument("--accuracies", default="0.4,0.25,0.15,0.1")
    ap.add_argument("--ic-rays", default="512", help="irradiance-cache rays per record, one sweep each")
    ap.add_argument("--gather-rays", type=int, default=256)
    ap.add_argument("--oidn-spp", default="16,64,256",
                    help="spp of the path+oidn runs, comma-separated (empty: no path+oidn); needs pyoidn")
    ap.add_argument("--gather-ref-rays", type=int, default=1024,
                    help="rays of the gather reference each cache is measured against (0: skip)")
    ap.add_argument("--out", default=str(ROOT / "bench/results/paper_claim"))
    ap.add_argument("--nearfar-cli", default=str(ROOT / "build/apps/nearfar"),
                    help="the nearfar command line, to convert the Breakfast Room")
    ap.add_argument("--refs-only", action="store_true", help="render the missing references and stop")
    ap.add_argument("--floor-spp", type=int, default=64,
                    help="spp of an independent path image that estimates the reference's own noise (0: skip)")
    ap.add_argument("--rescore", metavar="RESULTS_JSON",
                    help="score a finished run's saved images against a path reference at --ref-spp")
    return ap.parse_args()


def main() -> int:
    args = parse_args()
    if args.rescore:
        return rescore(pathlib.Path(args.rescore), args.ref_spp, args.seed)
    oidn_spp = spp_list(args.oidn_spp)
    pyoidn = None
    if oidn_spp and not args.refs_only:
        try:
            pyoidn = load_pyoidn()
        except MissingDependency as e:
            print(f"error: {e}", file=sys.stderr)
            return 2
        warm_up(pyoidn)  # OIDN's device, once per process, outside every timing
    width, height = (int(v) for v in args.resolution.lower().split("x"))
    out = pathlib.Path(args.out)
    (out / "refs").mkdir(parents=True, exist_ok=True)
    results = {"resolution": [width, height], "spp": args.spp, "seed": args.seed, "oidn_spp": oidn_spp,
               "oidn": OIDN_OPTIONS if oidn_spp else None, "gather_ref_rays": args.gather_ref_rays, "scenes": {}}

    for name in args.scenes.split(","):
        path = scene_file(name, out, pathlib.Path(args.nearfar_cli))
        scene = load_at(path, width, height)
        ref_path, reference = path_reference(name, scene, out, width, height, args.ref_spp, args.seed)
        gather_refs: dict = {}  # gather parameters (JSON) -> (path, image, seconds)

        def gather_ref_for(settings: dict):
            params = gather_params(settings, args.gather_ref_rays)
            key = json.dumps(params, sort_keys=True)
            if key not in gather_refs:
                gather_refs[key] = gather_reference(name, scene, out, width, height, args.spp, args.seed, params)
            return gather_refs[key]

        if args.refs_only:
            if args.gather_ref_rays > 0:  # the radiance cache's settings, from a one-pixel render
                gather_ref_for(render(scene, "radiance_cache", 1, args.seed, crop=(0, 0, 1, 1)).stats["settings"])
            continue
        rows = []

        def run(label, integrator, spp=args.spp, **params):
            t0 = time.perf_counter()
            denoised = integrator == "path+oidn"
            r = render(scene, "path" if denoised else integrator, spp, args.seed, aovs=denoised, **params)
            image, stats = r.image, r.stats
            wall = time.perf_counter() - t0
            seconds = stats["phases"]["total"]
            row = {"method": label, "integrator": integrator, "params": dict(params, spp=spp) if denoised else params}
            if denoised:
                image, t_denoise = oidn_denoise(pyoidn, image, r.aovs)
                row.update(render_seconds=seconds, denoise_seconds=t_denoise)
                seconds += t_denoise
            m = metrics(image, reference)
            row.update({"seconds": seconds, "wall_seconds": wall, "phases": stats["phases"],
                        "counters": stats["counters"], "settings": stats["settings"], **m})
            if integrator in CACHE_INTEGRATORS and args.gather_ref_rays > 0:
                g_path, g_image, _ = gather_ref_for(stats["settings"])
                g = metrics(image, g_image)
                row.update(gather_reference=str(g_path), relmse_vs_gather=g["relmse"], flip_vs_gather=g["flip"])
            nearfar.write_image(str(out / f"{name}_{image_slug(label)}.exr"), image)
            extra = (f"  ({row['render_seconds']:.2f} s render + {row['denoise_seconds']:.2f} s denoise)"
                     if denoised else "")
            if "flip_vs_gather" in row:
                extra += f"  vs gather: relMSE {row['relmse_vs_gather']:.5f}  FLIP {row['flip_vs_gather']:.4f}"
            print(f"[{name}] {label:28s} {seconds:9.2f} s  relMSE {m['relmse']:.5f}  FLIP {m['flip']:.4f}{extra}",
                  flush=True)
            rows.append(row)
            return row

        floor = None
        if args.floor_spp > 0:
            r = render(scene, "path", args.floor_spp, 200000 + args.seed)
            e = compare.relative_mse(r.image, reference)
            floor = {"path_spp": args.floor_spp, "path_seconds": r.stats["phases"]["total"], "path_relmse": e,
                     "path_flip": compare.mean_flip(r.image, reference, "hdr"),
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
        oidn_rows = [run(f"path+oidn spp={n}", "path+oidn", spp=n) for n in oidn_spp]
        gather_ref = None
        if args.gather_ref_rays > 0:
            g_path, g_image, g_seconds = gather_ref_for(rc["settings"])
            gather_ref = {"image": str(g_path), "rays": args.gather_ref_rays, "seconds": g_seconds,
                          **metrics(g_image, reference)}
            if len(gather_refs) > 1:
                gather_ref["note"] = (f"the caches' settings differ in what a gather shares: {len(gather_refs)} "
                                      "gather references; this one is the radiance cache's")
        summary = summarize(rc, sweeps, gather, oidn_rows, gather_ref)
        summary["reference_noise"] = floor
        results["scenes"][name] = {"file": str(path), "reference": str(ref_path), "rows": rows, "summary": summary}
        print(f"[{name}] summary: {json.dumps(summary)}", flush=True)
        (out / "results.json").write_text(json.dumps(results, indent=1))

    if results["scenes"]:
        print_table(results)
        print(f"results: {out / 'results.json'}")
    return 0


def print_table(results: dict) -> None:
    print("\nscene        method                        time (s)    relMSE     FLIP  relMSE/gather  FLIP/gather")
    for name, s in results["scenes"].items():
        for r in s["rows"]:
            vs = (f" {r['relmse_vs_gather']:14.5f} {r['flip_vs_gather']:12.4f}" if "relmse_vs_gather" in r else "")
            print(f"{name:12s} {r['method']:28s} {r['seconds']:9.2f} {r['relmse']:9.5f} {r['flip']:8.4f}{vs}")
        g = s["summary"].get("gather_reference")
        if g:
            print(f"{name:12s} {'gather reference rays=' + str(g['rays']):28s} {g['seconds']:9.2f} "
                  f"{g['relmse']:9.5f} {g['flip']:8.4f}")
        sm = s["summary"]
        if sm.get("speedup_vs_path_oidn_at_equal_flip"):
            q = sm["path_oidn_qualifier"]
            bound = {"": "", "≤": "≤", ">": "≥"}[q]
            print(f"{name:12s} radiance_cache is {bound}{sm['speedup_vs_path_oidn_at_equal_flip']:.2f}x faster than "
                  f"path+oidn at equal mean FLIP ({sm['radiance_cache_flip']:.4f})")


if __name__ == "__main__":
    sys.exit(main())
