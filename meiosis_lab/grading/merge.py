"""Merge a student's answer cells into the pristine assignment, so edited checks do not count.

The pristine assignment marks its answer cells with the tag ``answer`` and its check cells with
the tag ``check`` (and ``# NBVAL_CHECK_OUTPUT`` as their first line). Only the answer cells of a
submission are taken: matched by cell id, else by the function the cell defines (students may
lose ids or tags when they copy cells). Everything else comes from the pristine assignment.
"""

from __future__ import annotations

import copy
import dataclasses
import json
import os
import re

import nbformat

from ..errors import MeiosisError

__all__ = [
    "SubmissionError",
    "Merged",
    "read_submission",
    "answer_names",
    "check_cells",
    "cell_labels",
    "merge",
    "strip_markers",
    "MAX_ANSWER",
]

_DEF = re.compile(r"^def[ \t]+([A-Za-z_]\w*)[ \t]*\(", re.M)
_CHECK_CALL = re.compile(r"\bcheck_([A-Za-z_]\w*)\s*\(")
MAX_BYTES = 20_000_000  # a notebook larger than this is not read
MAX_ANSWER = 200_000  # characters of one answer cell; a larger one is not graded


class SubmissionError(MeiosisError):
    """A submission that cannot be graded at all; the message is the reason for its rows."""


@dataclasses.dataclass
class Merged:
    """A merged notebook and what the merge noticed.

    Attributes:
        notebook: the pristine assignment with the student's answer cells.
        notes: one line per answer the merge could not find or took from elsewhere.
        flags: function name -> reasons its answer scores 0 (the kit answers for it, too large).
    """

    notebook: nbformat.NotebookNode
    notes: list
    flags: dict = dataclasses.field(default_factory=dict)


def read_submission(path) -> nbformat.NotebookNode:
    """Read a submitted notebook, or raise ``SubmissionError`` saying what is wrong with it."""
    from .entries import open_regular

    try:
        with os.fdopen(open_regular(path), "rb") as stream:
            raw = stream.read(MAX_BYTES + 1)
    except OSError as error:
        raise SubmissionError(f"cannot read the file ({error.strerror or error})") from error
    if len(raw) > MAX_BYTES:
        raise SubmissionError(f"the file is larger than {MAX_BYTES // 1_000_000} MB")
    try:
        data = json.loads(raw.decode("utf-8"))
    except (UnicodeDecodeError, ValueError) as error:
        raise SubmissionError(f"not a notebook: the file is not valid JSON ({str(error)[:80]})") from error
    if not isinstance(data, dict) or not isinstance(data.get("cells"), list):
        raise SubmissionError("not a notebook: it has no list of cells")
    if not any(isinstance(c, dict) and c.get("cell_type") == "code" for c in data["cells"]):
        raise SubmissionError("not a notebook: it has no code cells")
    return nbformat.from_dict(data)  # only its answer cells are read, and defensively


def _tags(cell) -> list:
    metadata = cell.get("metadata") if isinstance(cell, dict) else None
    tags = metadata.get("tags", []) if isinstance(metadata, dict) else []
    return tags if isinstance(tags, list) else []


def _source(cell) -> str:
    source = cell.get("source", "") if isinstance(cell, dict) else ""
    return "".join(map(str, source)) if isinstance(source, list) else str(source)


def answer_names(cell) -> list:
    """Names of the functions an answer cell defines, in order."""
    return _DEF.findall(_source(cell))


def check_cells(pristine) -> list:
    """``(code_cell_number, check_name)`` of each check cell, numbered as nbval numbers cells."""
    found, number = [], 0
    for cell in pristine.cells:
        if cell.cell_type != "code":
            continue
        if "check" in _tags(cell):
            match = _CHECK_CALL.search(_source(cell))
            if match:
                found.append((number, match.group(1)))
        number += 1
    return found


def cell_labels(pristine) -> dict:
    """``{code_cell_number: label}``: "the answer cell of rotz", "the check of rotz", "the setup cell"."""
    labels, number = {}, 0
    for cell in pristine.cells:
        if cell.cell_type != "code":
            continue
        names = ", ".join(answer_names(cell))
        match = _CHECK_CALL.search(_source(cell))
        if "answer" in _tags(cell):
            labels[number] = f"the answer cell of {names}"
        elif "check" in _tags(cell) and match:
            labels[number] = f"the check of {match.group(1)}"
        else:
            labels[number] = f"code cell {number}"
        number += 1
    return labels


def _student_answer(pristine_cell, cells, taken):
    """The student's cell that answers ``pristine_cell``, or ``None``."""
    code = [
        (i, c)
        for i, c in enumerate(cells)
        if isinstance(c, dict) and c.get("cell_type") == "code" and i not in taken
    ]
    wanted_id = pristine_cell.get("id")
    for i, cell in code:
        if wanted_id and cell.get("id") == wanted_id and "check" not in _tags(cell):
            return i, cell
    names = set(answer_names(pristine_cell))
    for i, cell in code:  # a copied cell: the first one that defines the same function
        if names & set(answer_names(cell)) and "check" not in _tags(cell):
            return i, cell
    return None


def strip_markers(source: str) -> str:
    """``source`` without its ``# NBVAL_...`` lines (linear in its length)."""
    kept = []
    for line in source.splitlines(keepends=True):
        text = line.lstrip()
        if text.startswith("#") and text[1:].lstrip().startswith("NBVAL_"):
            continue
        kept.append(line)
    return "".join(kept).lstrip("\n")


def merge(pristine, submission, stem: str = "") -> Merged:
    """The pristine assignment with the answer cells of ``submission`` (both notebooks).

    NBVAL markers in a student's answer are removed, outputs cleared; check cells, setup cells
    and prose always come from ``pristine``. Each answer is scanned (``scan.scan``) for the kit's
    forbidden callables of assignment ``stem``; an answer longer than ``MAX_ANSWER`` is left blank.
    """
    from .scan import scan

    merged, notes, flags = copy.deepcopy(pristine), [], {}
    taken: set[int] = set()  # indices of the submission's cells already matched
    cells = submission.get("cells", [])
    for cell in merged.cells:
        if cell.cell_type != "code" or "answer" not in _tags(cell):
            continue
        names = ", ".join(answer_names(cell)) or "an answer"
        found = _student_answer(cell, cells, taken)
        if found is None:
            notes.append(f"no answer cell for {names} found; graded the blank one")
            continue
        taken.add(found[0])
        wanted, source = answer_names(cell), _source(found[1])
        if len(source) > MAX_ANSWER:
            reasons = [f"is longer than {MAX_ANSWER:,} characters: not graded"]
        else:
            reasons = scan(source, stem)
            cell.source = strip_markers(source)
        for name in wanted:
            if reasons:
                flags[name] = reasons
        cell.outputs, cell.execution_count = [], None
    return Merged(merged, notes, flags)
