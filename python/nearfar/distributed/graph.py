"""A render spread over a Dask cluster: the task graph, its progress, and the stitched result.

The graph, by the integrator's method (RenderJob.method):
  whole             tiles only; each worker runs the integrator's prepare() once (path: nothing;
                    gather and the other photon-map users: the photon map, rebuilt on every
                    worker from the same seed rather than built once and shipped, see
                    docs/distributed.md for the measurement);
  radiance_cache    shading points per row band -> clustering on one worker -> record fits per
                    chunk of clusters -> every worker installs all records (and builds its near
                    field) -> tiles;
  irradiance_cache  per priming pass, one task per row band that reads every earlier pass's
                    records (the pass barrier, in band = pixel order) -> tiles.
Tiles are bands of whole window rows. Every task is pure (tasks.py), so Dask may rerun any of
them on another worker (e.g. after one died) and the image is still bit-identical to a local
render with the same seed. The scene reaches the workers as a SceneBundle scattered once to
each (bundle.py).
"""

from __future__ import annotations

import json
import math
import os
import sys
import time
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np

from .. import _nearfar
from ..render_defaults import resolve
from .bundle import make_bundle
from .stats import merge_counters
from . import tasks


def _bands(y0: int, y1: int, count: int) -> List[Tuple[int, int]]:
    """``count`` (at most one per row) consecutive row bands of nearly equal height."""
    h = y1 - y0
    count = max(1, min(count, h))
    edges = [y0 + (h * i) // count for i in range(count + 1)]
    return [(edges[i], edges[i + 1]) for i in range(count)]


class _Progress:
    """The command line's progress bar (apps/progress_bar.cpp) over finished tasks."""

    def __init__(self, label: str, enabled: bool) -> None:
        self.label, self.enabled = label, enabled
        self.tty = enabled and sys.stderr.isatty()
        self.start = self.last = time.monotonic()
        self.last_decile = -1
        self.drawn = False

    def update(self, done: int, total: int) -> None:
        if not self.enabled or total == 0:
            return
        now = time.monotonic()
        fraction = done / total
        decile = int(fraction * 10)
        if self.tty:
            if done != total and now - self.last < 0.1:
                return
        elif decile == self.last_decile:
            return
        self.last, self.last_decile = now, decile
        elapsed = now - self.start
        eta = elapsed * (1 - fraction) / fraction if fraction > 0 else 0
        filled = int(fraction * 30)
        bar = "#" * filled + "-" * (30 - filled)
        sys.stderr.write(f"{chr(13) if self.tty else ''}{self.label} [{bar}] {100 * fraction:5.1f}%  "
                         f"{elapsed:.1f}s elapsed, ETA {eta:.1f}s{'  ' if self.tty else chr(10)}")
        sys.stderr.flush()
        self.drawn = True

    def finish(self) -> None:
        if self.enabled and self.tty and self.drawn:
            sys.stderr.write("\n")


def _fetch(future: Any) -> Any:
    """future.result(), again when the result was lost with its worker after the task finished
    (Dask recomputes it; distributed 2026.11 can fail the first fetch with an internal error
    then). A task's own exception is raised at once."""
    for attempt in range(20):
        try:
            return future.result()
        except Exception:
            if future.status in ("error", "cancelled") or attempt == 19:
                raise
            time.sleep(0.25)


def render(scene: Any, client: Any, integrator: Optional[str] = None, spp: Optional[int] = None, seed: int = 0,
           threads: int = 0, crop: Optional[Sequence[int]] = None, filter: Optional[str] = None,
           filter_radius: Optional[float] = None,
           aovs: bool = True, params: Optional[Dict[str, Any]] = None, shared_path: Optional[str] = None,
           filter_sigma: Optional[float] = None,
           tasks_per_worker: int = 4, progress: bool = False, keep_on_interrupt: bool = False,
           on_task_done: Optional[Callable[[int, int], None]] = None):
    """See nearfar.render(client=...). ``tasks_per_worker``: row bands (and record chunks) per
    worker; ``progress``: draw the progress bar on stderr; ``keep_on_interrupt``: Ctrl-C returns
    the finished tiles as a cancelled result (the command line) instead of raising
    KeyboardInterrupt (the API); ``on_task_done(done, total)``: called after each finished task."""
    from distributed import as_completed  # the caller checked the extra

    t_start = time.monotonic()
    bundle, client_scene = make_bundle(scene, shared_path)
    # Unset arguments from the scene's render block, as a local render takes them.
    r = resolve(client_scene, integrator, crop, filter, filter_radius, filter_sigma, params or {})
    spec = tasks.JobSpec(integrator, spp, int(seed), int(threads), r.crop,
                         r.filter, r.filter_radius, bool(aovs), json.dumps(r.params, allow_nan=False),
                         r.filter_sigma)
    job = spec.make(client_scene)  # checks every argument here, before any worker sees them
    method = job.method
    x0, y0, x1, y1 = job.window
    workers = client.scheduler_info()["workers"]
    if not workers:
        client.wait_for_workers(1)
        workers = client.scheduler_info()["workers"]
    n_workers = len(workers)

    t_ship = time.monotonic()
    bundle_f = client.scatter(bundle, broadcast=True, hash=False)
    ship_seconds = time.monotonic() - t_ship
    bands = _bands(y0, y1, tasks_per_worker * n_workers)
    rel = [(a - y0, b - y0) for a, b in bands]  # window rows, as the build steps take them

    # One warm-up per worker (pinned, but free to move if that worker leaves): the GI solutions
    # are built side by side from the start (tasks.warm_up).
    warm = [client.submit(tasks.warm_up, bundle_f, spec, workers=[address], allow_other_workers=True, pure=False)
            for address in workers]
    build_futures: List[Any] = list(warm)
    stage_of: Dict[str, str] = {f.key: "warm_up" for f in warm}
    build: Any = None
    passes: List[List[Any]] = []
    if method == "radiance_cache":
        collect = [client.submit(tasks.rc_collect, bundle_f, spec, a, b, pure=False) for a, b in rel]
        clustered = client.submit(tasks.rc_cluster, bundle_f, spec, collect, tasks_per_worker * n_workers, pure=False)
        meta = client.submit(tasks.pick_meta, clustered, pure=False)
        chunks = [client.submit(tasks.pick_chunk, clustered, i, pure=False)
                  for i in range(tasks_per_worker * n_workers)]
        fits = [client.submit(tasks.rc_fit, bundle_f, spec, c, pure=False) for c in chunks]
        build = (fits, meta)
        for f in collect:
            stage_of[f.key] = "collect"
        stage_of[clustered.key] = "cluster"
        stage_of[meta.key] = "meta"
        for f in chunks:
            stage_of[f.key] = "chunk"
        for f in fits:
            stage_of[f.key] = "fit"
        build_futures += collect + [clustered, meta] + chunks + fits
    elif method == "irradiance_cache":
        for p in range(job.ic_pass_count):
            previous = [list(x) for x in passes]
            passes.append([client.submit(tasks.ic_pass, bundle_f, spec, p, a, b, previous, pure=False)
                           for a, b in rel])
        totals = client.submit(tasks.ic_totals, passes, pure=False)
        build = (passes, totals)
        for p, fs in enumerate(passes):
            for f in fs:
                stage_of[f.key] = "prime"
        build_futures += [f for fs in passes for f in fs] + [totals]
    tile_futures = [client.submit(tasks.tile, bundle_f, spec, (x0, a, x1, b), build, pure=False) for a, b in bands]
    report_f = client.submit(tasks.report, bundle_f, spec, build, pure=False)
    all_futures = build_futures + tile_futures + [report_f]
    tile_keys = {f.key for f in tile_futures}

    w, h = x1 - x0, y1 - y0
    image = np.zeros((h, w, 3), np.float32)
    aov_images = {"albedo": np.zeros((h, w, 3), np.float32), "normal": np.zeros((h, w, 3), np.float32),
                  "depth": np.zeros((h, w), np.float32)} if aovs else {}
    tiles: List[Dict[str, Any]] = []
    results: Dict[str, Any] = {}
    finished_at: Dict[str, float] = {}
    bar = _Progress("rendering", progress)
    cancelled = False
    done = 0
    try:
        for future in as_completed(all_futures):
            key = future.key
            finished_at[key] = time.monotonic()
            stage = stage_of.get(key)
            if stage in ("collect", "cluster", "chunk", "warm_up"):
                # Points and chunks stay on the workers; only a failure is fetched (it raises).
                if future.status == "error":
                    future.result()
                result = None
            else:
                result = _fetch(future)
            if key in tile_keys:
                _, ya, _, yb = result["region"]
                image[ya - y0:yb - y0] = result.pop("image")
                for name in aov_images:
                    aov_images[name][ya - y0:yb - y0] = result.pop(name)
                tiles.append(result)
            elif key == report_f.key:
                results["report"] = result
            elif stage == "meta":
                results["cluster"] = result
            elif result is not None:
                results.setdefault("build", []).append((key, result))
            done += 1
            bar.update(done, len(all_futures))
            if on_task_done is not None:
                on_task_done(done, len(all_futures))
    except KeyboardInterrupt:
        client.cancel(all_futures)
        cancelled = True
        if not keep_on_interrupt:
            bar.finish()
            raise
    finally:
        bar.finish()
    t_end = time.monotonic()

    pixels_done = sum(t["pixels_done"] for t in tiles)
    pixels_total = w * h
    stats = _assemble_stats(method, job, spec, client_scene, bundle, n_workers, tiles, results, stage_of,
                            finished_at, t_start, t_ship, ship_seconds, t_end, tile_keys, build,
                            cancelled or pixels_done < pixels_total)
    return _nearfar.assemble_result(image, aov_images, stats, pixels_done < pixels_total, pixels_done,
                                    pixels_total, (x0, y0, x1, y1))


def _assemble_stats(method, job, spec, scene, bundle, n_workers, tiles, results, stage_of, finished_at, t_start,
                    t_ship, ship_seconds, t_end, tile_keys, build, cancelled) -> Dict[str, Any]:
    report = results.get("report")
    base = report["report"] if report else job.report()
    counters = merge_counters(base["counters"], [(t["counters_before"], t["counters_after"]) for t in tiles])
    phases: Dict[str, float] = {}
    if report:
        phases.update(report["build_stats"]["phases"])  # this worker's gi_solution, near_mesh, prepare
    stage_end: Dict[str, float] = {}
    for key, stage in stage_of.items():
        if key in finished_at:
            stage_end[stage] = max(stage_end.get(stage, 0.0), finished_at[key])
    t_graph = t_ship + ship_seconds
    build_end = max((finished_at[k] for k in stage_of if k in finished_at), default=t_graph)
    if method == "radiance_cache":
        if "collect" in stage_end:
            phases["radiance_cache.collect"] = stage_end["collect"] - t_graph
        if "fit" in stage_end and "collect" in stage_end:
            phases["radiance_cache.far_field"] = stage_end["fit"] - stage_end["collect"]
        if "cluster" in results:
            phases["radiance_cache.cluster"] = results["cluster"]["seconds"]
    elif method == "irradiance_cache":
        if "prime" in stage_end:
            phases["irradiance_cache.prime"] = stage_end["prime"] - t_graph
    # The build's wall time on the client (a worker's own prepare time is replaced by it).
    phases["prepare"] = build_end - t_graph
    tiles_end = max((finished_at[k] for k in tile_keys if k in finished_at), default=build_end)
    image_seconds = max(0.0, tiles_end - build_end)
    phases["image"] = image_seconds
    phases["total"] = t_end - t_start
    phases["scene.load"] = scene.info["load_seconds"]
    phases["scene.bvh_build"] = scene.info["bvh_build_seconds"]
    phases["distributed.ship_scene"] = ship_seconds

    closest = sum(t["rays_closest"] for t in tiles)
    shadow = sum(t["rays_shadow"] for t in tiles)
    pixels_done = sum(t["pixels_done"] for t in tiles)
    counters["rays.closest_hit"] = float(closest)
    counters["rays.shadow"] = float(shadow)
    counters["rays.total"] = float(closest + shadow)
    counters["rays_per_second"] = (closest + shadow) / image_seconds if image_seconds > 0 else 0.0
    counters["samples"] = float(pixels_done) * job.spp
    # The guards (render_loop.cpp): refused rays of the tiles (a local render also counts its
    # build's; the build's rays run on the workers and are not seen here), samples left out.
    counters["rays.refused"] = float(sum(t["rays_refused"] for t in tiles))
    counters["samples.dropped"] = float(sum(t["samples_dropped"] for t in tiles))
    counters["samples.aov_dropped"] = float(sum(t["samples_aov_dropped"] for t in tiles))
    counters["threads"] = float(sum({t["threads"] for t in tiles}) if tiles else job.threads)
    counters["memory.scene_bytes"] = float(scene.info["memory_bytes"])
    counters["memory.peak_resident_bytes"] = float(max((t["peak_resident_bytes"] for t in tiles), default=0))
    counters["distributed.workers"] = float(n_workers)
    counters["distributed.tile_tasks"] = float(len(tile_keys))
    counters["distributed.build_tasks"] = float(len(stage_of))
    counters["distributed.scene_bytes_per_worker"] = float(bundle.shipped_bytes)
    counters["distributed.scene_bytes_shipped"] = float(bundle.shipped_bytes * n_workers)
    build_results = dict(results.get("build", []))
    if method == "radiance_cache":
        fit_bytes = sum(len(r[0]) for k, r in build_results.items() if stage_of.get(k) == "fit" and r)
        counters["distributed.record_bytes"] = float(fit_bytes)
        counters["distributed.record_bytes_broadcast"] = float(fit_bytes * n_workers)
        if "cluster" in results:
            counters["distributed.shading_point_bytes"] = float(results["cluster"]["band_bytes"])
            counters["distributed.chunk_bytes"] = float(sum(results["cluster"]["chunk_bytes"]))
        fit_seconds = [r[3] for k, r in build_results.items() if stage_of.get(k) == "fit" and r]
        phases["radiance_cache.fit_cpu"] = float(sum(fit_seconds))
    elif method == "irradiance_cache":
        rec = sum(len(r["records"]) for k, r in build_results.items() if stage_of.get(k) == "prime")
        counters["distributed.record_bytes"] = float(rec)
        counters["distributed.record_bytes_broadcast"] = float(rec * n_workers)
    stats: Dict[str, Any] = {k: v for k, v in base.items() if k not in ("phases", "counters")}
    stats["phases"] = phases
    stats["counters"] = counters
    stats["integrator"] = report["name"] if report else job.integrator_name
    stats["settings"] = report["settings"] if report else job.integrator_settings
    stats["spp"] = job.spp
    stats["seed"] = spec.seed
    stats["cancelled"] = cancelled
    return stats
