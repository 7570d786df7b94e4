"""``nearfar info SCENE [--json]``: what a scene file contains (as the C++ ``nearfar info``)."""

from __future__ import annotations

import argparse
import json

DESCRIPTION = "print what a scene file contains"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("scene", help="scene file")
    p.add_argument("--json", action="store_true", help="print JSON")


def run(args: argparse.Namespace) -> int:
    import nearfar
    scene = nearfar.load(args.scene)
    info = scene.info
    if args.json:
        print(json.dumps(info, indent=2))
        return 0
    b, l = info["bounds"], info["lights"]
    w, h = scene.resolution
    g = lambda v: f"{v:g}"
    print(f"scene:        {args.scene}")
    print(f"triangles:    {scene.triangle_count} ({info['vertices']} vertices, {info['shapes']} shapes)")
    print(f"materials:    {info['materials']} ({info['textures']} textures)")
    print(f"lights:       {l['area']} area, {l['directional']} directional, {l['point']} point, "
          f"{l['environment']} environment")
    print(f"bounds:       [{', '.join(map(g, b['lower']))}] - [{', '.join(map(g, b['upper']))}]")
    print(f"camera:       {w}x{h}")
    print(f"memory:       {info['memory_bytes'] / 1048576.0:.1f} MiB (geometry, textures, BVH)")
    print(f"load:         {info['load_seconds']:.3f} s, BVH build {info['bvh_build_seconds']:.3f} s")
    return 0
