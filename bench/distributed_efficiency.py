#!/usr/bin/env python3
"""Distributed rendering (issue 13), measured: parallel efficiency of 1 vs 2 Dask workers on this
machine, the serial and per-worker shares of the build, the bytes shipped, and from them an
estimate for 8, 64 and 512 workers.

For each integrator, in one run: a local render (one process, --threads), then LocalClusters of 1
and 2 worker processes with --threads each (the same seed; every image is checked bit for bit
against the local one). Times are wall seconds and CPU seconds (user + system of the worker
processes, from getrusage; CPU time is much less disturbed by other jobs on a shared machine).

The model behind the estimate uses CPU seconds (user + system of all worker processes), which a
loaded machine disturbs far less than wall time; one thread per worker, so on an idle cluster a
worker's CPU seconds are its wall seconds:
  CPU(N) = C_serial + N C_replicated + C_parallel
  C_replicated  what every worker does once whatever N is: loading the scene, the GI solution
                (photon map, rebuilt from the seed on each worker), the near-field mesh
                (radiance_cache); measured as CPU(2) - CPU(1);
  C_serial      the clustering (radiance_cache.cluster, one process; its wall time, an upper
                bound of its CPU time);
  C_parallel    the rest of CPU(1): shading points, record fits, priming passes, tiles;
  T(N) = C_serial + C_replicated + C_parallel / N + N B / bandwidth + passes * latency,
with B the record bytes every worker receives (fetched worker to worker: counted serially here,
an upper bound) and one round trip per priming pass (irradiance_cache).
Efficiency E(N) = T(1) / (N T(N)).

  PYTHONPATH=build/python .venv/bin/python bench/distributed_efficiency.py \
      [--scene data/default/scene.json] [--crop 160,120,480,360] [--spp 4] \
      [--integrators radiance_cache,irradiance_cache,path] [--threads 1] [--out bench/results/distributed.json]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import sys
import time

import numpy as np


def worker_cpu_seconds() -> float:
    u = resource.getrusage(resource.RUSAGE_SELF)
    return u.ru_utime + u.ru_stime


def render_on_cluster(nearfar, distributed, scene, workers, args, integrator):
    from nearfar.distributed.graph import render as render_on
    with distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                                  silence_logs=40) as cluster, distributed.Client(cluster) as client:
        client.wait_for_workers(workers)
        cpu0 = sum(client.run(worker_cpu_seconds).values())
        t0 = time.monotonic()
        result = render_on(scene, client, integrator=integrator, spp=args.spp, seed=args.seed, threads=args.threads,
                           crop=args.crop, tasks_per_worker=args.tasks_per_worker)
        wall = time.monotonic() - t0
        cpu = sum(client.run(worker_cpu_seconds).values()) - cpu0
    return result, wall, cpu


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--scene", default="data/default/scene.json")
    p.add_argument("--crop", default="160,120,480,360")
    p.add_argument("--spp", type=int, default=4)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--threads", type=int, default=1, help="threads per worker (and of the local render)")
    p.add_argument("--tasks-per-worker", type=int, default=4)
    p.add_argument("--integrators", default="radiance_cache,irradiance_cache,path")
    p.add_argument("--bandwidth", type=float, default=1.25e9, help="bytes/s between workers for the estimate "
                                                                   "(default 10 Gbit/s)")
    p.add_argument("--latency", type=float, default=2e-3, help="seconds per task round trip for the estimate")
    p.add_argument("--out", default="bench/results/distributed.json")
    args = p.parse_args()
    args.crop = tuple(int(v) for v in args.crop.split(",")) if args.crop else None

    import nearfar
    try:
        import distributed
    except ImportError:
        print("error: this bench needs dask and distributed: pip install 'nearfar[distributed]'", file=sys.stderr)
        return 2

    scene = nearfar.load(args.scene)
    rows, out = [], {"scene": args.scene, "crop": args.crop, "spp": args.spp, "seed": args.seed,
                     "threads_per_worker": args.threads, "cpu_count": os.cpu_count(), "integrators": {}}
    for integrator in args.integrators.split(","):
        u0 = resource.getrusage(resource.RUSAGE_SELF)
        t0 = time.monotonic()
        local = nearfar.render(scene, integrator=integrator, spp=args.spp, seed=args.seed, threads=args.threads,
                               crop=args.crop)
        local_wall = time.monotonic() - t0
        u1 = resource.getrusage(resource.RUSAGE_SELF)
        local_cpu = (u1.ru_utime + u1.ru_stime) - (u0.ru_utime + u0.ru_stime)
        runs = {}
        for workers in (1, 2):
            result, wall, cpu = render_on_cluster(nearfar, distributed, args.scene, workers, args, integrator)
            identical = bool(np.array_equal(result.image.view(np.uint32), local.image.view(np.uint32)))
            runs[workers] = {"wall_seconds": wall, "cpu_seconds": cpu, "bit_identical": identical,
                             "phases": result.stats["phases"], "counters": {k: v for k, v in result.stats["counters"].items()
                                                                           if k.startswith(("distributed.", "radiance_cache.records",
                                                                                            "irradiance_cache.records"))}}
            if not identical:
                print(f"error: {integrator} on {workers} worker(s) differs from the local render", file=sys.stderr)
        one, two = runs[1], runs[2]
        ph, c = one["phases"], one["counters"]
        serial = ph.get("radiance_cache.cluster", 0.0)
        replicated = max(0.0, two["cpu_seconds"] - one["cpu_seconds"])
        parallel = max(0.0, one["cpu_seconds"] - replicated - serial)
        record_bytes = c.get("distributed.record_bytes", 0.0)
        passes = len(local.stats.get("irradiance_cache.records_per_pass", []))

        def model(n: int) -> float:
            return serial + replicated + parallel / n + n * record_bytes / args.bandwidth + passes * args.latency

        estimate = {n: {"seconds": model(n), "speedup": model(1) / model(n), "efficiency": model(1) / (n * model(n))}
                    for n in (1, 2, 8, 64, 512)}
        measured_speedup = one["wall_seconds"] / two["wall_seconds"]
        entry = {"local_wall_seconds": local_wall, "local_cpu_seconds": local_cpu, "runs": runs,
                 "speedup_2_vs_1_wall": measured_speedup, "efficiency_2_wall": measured_speedup / 2,
                 "cpu_inflation_2_vs_1": two["cpu_seconds"] / one["cpu_seconds"] if one["cpu_seconds"] else None,
                 "serial_seconds": serial, "replicated_seconds": replicated, "parallel_seconds": parallel,
                 "serial_share": serial / one["cpu_seconds"] if one["cpu_seconds"] else None,
                 "replicated_share": replicated / one["cpu_seconds"] if one["cpu_seconds"] else None,
                 "record_bytes": record_bytes,
                 "scene_bytes_per_worker": c.get("distributed.scene_bytes_per_worker", 0.0),
                 "shading_point_bytes": c.get("distributed.shading_point_bytes", 0.0),
                 "chunk_bytes": c.get("distributed.chunk_bytes", 0.0), "estimate": estimate}
        out["integrators"][integrator] = entry
        rows.append((integrator, local_wall, one["wall_seconds"], two["wall_seconds"], measured_speedup / 2,
                     one["cpu_seconds"], two["cpu_seconds"], serial, replicated, record_bytes,
                     estimate[8]["efficiency"], estimate[64]["efficiency"], estimate[512]["efficiency"],
                     one["bit_identical"] and two["bit_identical"]))

    head = ("integrator", "local s", "1 wk s", "2 wk s", "E(2)", "cpu 1wk", "cpu 2wk", "serial s", "repl. s",
            "record B", "E(8)", "E(64)", "E(512)", "identical")
    print("  ".join(f"{h:>10}" for h in head))
    for r in rows:
        print("  ".join(f"{v:>10}" if isinstance(v, (str, bool)) else f"{v:>10.3g}" for v in r))
    os.makedirs(os.path.dirname(args.out) or ".", exist_ok=True)
    with open(args.out, "w") as f:
        json.dump(out, f, indent=1)
    print(f"wrote {args.out}")
    return 0 if all(r[-1] for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
