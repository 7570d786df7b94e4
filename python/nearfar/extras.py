"""Optional dependencies ("extras") of the package, imported only by the tools that need them.

``require(module, extra, tool)`` imports ``module`` or raises ``MissingExtra``, whose message is
the one line a user needs: which ``pip install`` to run. The command line prints it and exits 2
(no traceback).
"""

from __future__ import annotations

import importlib
from types import ModuleType

# extra name -> what it brings, for messages
EXTRAS = {
    "tools": "flip-evaluator (FLIP in nearfar compare and bench)",
    "distributed": "dask and distributed (nearfar render --workers / --scheduler)",
}


class MissingExtra(ImportError):
    """An optional dependency is not installed; str() is the one-line fix."""

    exit_code = 2


def require(module: str, extra: str, tool: str) -> ModuleType:
    try:
        return importlib.import_module(module)
    except ImportError as e:
        raise MissingExtra(
            f"{tool} needs the '{module.split('.')[0]}' package, which is not installed: "
            f"pip install 'nearfar[{extra}]'") from e
