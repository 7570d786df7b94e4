"""``nearfar report RESULTS.json``: rebuild a bench's report.html from its results.json."""

from __future__ import annotations

import argparse
import sys
from typing import List, Optional

from . import tool_main
from ..bench import report_from_results

DESCRIPTION = "rebuild report.html from a bench's results.json and the images next to it"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("results", help="results.json written by nearfar bench")
    p.add_argument("-o", "--output", help="HTML file (default: report.html next to results.json)")


def run(args: argparse.Namespace) -> int:
    print(f"wrote {report_from_results(args.results, args.output)}", file=sys.stderr)
    return 0


def main(argv: Optional[List[str]] = None) -> int:
    return tool_main("nearfar report", DESCRIPTION, add_arguments, run, argv)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
