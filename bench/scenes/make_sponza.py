#!/usr/bin/env python3
"""Writes the bench scene `sponza`: Dabrovic's Sponza atrium (../shared/scenes/sponza-dabrovic/
sponza.obj.xz, 66k triangles, Y up, x within +-17.4, z within +-7.8, no materials) with one
uniform albedo, lit by a sun through the open roof (it lights one side of the colonnade and a
strip of the floor; the rest is indirect) and a dim sky, seen from a camera inside the atrium on
the ground floor looking along it. Usage: make_sponza.py OUT_DIR   (writes OUT_DIR/sponza.json;
the mesh is referenced where it is)"""
import json

from scene_writer import ROOT, parse_command_line, shared_scene_file

args, out = parse_command_line(__doc__)
sponza_file = shared_scene_file("sponza-dabrovic/sponza.obj.xz")

scene = {
    "camera": {"origin": [-11.0, 2.2, 0.6], "target": [4.0, 4.8, -0.6], "up": [0, 1, 0], "fov": 62,
               "resolution": [640, 480]},
    "materials": {"stone": {"albedo": [0.68, 0.64, 0.58]}},
    "shapes": [{"type": "mesh", "name": "sponza", "file": str(sponza_file), "material": "stone"}],
    # About 72 degrees above the horizon, from the +z side and a little along the atrium.
    "lights": [{"type": "directional", "direction": [0.12, -0.95, -0.28], "irradiance": [9.0, 8.3, 7.2],
                "angular_diameter": 0.53}],
    "environment": {"radiance": [0.08, 0.1, 0.14]},
    "render": {"spp": 4, "integrator": "radiance_cache"},
}
(out / "sponza.json").write_text(json.dumps(scene, indent=1) + "\n")
print(f"wrote {out / 'sponza.json'}")
