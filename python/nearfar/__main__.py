"""``python -m nearfar TOOL ...``: the Python tools (the C++ CLI's ``nearfar compare`` and
``nearfar bench`` run these); each tool's command line is in nearfar.cli.

    python -m nearfar compare --reference REF.exr A.exr B.exr [--json] [--report out.html]
    python -m nearfar bench SPEC.json [-o DIR] [--cache DIR] [--refresh-reference] [--json]
    python -m nearfar report RESULTS.json [-o report.html]
"""

from __future__ import annotations

import argparse
import sys
from typing import List, Optional


def main(argv: Optional[List[str]] = None) -> int:
    from .bench import BenchError
    from .cli import bench, compare, report
    from .compare import CompareError

    tools = {
        "compare": (compare, "error metrics (relMSE, RMSE, SSIM, FLIP) of images vs a reference"),
        "bench": (bench, "render a spec's scenes x settings, write results.json and report.html"),
        "report": (report, "rebuild report.html from a bench's results.json"),
    }
    p = argparse.ArgumentParser(prog="nearfar", description="nearfar's comparison and benchmark tools")
    sub = p.add_subparsers(dest="tool", metavar="TOOL", required=True)
    for name, (module, short_help) in tools.items():
        module.add_arguments(sub.add_parser(name, help=short_help, description=module.DESCRIPTION))
    args = p.parse_args(argv)
    try:
        return tools[args.tool][0].run(args)
    except (CompareError, BenchError, OSError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
