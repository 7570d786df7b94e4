"""Loading a spec's scene, with its resolution override, and its camera for projecting points.

JSON scenes are read with nearfar's commented-JSON reader (``nearfar convert`` writes comments);
other formats go to ``nearfar.load`` whole. The camera is known only for JSON scenes: the
compiled module does not expose it.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Any, Dict, Optional, Tuple

import numpy as np

from .. import jsonc
from .errors import BenchError


@dataclass
class PinholeCamera:
    """The JSON scene format's camera (docs/scene-format.md): a pinhole at ``origin`` looking at
    ``target``, vertical field of view ``fov_y`` in degrees, ``width`` x ``height`` pixels. The
    same frame as src/nearfar/scene/camera.cpp: right = forward x up, film y grows down."""
    origin: np.ndarray
    target: np.ndarray
    up: np.ndarray
    fov_y: float
    width: int
    height: int

    @classmethod
    def from_json(cls, camera: Dict[str, Any]) -> "PinholeCamera":
        # Defaults as in CameraDescription (scene_description.h).
        res = camera.get("resolution", [640, 480])
        return cls(np.asarray(camera["origin"], np.float64), np.asarray(camera["target"], np.float64),
                   np.asarray(camera.get("up", [0, 1, 0]), np.float64), float(camera.get("fov", 40)),
                   int(res[0]), int(res[1]))

    def project(self, points: Any) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """World points (N, 3) to continuous film coordinates (x, y), (0, 0) the top-left corner,
        and their distance from the pinhole; points behind the camera get NaN coordinates."""
        p = np.asarray(points, np.float64).reshape(-1, 3)
        forward = (self.target - self.origin) / np.linalg.norm(self.target - self.origin)
        right = np.cross(forward, self.up)
        right /= np.linalg.norm(right)
        up = np.cross(right, forward)
        d = p - self.origin
        z = d @ forward
        with np.errstate(divide="ignore", invalid="ignore"):
            z = np.where(z > 0, z, np.nan)
            tan_half = math.tan(0.5 * math.radians(self.fov_y))
            aspect = self.width / self.height
            x = ((d @ right) / (z * tan_half * aspect) + 1.0) * 0.5 * self.width
            y = (1.0 - (d @ up) / (z * tan_half)) * 0.5 * self.height
        return x, y, np.linalg.norm(d, axis=1)

    def pixel_angle(self) -> float:
        """The angle one pixel subtends at the image centre, radians."""
        return 2.0 * math.tan(0.5 * math.radians(self.fov_y)) / self.height


def load_scene(nf, s: Dict[str, Any]) -> Tuple[Any, Optional[PinholeCamera]]:
    """The built scene and, for JSON scenes, its camera (at the spec's resolution)."""
    is_json = s["file"].lower().endswith(".json")
    if s["resolution"] is None:
        scene = nf.load(s["file"])  # errors name the file and line
        doc = _read_json(s["file"]) if is_json else None
    else:
        doc = _read_json(s["file"])
        if doc is None:
            raise BenchError(f"{s['file']}: a resolution override needs a JSON scene with a top-level object")
        doc.setdefault("camera", {})["resolution"] = list(s["resolution"])
        scene = nf.load_dict(doc, base_dir=os.path.dirname(s["file"]))
    camera = doc.get("camera") if doc is not None else None
    if not isinstance(camera, dict) or "origin" not in camera or "target" not in camera:
        return scene, None
    return scene, PinholeCamera.from_json(dict(camera, resolution=list(scene.resolution)))


def _read_json(path: str) -> Optional[Dict[str, Any]]:
    try:
        doc = jsonc.load(path)
    except jsonc.JsonError as e:
        raise BenchError(str(e)) from e
    return doc if isinstance(doc, dict) else None
