"""Reference images: a scene's given image, or a render with the spec's reference settings,
cached as EXR; and an estimate of the rendered reference's own noise.

The cache key is a SHA-256 of the scene file's bytes, the resolution, the reference integrator,
spp, seed and parameters; files the scene references (meshes, textures) are not hashed, so
``--refresh-reference`` is needed after changing them. Next to each cached EXR a .json holds the
settings, the render's stats and the noise estimate.

The noise estimate renders the reference's settings once more at ``noise_spp`` with another seed
and measures it against the reference (``analysis.reference_relmse``): what the reference's own
noise adds to every relMSE. It assumes an unbiased render whose variance falls as 1/spp (the
``path`` integrator); a reference from a file has none.
"""

from __future__ import annotations

import hashlib
import json
import os
import time
from typing import Any, Callable, Dict, Optional, Sequence, Tuple

import numpy as np

from .. import compare
from .analysis import reference_relmse
from .errors import BenchError
from .renders import render
from .results_files import finite_stats, slug, write_json


def _file_sha256(path: str) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def reference_key(scene_file: str, resolution: Sequence[int], reference: Dict[str, Any]) -> str:
    """The reference cache key: SHA-256 of the scene file's bytes, resolution and the reference
    render settings (integrator, spp, seed, params). The pixel filter is the scene file's own
    (its render block, else a box; render_defaults.py), which its bytes already fix; the key's
    "filter" entry changed from "box" when renders began to honour it, so that references cached
    before are not mistaken for ones with the scene's filter."""
    doc = {"scene_sha256": _file_sha256(scene_file), "resolution": list(resolution),
           "integrator": reference["integrator"], "spp": reference["spp"], "seed": reference["seed"],
           "params": reference["params"], "filter": "scene"}
    return hashlib.sha256(json.dumps(doc, sort_keys=True, default=str).encode()).hexdigest()


def describe_reference(info: Dict[str, Any]) -> str:
    """One line for tables and reports: the file's name, or the settings it was rendered with."""
    if info.get("source") == "file":
        return os.path.basename(info["image"])
    return f"{info['integrator']} {info['spp']} spp" + (" (cached)" if info.get("cached") else "")


def estimate_noise(nf, scene, spec: Dict[str, Any], name: str, reference_image: np.ndarray,
                   log: Callable[[str], None]) -> Optional[Dict[str, Any]]:
    """Renders the independent low-spp image and returns {spp, seed, relmse, reference_relmse,
    time}, or None when the spec's noise_spp is 0."""
    ref = spec["reference"]
    n = ref["noise_spp"]
    if n <= 0:
        return None
    seed = ref["seed"] + 1  # independent of the reference (only the two are compared)
    log(f"[{name}] estimating the reference's noise: {ref['integrator']} {n} spp, seed {seed} ...")
    r = render(nf, scene, f"scene {name}, reference noise", ref["integrator"], n, seed, spec["threads"],
               ref["params"], aovs=False)
    e = compare.relative_mse(np.asarray(r.image, dtype=np.float32), reference_image)
    share = reference_relmse(e, n, ref["spp"])
    log(f"[{name}] the reference's own noise adds ~{share:.3g} to every relMSE")
    return {"spp": n, "seed": seed, "relmse": e, "reference_relmse": share,
            "time": r.stats.get("phases", {}).get("total")}


def _cached(path: str, meta_path: str, w: int, h: int) -> Tuple[Optional[np.ndarray], Dict[str, Any]]:
    img = compare.read_image(path)
    if img.shape[:2] != (h, w):
        return None, {}
    meta: Dict[str, Any] = {}
    if os.path.isfile(meta_path):
        with open(meta_path, encoding="utf-8") as f:
            meta = json.load(f)
    return img, meta


def get_reference(nf, spec: Dict[str, Any], s: Dict[str, Any], scene, cache_dir: Optional[str], refresh: bool,
                  log: Callable[[str], None]) -> Tuple[np.ndarray, Dict[str, Any]]:
    """The scene's reference image and a description (source, cache file, key, time, noise)."""
    w, h = scene.resolution
    if s["reference"]:
        img = compare.read_image(s["reference"])
        if img.shape[:2] != (h, w):
            raise BenchError(f"scene {s['name']}: reference {s['reference']} is {img.shape[1]}x{img.shape[0]}, "
                             f"the scene renders {w}x{h}")
        return img, {"source": "file", "image": s["reference"], "noise": None}
    ref = spec["reference"]
    key = reference_key(s["file"], (w, h), ref)
    info: Dict[str, Any] = {"source": "render", "key": key, "integrator": ref["integrator"], "spp": ref["spp"],
                            "seed": ref["seed"], "params": ref["params"]}
    path = meta_path = None
    if cache_dir:
        os.makedirs(cache_dir, exist_ok=True)
        path = os.path.join(cache_dir, f"{slug(s['name'])}-{w}x{h}-{key[:16]}.exr")
        meta_path = path[:-4] + ".json"
        info["image"] = path
        if os.path.isfile(path) and not refresh:
            img, meta = _cached(path, meta_path, w, h)
            if img is not None:
                info.update(cached=True, time=meta.get("time"))
                log(f"[{s['name']}] reference from cache {path}")
                noise = meta.get("noise")
                if ref["noise_spp"] > 0 and (not noise or noise.get("spp") != ref["noise_spp"]):
                    noise = estimate_noise(nf, scene, spec, s["name"], img, log)
                    if os.path.isfile(meta_path):
                        write_json(meta_path, dict(meta, noise=noise))
                info["noise"] = noise if ref["noise_spp"] > 0 else None
                return img, info
    log(f"[{s['name']}] rendering the reference: {ref['integrator']} {ref['spp']} spp, {w}x{h} ...")
    t0 = time.perf_counter()
    r = render(nf, scene, f"scene {s['name']}, reference", ref["integrator"], ref["spp"], ref["seed"],
               spec["threads"], ref["params"])
    img = np.asarray(r.image, dtype=np.float32)
    info.update(cached=False, time=r.stats.get("phases", {}).get("total", time.perf_counter() - t0))
    meta = {"scene": s["file"], "resolution": [w, h], **{k: info[k] for k in (
        "key", "integrator", "spp", "seed", "params", "time")}, "stats": finite_stats(r.stats)}
    if path:
        nf.write_image(path, img)
        write_json(meta_path, meta)
    log(f"[{s['name']}] reference done in {info['time']:.3g} s")
    info["noise"] = estimate_noise(nf, scene, spec, s["name"], img, log)
    if path and info["noise"]:
        write_json(meta_path, dict(meta, noise=info["noise"]))
    return img, info
