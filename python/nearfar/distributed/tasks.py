"""The tasks of a distributed render: module-level functions that Dask runs on the workers.

Every task is pure: its result depends only on its arguments (the scene bundle, the job spec,
its rows or chunk, and the results of the tasks it depends on), so Dask may run it anywhere,
twice, or again after a worker died, and the image stays the same. A worker process keeps a
memo of the state it built (``_WorkerJob``: the scene, the prepared integrator, the far-field
records or priming passes it has added), keyed by the bundle's and the spec's digests; the memo
is only ever a function of the same inputs, so using it changes no result. One task at a time
uses a job (its lock); inside a task the job uses every thread it was given (``spec.threads``).
"""

from __future__ import annotations

import hashlib
import json
import resource
import threading
import time
from collections import OrderedDict
from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Sequence, Tuple

from .. import _nearfar
from .bundle import SceneBundle, load_bundle


@dataclass(frozen=True)
class JobSpec:
    """nearfar.render()'s arguments, as every process rebuilds the same RenderJob from them."""

    integrator: Optional[str]
    spp: Optional[int]
    seed: int
    threads: int
    crop: Optional[Tuple[int, int, int, int]]
    filter: str
    filter_radius: float
    aovs: bool
    params_json: str
    filter_sigma: float = 0.0

    @property
    def digest(self) -> str:
        return hashlib.sha256(json.dumps(self.__dict__, sort_keys=True).encode()).hexdigest()

    def make(self, scene) -> "_nearfar.RenderJob":
        return _nearfar.RenderJob(scene, self.integrator, self.spp, self.seed, self.threads, self.crop,
                                  self.filter, self.filter_radius, self.aovs, self.params_json, self.filter_sigma)


class _WorkerJob:
    def __init__(self, job: "_nearfar.RenderJob") -> None:
        self.job = job
        self.lock = threading.Lock()
        self.prepared = False        # method "whole": prepare() has run
        self.gi_ready = False        # radiance_cache / irradiance_cache: the GI solution is built
        self.installed: Optional[str] = None  # radiance_cache: digest of the installed records
        self.finished_priming = False
        # The integrator's report once built, before any tile: the counters a render starts from.
        self.build_report: Optional[Dict[str, Any]] = None


_JOBS: "OrderedDict[Tuple[str, str], _WorkerJob]" = OrderedDict()
_JOBS_LOCK = threading.Lock()
_MAX_JOBS = 2


def _worker_job(bundle: SceneBundle, spec: JobSpec) -> _WorkerJob:
    key = (bundle.digest, spec.digest)
    with _JOBS_LOCK:
        state = _JOBS.get(key)
        if state is None:
            state = _WorkerJob(spec.make(load_bundle(bundle)))
            _JOBS[key] = state
            while len(_JOBS) > _MAX_JOBS:
                _JOBS.popitem(last=False)
        else:
            _JOBS.move_to_end(key)
        return state


def _ensure_gi(state: _WorkerJob) -> None:
    if state.gi_ready:
        return
    if state.job.method == "radiance_cache":
        state.job.rc_prepare_gi()
    else:
        state.job.ic_prepare_gi()
    state.gi_ready = True


def _blobs_digest(blobs: Sequence[bytes]) -> str:
    h = hashlib.sha256()
    for b in blobs:
        h.update(hashlib.sha256(b).digest())
    return h.hexdigest()


def _ensure_passes(state: _WorkerJob, passes: Sequence[Sequence[Dict[str, Any]]]) -> None:
    """The cache after exactly ``len(passes)`` priming passes (each: every band's result)."""
    _ensure_gi(state)
    job = state.job
    if job.ic_passes_added > len(passes):  # a task of an earlier pass, run again
        job.ic_restart()
        state.finished_priming = False
    for p in range(job.ic_passes_added, len(passes)):
        job.ic_add_pass([band["records"] for band in passes[p]])


def _ensure_built(state: _WorkerJob, build: Any) -> None:
    """Whatever the tile tasks need: ``build`` is the build's result for this method."""
    job = state.job
    if job.method == "whole":
        if not state.prepared:
            job.prepare()
            state.prepared = True
    elif job.method == "radiance_cache":
        fits, meta = build
        fits = [f for f in fits if f is not None]
        records = [f[0] for f in fits]
        digest = _blobs_digest(records)
        if state.installed != digest:
            _ensure_gi(state)
            job.rc_install(records, sum(f[1] for f in fits), sum(f[2] for f in fits),
                           meta["shading_points"], meta["pixel_footprint"])
            state.installed = digest
    else:
        passes, totals = build
        _ensure_passes(state, passes)
        if not state.finished_priming:
            job.ic_finish(totals["prime_points"], totals["rays_closest"], totals["rays_shadow"])
            state.finished_priming = True
    if state.build_report is None:
        state.build_report = job.report()


def _counters(job) -> Dict[str, float]:
    return {k: v for k, v in job.report()["counters"].items() if isinstance(v, (int, float))}


def _peak_resident_bytes() -> int:
    return int(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss) * 1024  # Linux: KiB


# Tasks ------------------------------------------------------------------------------------------

def warm_up(bundle: SceneBundle, spec: JobSpec) -> None:
    """Loads the scene and builds what every later task of this worker needs first (the GI
    solution; for method "whole" the integrator's prepare()). The graph pins one per worker at
    the start, so that the workers build their photon maps at the same time, while the shading
    points are collected and clustered, instead of one after the other on the critical path."""
    state = _worker_job(bundle, spec)
    with state.lock:
        if state.job.method == "whole":
            if not state.prepared:
                state.job.prepare()
                state.prepared = True
        else:
            _ensure_gi(state)


def rc_collect(bundle: SceneBundle, spec: JobSpec, y0: int, y1: int) -> bytes:
    state = _worker_job(bundle, spec)
    with state.lock:
        return state.job.rc_collect(y0, y1)


def rc_cluster(bundle: SceneBundle, spec: JobSpec, bands: List[bytes], chunk_count: int):
    state = _worker_job(bundle, spec)
    with state.lock:
        _ensure_gi(state)  # alpha (and the GI solution this worker's fits will need anyway)
        chunks, meta = state.job.rc_cluster(list(bands), chunk_count)
    meta["chunk_bytes"] = [len(c) for c in chunks]
    meta["band_bytes"] = sum(len(b) for b in bands)
    return chunks, meta


def pick_chunk(clustered, index: int) -> bytes:
    """Chunk ``index`` of rc_cluster's result (runs where that result is, so that each fit task
    fetches its own chunk only); None past the last chunk (fewer clusters than chunks)."""
    return clustered[0][index] if index < len(clustered[0]) else None


def pick_meta(clustered) -> Dict[str, Any]:
    return clustered[1]


def rc_fit(bundle: SceneBundle, spec: JobSpec, chunk: Optional[bytes]):
    if chunk is None:
        return None
    state = _worker_job(bundle, spec)
    with state.lock:
        _ensure_gi(state)
        start = time.perf_counter()
        records, rays, aborted = state.job.rc_fit(chunk)
        return records, rays, aborted, time.perf_counter() - start


def ic_pass(bundle: SceneBundle, spec: JobSpec, pass_index: int, y0: int, y1: int,
            previous: List[List[Dict[str, Any]]]) -> Dict[str, Any]:
    state = _worker_job(bundle, spec)
    with state.lock:
        _ensure_passes(state, previous[:pass_index])
        return state.job.ic_pass(pass_index, y0, y1)


def ic_totals(passes: List[List[Dict[str, Any]]]) -> Dict[str, Any]:
    """The priming counters over every pass and band: the points are traced once per band (the
    first pass reports them), the gathers in every pass."""
    totals = {"prime_points": 0, "rays_closest": 0, "rays_shadow": 0, "records_bytes": 0}
    for p, bands in enumerate(passes):
        for band in bands:
            totals["prime_points"] += band["candidates"]
            totals["rays_closest"] += band["rays_closest"] + (band["point_rays_closest"] if p == 0 else 0)
            totals["rays_shadow"] += band["rays_shadow"] + (band["point_rays_shadow"] if p == 0 else 0)
            totals["records_bytes"] += len(band["records"])
    return totals


def tile(bundle: SceneBundle, spec: JobSpec, region: Tuple[int, int, int, int], build: Any) -> Dict[str, Any]:
    """The pixels of ``region`` with the counters the integrator added while rendering them."""
    state = _worker_job(bundle, spec)
    with state.lock:
        _ensure_built(state, build)
        before = _counters(state.job)
        out = state.job.render_region(tuple(region))
        after = _counters(state.job)
    out["region"] = tuple(region)
    out["counters_before"] = before
    out["counters_after"] = after
    out["peak_resident_bytes"] = _peak_resident_bytes()
    out["threads"] = state.job.threads
    return out


def report(bundle: SceneBundle, spec: JobSpec, build: Any) -> Dict[str, Any]:
    """The integrator's statistics after its build (before any tile on a fresh job they carry no
    image counters) and the build's phase times on this worker."""
    state = _worker_job(bundle, spec)
    with state.lock:
        _ensure_built(state, build)
        return {"report": state.build_report, "build_stats": state.job.build_stats(),
                "settings": state.job.integrator_settings, "name": state.job.integrator_name,
                "threads": state.job.threads}
