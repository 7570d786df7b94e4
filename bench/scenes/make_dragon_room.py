#!/usr/bin/env python3
"""Writes the bench scene `dragon_room`: the default room (data/default) with its bunny replaced by
the scanned Stanford dragon (../shared/scenes/scanned/dragon/dragon.obj.xz, 100k triangles, Y up,
base at y = 0, x within +-7) standing on the floor, about 1.1 m long, at the edge of the sunlit patch
the low sun throws through the window (the dragon shadows itself and the floor). Usage:
make_dragon_room.py OUT_DIR   (writes OUT_DIR/dragon_room.json; the mesh is referenced where it is)"""
import json

from scene_writer import ROOT, parse_command_line, shared_scene_file

args, out = parse_command_line(__doc__)
dragon_file = shared_scene_file("scanned/dragon/dragon.obj.xz")

scene = json.loads((ROOT / "data/default/scene.json").read_text())
scene["materials"]["dragon"] = {"albedo": [0.72, 0.7, 0.66]}
# Scale 0.08: 1.13 m x 0.80 m x 0.50 m. The sun enters through the window in the x = -2 wall and lights
# the floor for x in about [-0.5, 1.3], z in [-1.4, 0.4]; the dragon straddles the patch's near edge.
dragon = {"type": "mesh", "name": "dragon", "file": str(dragon_file), "material": "dragon",
          "transform": [{"scale": 0.08}, {"rotate": [-35, 0, 1, 0]}, {"translate": [-0.45, 0.0, -0.75]}]}
scene["shapes"] = [s for s in scene["shapes"] if s.get("name") != "bunny"] + [dragon]
(out / "dragon_room.json").write_text(json.dumps(scene, indent=1) + "\n")
print(f"wrote {out / 'dragon_room.json'}")
