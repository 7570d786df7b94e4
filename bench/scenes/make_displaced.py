#!/usr/bin/env python3
"""Writes the bench scene `displaced`: the default room (data/default) with its floor replaced by a
finely displaced surface (a GRID x GRID grid of 2 GRID^2 triangles, bumps a few centimetres high),
lit mostly indirectly by the same low sun through the window. The surface is the same at every
grid size (only its tessellation changes), so `--grid` scales the triangle count alone: 600 (the
default, 720k triangles), 1225 (~3M), 2236 (~10M).

Usage: make_displaced.py OUT_DIR [--grid N] [--name NAME]   (writes OUT_DIR/NAME.json and its PLY)"""
import json

import numpy as np

from scene_writer import ROOT as root, parse_command_line


def add_options(ap):
    ap.add_argument("--grid", type=int, default=600, help="grid cells per side (2 N^2 triangles; default 600)")
    ap.add_argument("--name", default="displaced", help="scene name: NAME.json and NAME_floor.ply (default displaced)")


args, out = parse_command_line(__doc__, add_options)
scene = json.loads((root / "data/default/scene.json").read_text())

n = args.grid
W, D = 2.0, 2.0
xs = np.linspace(-W, W, n + 1, dtype=np.float64)
zs = np.linspace(-D, D, n + 1, dtype=np.float64)
X, Z = np.meshgrid(xs, zs)
rng = np.random.default_rng(7)
height = 0.03 * (np.sin(9 * X) * np.cos(7 * Z)) + 0.015 * np.sin(31 * X + 3 * np.sin(17 * Z))
for _ in range(40):  # a few round bumps
    cx, cz, r = rng.uniform(-1.8, 1.8), rng.uniform(-1.8, 1.8), rng.uniform(0.05, 0.25)
    height += 0.5 * r * np.exp(-((X - cx) ** 2 + (Z - cz) ** 2) / (r * r))
Y = height - height.min() + 1e-3
verts = np.stack([X, Y, Z], axis=-1).reshape(-1, 3).astype("<f4")
i = np.arange(n)[None, :] + (n + 1) * np.arange(n)[:, None]
a, b, c, d = i, i + 1, i + n + 2, i + n + 1
# Counter-clockwise seen from above (+y): a, d, c and a, c, b.
tris = np.concatenate([np.stack([a, d, c], -1).reshape(-1, 3), np.stack([a, c, b], -1).reshape(-1, 3)])
# The default scene's file name is kept so that existing displaced.json files stay valid.
ply_name = "displaced_floor.ply" if args.name == "displaced" else f"{args.name}_floor.ply"
with open(out / ply_name, "wb") as f:
    f.write(f"ply\nformat binary_little_endian 1.0\nelement vertex {len(verts)}\n"
            "property float x\nproperty float y\nproperty float z\n"
            f"element face {len(tris)}\nproperty list uchar int vertex_indices\nend_header\n".encode())
    f.write(verts.tobytes())
    faces = np.empty(len(tris), dtype=[("n", "u1"), ("i", "<i4", 3)])
    faces["n"] = 3
    faces["i"] = tris
    f.write(faces.tobytes())

shapes = scene["shapes"]
shapes[0] = {"type": "mesh", "name": "displaced floor", "file": ply_name, "material": "floor"}
shapes[:] = [s for s in shapes if s.get("name") != "bunny"]
# The bunny's PLY lives in data/default; refer to it there.
bunny = [s for s in json.loads((root / "data/default/scene.json").read_text())["shapes"] if s.get("name") == "bunny"][0]
bunny["file"] = str(root / "data/default" / bunny["file"])
bunny["transform"][-1]["translate"][1] += float(Y.max()) * 0.5
shapes.append(bunny)
(out / f"{args.name}.json").write_text(json.dumps(scene, indent=1) + "\n")
print(f"wrote {out / (args.name + '.json')} ({len(tris)} floor triangles)")
