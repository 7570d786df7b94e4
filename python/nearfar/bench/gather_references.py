"""Each cache's own error: its image against a brute-force `gather` from the same GI solution.

A cache (radiance_cache, irradiance_cache) interpolates what a final gather at every shading point
would compute from the same secondary source, so a gather with many rays (>= 1024) and the
cache's own photon-map, direct-light and environment settings, spp and seed is what the cache
approximates: the error against it is the cache's interpolation error alone, while the error
against the path reference adds the GI solution's own bias. The gather's error against the path
reference is that floor (a cache cannot do much better than it).

``gather_params`` picks the settings a gather shares with a cache from the cache's printed
settings (stats["settings"]), so defaults the spec never named (e.g. a cache's environment, whose
default `gather` has been gather's own too since issue 14) are carried over too.
"""

from __future__ import annotations

import json
import os
import shutil
import time
from typing import Any, Callable, Dict, List, Mapping, Optional, Tuple

import numpy as np

from .. import compare
from .references import reference_key
from .renders import render
from .results_files import finite_stats, slug, write_json

CACHE_INTEGRATORS = ("radiance_cache", "irradiance_cache")
DEFAULT_GATHER_RAYS = 1024
# What a gather reads and how it lights its shading point: the secondary source (photon map or
# paths), the direct light and where the sky comes from. Everything else in a cache's settings is
# the cache's own.
SHARED_SETTINGS = ("secondary", "direct", "direct_texel_samples", "photons", "photon_k",
                   "photon_precompute_fraction", "photon_area", "photon_area_points", "photon_last_weight",
                   "photon_max_bounces", "photon_continue",
                   "photon_continue_bounces", "photon_lookup", "photon_atlas_texel", "max_depth", "rr_depth",
                   "light_samples", "environment")


def gather_params(cache_settings: Mapping[str, Any], rays: int, extra: Optional[Mapping[str, Any]] = None) -> Dict[str, Any]:
    """The gather parameters of a cache's reference: SHARED_SETTINGS from its printed settings,
    then ``extra``, with ``rays`` gather rays per shading point."""
    params = {k: cache_settings[k] for k in SHARED_SETTINGS if k in cache_settings}
    params.update(extra or {})
    params["rays"] = int(rays)
    return params


def metrics_pair(image: Any, reference: Any, flip_mode: Optional[str]) -> Dict[str, Any]:
    """Every metric of ``image`` against ``reference``, without maps."""
    return compare.evaluate(np.asarray(image, np.float32), reference, flip_mode=flip_mode).as_dict()


class SceneGatherReferences:
    """One scene's gather references, rendered on first need and cached on disk (keyed like the
    path references, ``reference_key`` with integrator gather) and in memory, so that every run with
    the same settings and spp shares one. ``entries`` describes them for results.json."""

    def __init__(self, nf, spec: Dict[str, Any], s: Dict[str, Any], scene, path_reference: np.ndarray,
                 cache_dir: Optional[str], refresh: bool, img_dir: str, out_dir: str, flip_mode: Optional[str],
                 log: Callable[[str], None]):
        self.nf, self.spec, self.s, self.scene = nf, spec, s, scene
        self.path_reference, self.cache_dir, self.refresh = path_reference, cache_dir, refresh
        self.img_dir, self.out_dir, self.flip_mode, self.log = img_dir, out_dir, flip_mode, log
        self._images: Dict[str, np.ndarray] = {}
        self.entries: List[Dict[str, Any]] = []

    def applies_to(self, method_name: str) -> bool:
        block = self.spec.get("gather_reference")
        return bool(block) and method_name in block["methods"]

    def for_run(self, cache_settings: Mapping[str, Any], spp: int, label: str) -> Tuple[np.ndarray, Dict[str, Any]]:
        """(image, entry) of the gather reference for a cache run with these printed settings."""
        block = self.spec["gather_reference"]
        params = gather_params(cache_settings or {}, block["rays"], block["params"])
        w, h = self.scene.resolution
        desc = {"integrator": "gather", "spp": int(spp), "seed": self.spec["seed"], "params": params}
        key = reference_key(self.s["file"], (w, h), desc)
        if key not in self._images:
            self._images[key] = self._get(key, desc, label)
        entry = next(e for e in self.entries if e["key"] == key)
        entry["runs"].append(label)
        return self._images[key], entry

    def _get(self, key: str, desc: Dict[str, Any], label: str) -> np.ndarray:
        name = self.s["name"]
        w, h = self.scene.resolution
        entry: Dict[str, Any] = {"key": key, **desc, "rays": desc["params"]["rays"], "runs": []}
        path = None
        img = None
        if self.cache_dir:
            os.makedirs(self.cache_dir, exist_ok=True)
            path = os.path.join(self.cache_dir, f"{slug(name)}-{w}x{h}-gather-{key[:16]}.exr")
            entry["image"] = path
            if os.path.isfile(path) and not self.refresh:
                img = compare.read_image(path)
                if img.shape[:2] == (h, w):
                    entry.update(cached=True, time=_cached_time(path))
                    self.log(f"[{name}] gather reference from cache {path}")
                else:
                    img = None
        if img is None:
            self.log(f"[{name}] rendering the gather reference for {label}: {desc['params']['rays']} rays, "
                     f"{desc['spp']} spp, seed {desc['seed']} ...")
            t0 = time.perf_counter()
            r = render(self.nf, self.scene, f"scene {name}, gather reference", "gather", desc["spp"], desc["seed"],
                       self.spec["threads"], desc["params"], aovs=False)
            img = np.asarray(r.image, dtype=np.float32)
            entry.update(cached=False, time=r.stats.get("phases", {}).get("total", time.perf_counter() - t0))
            if path:
                self.nf.write_image(path, img)
                write_json(path[:-4] + ".json", {"scene": self.s["file"], "resolution": [w, h], **desc, "key": key,
                                                 "time": entry["time"], "stats": finite_stats(r.stats)})
        copy = os.path.join(self.img_dir, f"gather-reference-{key[:16]}.exr")
        if path and os.path.isfile(path):
            shutil.copyfile(path, copy)
        else:
            self.nf.write_image(copy, img)
        entry["copy"] = os.path.relpath(copy, self.out_dir)
        entry["metrics"] = metrics_pair(img, self.path_reference, self.flip_mode)
        self.log(f"[{name}] gather reference vs the reference: relMSE {entry['metrics']['relmse']:.3g}"
                 + (f", FLIP {entry['metrics']['flip']:.3g}" if entry["metrics"]["flip"] is not None else ""))
        self.entries.append(entry)
        return img


def _cached_time(path: str) -> Optional[float]:
    meta = path[:-4] + ".json"
    if not os.path.isfile(meta):
        return None
    with open(meta, encoding="utf-8") as f:
        return json.load(f).get("time")
