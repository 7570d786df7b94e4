"""``nearfar render SCENE -o OUT ...``: the C++ command line's render, from Python, plus a render
on a Dask cluster: ``--workers N`` (a LocalCluster of N processes) or ``--scheduler ADDRESS`` (a
running ``dask scheduler``). The C++ ``nearfar render`` hands itself over to this module when given
either option. The options are the C++ CLI's (apps/nearfar_main.cpp; tests/python/test_cli.py
checks that both accept the same ones); the output files, the statistics and the exit codes
(0, 1 on errors, 130 when interrupted) are the same too.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import sys
from typing import Dict, List

DESCRIPTION = "render a scene to image files (locally, or on a Dask cluster with --workers / --scheduler)"


def _integrator_help() -> str:
    from .. import _nearfar
    return "final-gather method: " + ", ".join(_nearfar.integrators()) + \
        " (default: the scene's render.integrator, else path)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("scene", help="scene file (.json, .pbrt, .gltf, .glb)")
    p.add_argument("-o", "--output", action="append", required=True, metavar="OUT",
                   help="output image (.exr with AOVs, .pfm, .png); repeat for several")
    p.add_argument("-i", "--integrator", default="", help=_integrator_help())
    p.add_argument("--spp", type=int, default=0, help="samples per pixel (default: the scene's render.spp)")
    p.add_argument("--seed", type=int, default=0, help="random seed; the same seed gives the same image at any "
                                                        "thread or worker count")
    p.add_argument("--threads", type=int, default=0, help="threads (0: all cores; with --workers: per worker, "
                                                           "default the cores shared out)")
    p.add_argument("--crop", default="", help="render only the window x0,y0,x1,y1 (pixels; x1, y1 exclusive)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="integrator parameter key=value (repeatable), e.g. --set max_depth=8")
    p.add_argument("--filter", default="", help="pixel filter: box, tent, gaussian, mitchell or lanczos (default: the "
                                                 "scene's, else box)")
    p.add_argument("--filter-radius", type=float, default=0.5, help="pixel filter radius in pixels")
    p.add_argument("--exposure", type=float, default=0.0, help="exposure in stops for PNG output")
    p.add_argument("--no-aovs", action="store_true", help="do not compute the albedo, normal and depth AOVs")
    p.add_argument("--stats-json", default="", help="write the render statistics to this JSON file")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar or statistics")
    p.add_argument("--max-memory", type=float, default=0.0, metavar="GB",
                   help="memory limit in GB for images, textures and decompressed files (sets NEARFAR_MAX_MEMORY_GB "
                        "for this process and a LocalCluster's workers); default: NEARFAR_MAX_MEMORY_GB, else 3/4 of RAM")
    g = p.add_argument_group("distributed (pip install 'nearfar[distributed]')")
    g.add_argument("--workers", type=int, default=0, metavar="N",
                   help="render on a local Dask cluster of N worker processes")
    g.add_argument("--scheduler", default="", metavar="ADDRESS",
                   help="render on the Dask cluster of a running scheduler, e.g. tcp://host:8786")
    g.add_argument("--shared-path", default="", metavar="PATH",
                   help="the scene file's path on the workers (a shared file system): nothing is shipped")
    g.add_argument("--tasks-per-worker", type=int, default=4, metavar="K",
                   help="row bands (and record chunks) per worker (default 4)")


def _parse_crop(text: str):
    parts = text.split(",")
    try:
        if len(parts) != 4:
            raise ValueError
        return tuple(int(v) for v in parts)
    except ValueError:
        raise ValueError(f"--crop: expected x0,y0,x1,y1 (four integers, pixels, x1 and y1 exclusive), got '{text}'")


def _parse_sets(sets: List[str]) -> Dict[str, object]:
    """--set key=value, as the C++ CLI reads them (util/params.h parse_key_values): the value is
    JSON when it parses as JSON, else a string."""
    out: Dict[str, object] = {}
    for item in sets:
        key, eq, value = item.partition("=")
        if not eq or not key:
            raise ValueError(f"--set: expected key=value, got '{item}'")
        try:
            out[key] = json.loads(value)
        except json.JSONDecodeError:
            out[key] = value
    return out


def _log(message: str) -> None:
    print(message, file=sys.stderr)


def _interrupt(signum, frame):
    raise KeyboardInterrupt


def run(args: argparse.Namespace) -> int:
    import nearfar
    from .. import _nearfar

    # As the C++ CLI: Ctrl-C and SIGTERM stop the render and keep what finished, even when the
    # shell started us with SIGINT ignored (a background job).
    signal.signal(signal.SIGINT, _interrupt)
    signal.signal(signal.SIGTERM, _interrupt)

    if not os.path.isfile(args.scene):
        raise ValueError(f"scene: file does not exist: {args.scene}")
    if args.spp < 0 or args.threads < 0 or args.seed < 0:
        raise ValueError("--spp, --threads and --seed must be >= 0")
    if args.workers < 0:
        raise ValueError(f"--workers must be >= 1, got {args.workers}")
    if args.workers and args.scheduler:
        raise ValueError("--workers and --scheduler exclude each other")
    distributed = bool(args.workers or args.scheduler)
    if args.shared_path and not distributed:
        raise ValueError("--shared-path needs --workers or --scheduler")
    if args.max_memory < 0:
        raise ValueError(f"--max-memory must be > 0, got {args.max_memory:g}")
    if args.max_memory > 0:
        os.environ["NEARFAR_MAX_MEMORY_GB"] = f"{args.max_memory:g}"
    params = _parse_sets(args.set)
    spp = args.spp if args.spp > 0 else None
    integrator = args.integrator or None

    if distributed:
        from .. import distributed as dist
        dist.require_dask("nearfar render --workers/--scheduler")
    scene = nearfar.load(args.scene)
    # What the command line leaves unset comes from the scene file, as in the C++ CLI
    # (apps/nearfar_main.cpp) and the API (render_defaults.py): pbrt's cropwindow, PixelFilter and
    # maxdepth. A --filter-radius without --filter keeps the scene's filter, as in the C++ CLI.
    from ..render_defaults import resolve
    given_filter = args.filter or None
    given_radius = args.filter_radius if given_filter or scene.render_defaults["filter"] is None else None
    r = resolve(scene, integrator, _parse_crop(args.crop) if args.crop else None, given_filter, given_radius,
                None, params)
    crop, filter_name, filter_radius, filter_sigma, params = r.crop, r.filter, r.filter_radius, r.filter_sigma, r.params
    name = integrator or scene.default_integrator
    if not args.quiet:
        probe = _nearfar.RenderJob(scene, integrator, spp, args.seed, 1, crop, filter_name, filter_radius,
                                   not args.no_aovs, json.dumps(params), filter_sigma)
        where = (f", {args.workers} local workers" if args.workers else
                 f", scheduler {args.scheduler}" if args.scheduler else "")
        w, h = scene.resolution
        _log(f"nearfar: {args.scene}: {scene.triangle_count} triangles, {w}x{h}, {probe.spp} spp, integrator "
             f"{name} {json.dumps(probe.integrator_settings, separators=(',', ':'))}{where}")

    if distributed:
        client, cluster = dist.connect(workers=args.workers or None, scheduler=args.scheduler or None)
        try:
            threads = dist.local_threads(args.workers, args.threads) if args.workers else args.threads
            from ..distributed.graph import render as render_on
            result = render_on(args.scene, client, integrator=integrator, spp=spp, seed=args.seed, threads=threads,
                               crop=crop, filter=filter_name, filter_radius=filter_radius,
                               filter_sigma=filter_sigma, aovs=not args.no_aovs, params=params, shared_path=args.shared_path or None,
                               tasks_per_worker=args.tasks_per_worker, progress=not args.quiet,
                               keep_on_interrupt=True)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    else:
        from ..distributed.graph import _Progress
        bar = _Progress("rendering", not args.quiet)
        result = _nearfar.render(scene, integrator, spp, args.seed, args.threads, crop, filter_name,
                                 filter_radius, not args.no_aovs, json.dumps(params),
                                 progress=bar.update, keep_on_interrupt=True, filter_sigma=filter_sigma)
        bar.finish()

    for out in args.output:
        result.write(out, args.exposure)
        if not args.quiet:
            _log(f"wrote {out}")
    if args.stats_json:
        try:
            with open(args.stats_json, "w") as f:
                f.write(json.dumps(result.stats, indent=2))
        except OSError as e:
            raise OSError(f"{args.stats_json}: cannot write statistics file ({e.strerror})")
    if not args.quiet:
        sys.stderr.write("statistics:\n" + _nearfar.format_stats(json.dumps(result.stats)))
    if result.cancelled:
        _log(f"warning: interrupted: {result.pixels_done} of {result.pixels_total} pixels finished; "
             "unfinished pixels are black in the output")
        return 130
    return 0
