"""Students' names as they arrive (any bytes, from an LMS zip) made safe for each place they go.

``printable`` for the console and the feedback (escape codes and other control characters
shown as ``\\x1b``, undecodable bytes as ``\\xff``), ``csv_safe`` for a spreadsheet (no formula:
a leading ``= + - @`` or tab is quoted with ``'``), ``file_safe`` for a file name.
"""

from __future__ import annotations

import hashlib
import os
import re
import unicodedata

__all__ = ["display_name", "printable", "csv_safe", "file_safe"]

_FORMULA = ("=", "+", "-", "@", "\t", "\r", "\n", "|")


def display_name(raw: str) -> str:
    """A folder entry's name (``os.listdir`` text, possibly with undecodable bytes) as text."""
    return printable(os.fsencode(raw).decode("utf-8", "backslashreplace"))


def printable(text) -> str:
    """``text`` with every control or format character (ANSI escapes, bidi overrides) escaped."""
    out = []
    for char in str(text):
        if unicodedata.category(char) in ("Cc", "Cf", "Cs", "Zl", "Zp") and char != " ":
            code = ord(char)
            out.append(f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}")
        else:
            out.append(char)
    return "".join(out)


def csv_safe(text) -> str:
    """``text`` for a CSV cell a spreadsheet will not run as a formula."""
    text = printable(text)
    return "'" + text if text.startswith(_FORMULA) else text


def file_safe(name: str) -> str:
    """A file name for ``name``: letters, digits, ``_.-``; a short hash keeps distinct names apart."""
    safe = re.sub(r"[^A-Za-z0-9_.-]", "_", name)[:80].lstrip(".") or "_"
    if safe != name:
        safe += "-" + hashlib.sha256(name.encode("utf-8", "surrogatepass")).hexdigest()[:8]
    return safe
