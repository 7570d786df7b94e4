"""The scenes of bench/paper_claim.py: each name's scene file, written (or converted) into
OUT/scenes on first use by the writers in bench/scenes/, and loading one at a resolution.

  default        data/default: a sunlit room with the Stanford bunny (69k triangles)
  displaced      the same room with a displaced floor of 720k triangles (make_displaced.py)
  displaced_3m   the same floor tessellated into ~3.0M triangles (--grid 1225)
  displaced_10m  ... into ~10.0M triangles (--grid 2236; about 4.5 GB to render)
  breakfast      Bitterli's Breakfast Room (../shared, converted from pbrt-v4 by `nearfar convert`)
  sponza         Dabrovic's Sponza atrium lit by a sun through the roof (make_sponza.py)
  dragon_room    the default room with the scanned dragon instead of the bunny (make_dragon_room.py)
"""
from __future__ import annotations

import pathlib
import subprocess
import sys

import nearfar
from nearfar import jsonc

ROOT = pathlib.Path(__file__).resolve().parents[1]
WRITERS = ROOT / "bench/scenes"
# name: (writer, its extra arguments, the JSON file it writes)
WRITTEN = {
    "displaced": ("make_displaced.py", [], "displaced.json"),
    "displaced_3m": ("make_displaced.py", ["--grid", "1225", "--name", "displaced_3m"], "displaced_3m.json"),
    "displaced_10m": ("make_displaced.py", ["--grid", "2236", "--name", "displaced_10m"], "displaced_10m.json"),
    "sponza": ("make_sponza.py", [], "sponza.json"),
    "dragon_room": ("make_dragon_room.py", [], "dragon_room.json"),
}
NAMES = ["default", *WRITTEN, "breakfast"]


def scene_file(name: str, out: pathlib.Path, nearfar_cli: pathlib.Path) -> pathlib.Path:
    """The scene file of ``name``, written under OUT/scenes when missing; ``nearfar_cli`` converts
    the Breakfast Room."""
    if name == "default":
        return ROOT / "data/default/scene.json"
    if name in WRITTEN:
        writer, extra, file_name = WRITTEN[name]
        path = out / "scenes" / file_name
        if not path.exists():
            subprocess.run([sys.executable, str(WRITERS / writer), str(path.parent), *extra], check=True)
        return path
    if name == "breakfast":
        path = out / "scenes/breakfast/breakfast.json"
        if not path.exists():
            path.parent.mkdir(parents=True, exist_ok=True)
            src = ROOT.parent / "shared/scenes/breakfast-room/scene-v4.pbrt"
            subprocess.run([str(nearfar_cli), "convert", str(src), str(path)], check=True)
        return path
    raise SystemExit(f"unknown scene '{name}'; expected one of {', '.join(NAMES)}")


def load_at(path: pathlib.Path, width: int, height: int):
    """The scene at ``width`` x ``height``, without what its ``render`` block asks of a render
    (the Breakfast Room's pbrt file: a tent filter, maxdepth 8): the bench renders every method
    and every reference with a box filter and each integrator's own depth, so that the path
    references converge and all share one pixel filter (the cached references were made so)."""
    d = jsonc.load(path)  # convert writes its warnings as // comments, which json rejects
    d["camera"]["resolution"] = [width, height]
    for key in ("filter", "max_depth", "crop"):
        d.get("render", {}).pop(key, None)
    return nearfar.load_dict(d, base_dir=str(path.parent))
