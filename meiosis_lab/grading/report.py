"""Write the grades: one CSV row per student and check (atomically), and one feedback file per student."""

from __future__ import annotations

import csv
import os
import pathlib
import tempfile

from .names import csv_safe, file_safe, printable

__all__ = ["write_csv", "write_feedback", "totals", "summary", "FIELDS"]

FIELDS = ("student", "check", "points", "max_points", "reason", "flag")


def write_csv(rows, path) -> None:
    """``student, check, points, max_points, reason, flag`` for every row, in order.

    Written to a temporary file beside ``path`` and renamed over it, so ``path`` is always either
    the old CSV or the whole new one. Text is made safe for spreadsheets (``names.csv_safe``).
    """
    path = pathlib.Path(path)
    fd, temporary = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent or ".")
    try:
        with os.fdopen(fd, "w", newline="", encoding="utf-8") as stream:
            writer = csv.writer(stream)
            writer.writerow(FIELDS)
            for row in rows:
                writer.writerow(
                    [
                        csv_safe(row.student),
                        row.check,
                        row.points,
                        row.max_points,
                        csv_safe(row.reason),
                        csv_safe(row.flag),
                    ]
                )
            stream.flush()
            os.fsync(stream.fileno())
        os.replace(temporary, path)
    except BaseException:
        os.unlink(temporary)
        raise


def totals(rows) -> dict:
    """``{student: (points, max_points)}``."""
    result: dict[str, tuple[int, int]] = {}
    for row in rows:
        got, most = result.get(row.student, (0, 0))
        result[row.student] = (got + row.points, most + row.max_points)
    return result


def summary(rows) -> list:
    """Console lines: ``alice: 7/9`` per student, ``  FLAGGED fk: ...`` under a flagged one."""
    lines = []
    for student, (got, most) in totals(rows).items():
        lines.append(f"{printable(student)}: {got}/{most}")
        lines += [
            f"  FLAGGED {r.check}: the answer {printable(r.flag)}"
            for r in rows
            if r.student == student and r.flag
        ]
    return lines


def _cell(text: str) -> str:
    return printable(text).replace("|", "\\|")


def write_feedback(rows, notes: dict, folder, assignment: str) -> list:
    """A markdown file per student in ``folder``: total, a table of checks, flags, merge notes."""
    folder = pathlib.Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for student, (got, most) in totals(rows).items():
        mine = [r for r in rows if r.student == student]
        lines = [
            f"# {assignment}: feedback for {_cell(student)}",
            "",
            f"**Total: {got} / {most} points**",
            "",
            "| check | points | why |",
            "|---|---|---|",
        ]
        lines += [f"| `{r.check}` | {r.points} / {r.max_points} | {_cell(r.reason)} |" for r in mine]
        flagged = [r for r in mine if r.flag]
        if flagged:
            lines += ["", "Flagged (these checks score 0; your teacher will look at them):", ""]
            lines += [f"- `{r.check}`: the answer {_cell(r.flag)}" for r in flagged]
        if notes.get(student):
            lines += ["", "Notes:", ""] + [f"- {_cell(note)}" for note in notes[student]]
        lines += [
            "",
            "Each check tried your function at inputs drawn for you alone; fix the first "
            "failure it names and run the check again with the practice inputs.",
            "",
        ]
        path = folder / (file_safe(student) + ".md")
        path.write_text("\n".join(lines), encoding="utf-8")
        written.append(path)
    return written
