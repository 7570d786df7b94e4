"""Scenes and comparisons shared by the distributed-rendering tests."""

from __future__ import annotations

import json
import os
from typing import Dict

import numpy as np

import nearfar

# Counters that are times, memory or machine facts, not results: they differ between any two
# renders. The photon atlas's filled texels, and its bytes (which count the second sides' blocks
# in use), are a per-process cache's occupancy (each worker fills its own; the values in them, and
# so the image, do not depend on it). Everything else must be equal bit for bit.
_NOT_RESULTS = ("rays_per_second", "memory.peak_resident_bytes", "threads", "photon_map.atlas_texels_filled",
                "photon_map.atlas_bytes")
# With a photon atlas, each process fills its own texels, their direct light with shadow rays
# (direct=texel, gi/photon_atlas.h): these counters then count per-process work.
_ATLAS_FILLS = ("rays.shadow", "rays.total", "irradiance_cache.prime_rays")


def write_scene(folder: str, resolution=(40, 30)) -> str:
    """A small room on disk with a mesh and a texture in a subfolder (what a worker without the
    client's file system must be shipped); returns the scene file's path."""
    assets = os.path.join(folder, "assets")
    os.makedirs(assets, exist_ok=True)
    # A textured quad standing in the room (OBJ with uvs) and a checker texture (PFM).
    with open(os.path.join(assets, "quad.obj"), "w") as f:
        f.write("v -0.5 0.0 -0.3\nv 0.5 0.0 -0.3\nv 0.5 0.9 -0.3\nv -0.5 0.9 -0.3\n"
                "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n")
    checker = np.indices((8, 8)).sum(axis=0) % 2
    tex = np.stack([0.2 + 0.6 * checker, 0.5 * np.ones_like(checker), 0.8 - 0.6 * checker], -1)
    nearfar.write_image(os.path.join(assets, "checker.pfm"), tex.astype(np.float32))
    scene = {
        "camera": {"origin": [0, 1, 0.95], "target": [0, 0.8, 0], "fov": 75, "resolution": list(resolution)},
        "materials": {"white": {"albedo": 0.7}, "red": {"albedo": [0.7, 0.15, 0.1]},
                      "checker": {"albedo_texture": "assets/checker.pfm"}},
        "shapes": [
            {"type": "box", "inward": True, "material": "white", "transform": {"translate": [0, 1, 0]}},
            {"type": "rectangle", "material": "red",
             "transform": [{"scale": 0.999}, {"rotate": [90, 0, 1, 0]}, {"translate": [-0.999, 1, 0]}]},
            {"type": "mesh", "file": "assets/quad.obj", "material": "checker"},
            {"type": "rectangle", "emission": 8,
             "transform": [{"scale": 0.3}, {"rotate": [90, 1, 0, 0]}, {"translate": [0, 1.99, 0]}]},
            {"type": "sphere", "radius": 0.3, "center": [0.4, 0.3, 0.1], "material": "white", "subdivisions": 2}],
        "render": {"spp": 2},
    }
    path = os.path.join(folder, "scene.json")
    with open(path, "w") as f:
        json.dump(scene, f, indent=1)
    return path


# Small, fast settings per integrator (photon maps and caches cut down; the tests compare, they
# do not judge quality).
SETTINGS: Dict[str, Dict[str, object]] = {
    "path": {"max_depth": 3},
    "gather": {"rays": 16, "photons": 5000},
    "radiance_cache": {"photons": 5000, "rays_per_record": 32},
    "irradiance_cache": {"photons": 5000, "rays": 32, "prime_stride": 8},
    "irradiance_cache_records": {"photons": 5000, "rays": 32, "prime_stride": 8},
    "near_field_only": {},
    "photon_view": {"photons": 5000},
}


def assert_same_render(local, remote, replicated=()) -> None:
    """Images and AOVs equal bit for bit, the same pixels done, and every result counter equal
    but those in ``replicated``: work each worker repeats for itself (e.g. near_field_only shades
    its near pieces lazily, with shadow rays, once per process that looks them up)."""
    assert remote.window == local.window
    assert remote.pixels_done == local.pixels_done == local.pixels_total
    assert not remote.cancelled
    assert remote.image.dtype == np.float32 and remote.image.shape == local.image.shape
    assert np.array_equal(remote.image.view(np.uint32), local.image.view(np.uint32))
    assert sorted(remote.aovs) == sorted(local.aovs)
    for name in local.aovs:
        assert np.array_equal(remote.aovs[name].view(np.uint32), local.aovs[name].view(np.uint32)), name
    lc, rc = local.stats["counters"], remote.stats["counters"]
    if "photon_map.atlas_texels" in lc:
        replicated = tuple(replicated) + _ATLAS_FILLS
    for key, value in lc.items():
        if key in _NOT_RESULTS or "seconds" in key or key in replicated:
            continue
        assert key in rc, key
        assert rc[key] == value, (key, rc[key], value)
    for key in ("integrator", "settings", "spp", "seed"):
        assert remote.stats[key] == local.stats[key], key
    for key in ("radiance_cache.record_positions", "irradiance_cache.record_positions",
                "irradiance_cache.records_per_pass"):
        if key in local.stats:
            assert remote.stats[key] == local.stats[key], key
