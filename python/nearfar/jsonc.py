"""nearfar's JSON with comments, read the way the C++ reader reads it.

The scene reader (src/nearfar/util/json.cpp) accepts ``//`` line comments and ``/* */`` block
comments anywhere outside strings, and ``nearfar convert`` writes its warnings as ``//`` lines at
the top of the file; ``json.load`` rejects both. Every Python reader of nearfar's JSON files
(scenes, bench specs) goes through ``loads`` / ``load`` here.

Comments are blanked to spaces with their newlines kept, so the line and column of a syntax
error are those of the file.
"""

from __future__ import annotations

import json
import os
import re
from typing import Any


class JsonError(ValueError):
    """Malformed JSON; the message is ``source:line:column: what``."""


# A string (escapes included) or a comment; strings are matched first so that "//" inside one
# stays text.
_TOKEN = re.compile(r'"(?:\\.|[^"\\])*"|//[^\n]*|/\*[\s\S]*?\*/')


def _blank(match: "re.Match[str]") -> str:
    text = match.group(0)
    if text.startswith('"'):
        return text
    return "".join(ch if ch == "\n" else " " for ch in text)


def strip_comments(text: str) -> str:
    """``text`` with every comment outside a string replaced by spaces (newlines kept)."""
    return _TOKEN.sub(_blank, text)


def loads(text: str, source: str = "<string>") -> Any:
    """Parses JSON that may contain comments; raises ``JsonError`` naming source, line and column."""
    try:
        return json.loads(strip_comments(text))
    except json.JSONDecodeError as e:
        raise JsonError(f"{source}:{e.lineno}:{e.colno}: {e.msg}") from e


def load(path: "str | os.PathLike[str]") -> Any:
    """Reads and parses a JSON file that may contain comments (UTF-8)."""
    path = os.fspath(path)
    with open(path, encoding="utf-8") as f:
        return loads(f.read(), path)
