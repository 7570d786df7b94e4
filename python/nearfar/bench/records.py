"""Where a cache method put its records, as an image-sized mask for the report.

The cache integrators report every record's position in their render statistics
("radiance_cache.record_positions", "irradiance_cache.record_positions": flat x, y, z); they are
projected through the scene's camera and kept where the render's depth AOV shows that the
record's surface is what the pixel sees. A render AOV whose name contains "record" ((H, W) or
(H, W, 3), > 0 where a record is) is used as it is.
"""

from __future__ import annotations

from typing import Any, Dict, Optional, Tuple

import numpy as np

from .scenes import PinholeCamera

POSITIONS_SUFFIX = ".record_positions"
# A record is visible at its pixel when its distance from the camera matches the depth AOV there
# within this fraction of the distance plus this many pixel footprints (records sit on surfaces;
# the depth is a pixel's mean over its samples, which blurs silhouettes).
DEPTH_TOLERANCE = 0.02
DEPTH_TOLERANCE_PIXELS = 3.0


def records_aov(aovs: Dict[str, Any]) -> Tuple[Optional[str], Optional[np.ndarray]]:
    """The first AOV (by name) whose name contains "record", or (None, None)."""
    for name in sorted(aovs):
        if "record" in name.lower():
            return name, np.asarray(aovs[name])
    return None, None


def record_positions(stats: Dict[str, Any]) -> Tuple[Optional[str], Optional[np.ndarray]]:
    """(stats key, (N, 3) positions) of the first "*.record_positions" entry, or (None, None)."""
    for key in sorted(stats):
        if key.endswith(POSITIONS_SUFFIX):
            return key, np.asarray(stats[key], dtype=np.float64).reshape(-1, 3)
    return None, None


def visible_records_mask(positions: np.ndarray, camera: PinholeCamera, depth: Any) -> np.ndarray:
    """(H, W) float32: how many of the positions each pixel sees (0 where none)."""
    h, w = camera.height, camera.width
    mask = np.zeros((h, w), np.float32)
    x, y, dist = camera.project(positions)
    inside = np.isfinite(x) & np.isfinite(y) & (x >= 0) & (x < w) & (y >= 0) & (y < h)
    ix = np.floor(x[inside]).astype(np.int64)
    iy = np.floor(y[inside]).astype(np.int64)
    seen = np.asarray(depth, np.float64).reshape(h, w)[iy, ix]
    d = dist[inside]
    tolerance = d * (DEPTH_TOLERANCE + DEPTH_TOLERANCE_PIXELS * camera.pixel_angle())
    visible = np.abs(seen - d) <= tolerance
    np.add.at(mask, (iy[visible], ix[visible]), 1.0)
    return mask


def records_of_render(result, camera: Optional[PinholeCamera]) -> Tuple[Optional[str], Optional[np.ndarray]]:
    """(description, mask) of a render's records: its records AOV, else its reported positions
    seen through ``camera`` (needs the depth AOV; without either the mask is None and the
    description says why); (None, None) when it has neither."""
    name, mask = records_aov(result.aovs)
    if mask is not None:
        return name, mask
    key, positions = record_positions(result.stats)
    if positions is None:
        return None, None
    if camera is None or "depth" not in result.aovs:
        return f"{key}: not drawn (needs a JSON scene's camera and the depth AOV)", None
    mask = visible_records_mask(positions, camera, result.aovs["depth"])
    return f"{key}: {int(mask.sum())} of {len(positions)} records visible", mask
