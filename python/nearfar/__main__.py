"""``nearfar TOOL ...`` (the console command that ``pip install`` makes) and ``python -m nearfar
TOOL ...``: the whole command line, from Python. ``render``, ``info`` and ``convert`` are the C++
CLI's (which hands ``compare``, ``bench`` and a distributed ``render`` over to this module); each
tool's command line is in nearfar.cli.

    nearfar render SCENE -o OUT [--integrator NAME] [--spp N] ... [--workers N | --scheduler ADDR]
    nearfar info SCENE [--json]
    nearfar convert IN.pbrt OUT.json
    nearfar compare --reference REF.exr A.exr B.exr [--json] [--report out.html]
    nearfar bench SPEC.json [-o DIR] [--cache DIR] [--refresh-reference] [--json]
    nearfar report RESULTS.json [-o report.html]

Exit codes: 0; 1 on an error (one line on stderr); 2 on a usage error or a missing optional
dependency (the line names the ``pip install`` to run); 130 when interrupted.
"""

from __future__ import annotations

import argparse
import sys
from typing import List, Optional


def main(argv: Optional[List[str]] = None) -> int:
    from .bench import BenchError
    from .cli import bench, compare, convert, info, render, report
    from .compare import CompareError
    from .extras import MissingExtra
    from ._nearfar import Error

    tools = {
        "render": (render, "render a scene to image files (locally or on a Dask cluster)"),
        "info": (info, "print what a scene file contains"),
        "convert": (convert, "convert a pbrt-v4 or glTF scene to the native JSON format"),
        "compare": (compare, "error metrics (relMSE, RMSE, SSIM, FLIP) of images vs a reference"),
        "bench": (bench, "render a spec's scenes x settings, write results.json and report.html"),
        "report": (report, "rebuild report.html from a bench's results.json"),
    }
    p = argparse.ArgumentParser(prog="nearfar", description="nearfar: diffuse global illumination by irradiance "
                                                            "decomposition (Arikan et al. 2005)")
    sub = p.add_subparsers(dest="tool", metavar="TOOL", required=True)
    for name, (module, short_help) in tools.items():
        module.add_arguments(sub.add_parser(name, help=short_help, description=module.DESCRIPTION))
    args = p.parse_args(argv)
    try:
        return tools[args.tool][0].run(args)
    except MissingExtra as e:
        print(f"error: {e}", file=sys.stderr)
        return MissingExtra.exit_code
    except (CompareError, BenchError, Error, ValueError, OSError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
