"""What the bench writes to disk: file names from labels, and JSON files written whole (to a
temporary file, then renamed) so that an interrupted bench never leaves half a results.json."""

from __future__ import annotations

import json
import math
import os
import re
from typing import Any

import numpy as np

RESULTS_FORMAT = 1


def slug(text: str) -> str:
    """A file-name-safe form of a scene, method or setting name."""
    return re.sub(r"[^A-Za-z0-9._-]+", "_", str(text)).strip("_") or "x"


def json_default(v: Any) -> Any:
    """json.dump fallback: NumPy scalars and arrays, tuples."""
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, tuple):
        return list(v)
    raise TypeError(f"cannot store {type(v).__name__} in results.json")


def write_json(path: str, doc: Any) -> None:
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(doc, f, indent=1, allow_nan=False, default=json_default)
        f.write("\n")
    os.replace(tmp, path)


def finite_stats(obj: Any) -> Any:
    """Stats with NaN/inf replaced by None (JSON has neither)."""
    if isinstance(obj, dict):
        return {k: finite_stats(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [finite_stats(v) for v in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj
