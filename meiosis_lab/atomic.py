"""Write a file so that a crash or a power cut leaves either the old file or the new one, whole.

The bytes go to a temporary file in the same folder, are flushed and fsync'ed, then
``os.replace``d over the old file, and the folder is fsync'ed so the rename itself is durable.
Calibrations, generated code and grade sheets are all written this way.
"""

from __future__ import annotations

import contextlib
import os
import pathlib
import tempfile

__all__ = ["write_atomic"]


def write_atomic(path, data: bytes | str) -> pathlib.Path:
    """Write ``data`` (bytes, or text as UTF-8) to ``path`` atomically; returns the path."""
    path = pathlib.Path(path)
    if isinstance(data, str):
        data = data.encode("utf-8")
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    with contextlib.suppress(OSError):  # not every system can open a folder (Windows)
        folder = os.open(path.parent, os.O_RDONLY)
        try:
            os.fsync(folder)
        finally:
            os.close(folder)
    return path
