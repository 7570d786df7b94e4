"""``nearfar convert IN OUT.json``: a pbrt-v4 or glTF scene as a native JSON scene (as the C++
``nearfar convert``)."""

from __future__ import annotations

import argparse
import sys

DESCRIPTION = "convert a pbrt-v4 or glTF scene to the native JSON format"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("input", help="scene file (.pbrt, .gltf, .glb, .json)")
    p.add_argument("output", help="output JSON; meshes go to binary PLY files in <output stem>_meshes/")
    p.add_argument("-q", "--quiet", action="store_true", help="no summary")


def run(args: argparse.Namespace) -> int:
    from .. import _nearfar
    r = _nearfar.convert_scene(args.input, args.output)
    for w in r["warnings"]:
        print(f"warning: {w}", file=sys.stderr)
    if not args.quiet:
        print(f"wrote {args.output}: {r['shapes']} shapes, {r['triangles']} triangles, {r['mesh_files']} mesh "
              f"files in {r['mesh_dir']}", file=sys.stderr)
    return 0
