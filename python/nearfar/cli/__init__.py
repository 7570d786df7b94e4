"""The command lines of the Python tools, one module per tool; ``python -m nearfar TOOL`` (and the
C++ CLI's ``nearfar compare`` / ``nearfar bench``) dispatch to them. Each module has
``add_arguments(parser)``, ``run(args) -> exit code`` and ``main(argv)``. They sit above the
libraries they drive (compare, report, bench), which never import them."""

import argparse
from typing import Callable, List, Optional


def tool_main(prog: str, description: str, add_arguments: Callable[[argparse.ArgumentParser], None],
              run: Callable[[argparse.Namespace], int], argv: Optional[List[str]] = None) -> int:
    """One tool as its own program: parse ``argv`` with the tool's arguments and run it."""
    p = argparse.ArgumentParser(prog=prog, description=description)
    add_arguments(p)
    return run(p.parse_args(argv))
