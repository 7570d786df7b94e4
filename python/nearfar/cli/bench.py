"""``nearfar bench SPEC``: render a spec's scenes x settings, write results.json and report.html
(the spec format: docs/bench.md)."""

from __future__ import annotations

import argparse
import json
import sys
from typing import List, Optional

from . import tool_main
from ..bench import BenchError, format_results, run_bench
from ..bench.errors import MissingDependency
from ..bench.results_files import json_default

DESCRIPTION = ("render scenes with sweeps of integrator settings, measure time and error against a reference, "
               "and write results.json and report.html (spec format: docs/bench.md)")


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("spec", help="bench spec (.json or .toml)")
    p.add_argument("-o", "--output", help="output directory (default: the spec's 'output', else <spec>-results)")
    p.add_argument("--cache", help="reference cache directory (default: the spec's 'cache', $NEARFAR_CACHE_DIR, "
                                   "~/.cache/nearfar/references)")
    p.add_argument("--refresh-reference", action="store_true", help="render the references again")
    p.add_argument("--no-report", action="store_true", help="write results.json only")
    p.add_argument("--json", action="store_true", help="print results.json instead of tables")


def run(args: argparse.Namespace) -> int:
    try:
        results = run_bench(args.spec, args.output, args.cache, args.refresh_reference, not args.no_report)
    except MissingDependency as e:  # an optional package the spec needs (pyoidn): one line, exit 2
        print(f"error: {e}", file=sys.stderr)
        return 2
    except BenchError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130
    if args.json:
        print(json.dumps({k: v for k, v in results.items() if k not in ("results_path", "report_path")},
                         indent=1, default=json_default))
    else:
        print(format_results(results))
    print(f"wrote {results['results_path']}" + (f" and {results['report_path']}" if "report_path" in results else ""),
          file=sys.stderr)
    return 0


def main(argv: Optional[List[str]] = None) -> int:
    return tool_main("nearfar bench", DESCRIPTION, add_arguments, run, argv)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
