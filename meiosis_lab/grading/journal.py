"""Grades already computed survive a killed grader: one JSON line per student, appended and synced.

``Journal(path, key)`` opens (or starts) the journal of one grading run; ``key`` fingerprints the
assignment and the secret seed, so a journal of another run is set aside, never mixed in. A
resumed run skips the students the journal already holds.
"""

from __future__ import annotations

import hashlib
import json
import os
import pathlib

__all__ = ["Journal", "run_key"]


def run_key(assignment_bytes: bytes, secret: int) -> str:
    """A fingerprint of (assignment, secret) that does not reveal the secret."""
    return hashlib.sha256(
        b"meiosis-journal\0" + assignment_bytes + b"\0" + str(int(secret)).encode()
    ).hexdigest()


class Journal:
    """Rows and notes per student, as graded so far (see the module's docstring)."""

    def __init__(self, path, key: str):
        self.path, self.key, self.done = pathlib.Path(path), key, {}
        if self.path.exists():
            lines = self.path.read_text(encoding="utf-8", errors="replace").splitlines()
            if lines and _load(lines[0]).get("key") == key:
                for line in lines[1:]:
                    entry = _load(line)
                    if "student" in entry:
                        self.done[entry["student"]] = (entry["rows"], entry["notes"])
            else:
                self.path.replace(self.path.with_name(self.path.name + ".old"))
        if not self.path.exists():
            self._append({"key": key})

    def _append(self, entry: dict) -> None:
        with open(self.path, "a", encoding="utf-8") as stream:
            stream.write(json.dumps(entry) + "\n")
            stream.flush()
            os.fsync(stream.fileno())

    def add(self, student: str, rows: list, notes: list) -> None:
        """Record one student's rows (as dicts) and notes."""
        self.done[student] = (rows, notes)
        self._append({"student": student, "rows": rows, "notes": notes})

    def finish(self) -> None:
        """The run is complete and its CSV written: remove the journal."""
        self.path.unlink(missing_ok=True)


def _load(line: str) -> dict:
    try:
        entry = json.loads(line)
    except ValueError:  # a line cut short when the grader was killed
        return {}
    return entry if isinstance(entry, dict) else {}
