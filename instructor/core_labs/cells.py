"""Cell builders for the core labs: the shared conventions of the course in one place.

A lab is a list of cells. ``info`` is the tagged top cell, ``section`` a ``## `` heading with its
badge and tag, ``exercise`` an exercise with its hint; ``Key`` collects the answer-key cells that
go with each exercise, so a lab and its key are written side by side.
"""

from __future__ import annotations

import textwrap

import nbformat.v4 as nbf

BADGES = {"core": "core", "going-further": "going further"}
CHECK = "# NBVAL_CHECK_OUTPUT"


def _clean(text: str) -> str:
    return textwrap.dedent(text).strip("\n")


def md(text: str, tags=()):
    """A markdown cell."""
    cell = nbf.new_markdown_cell(_clean(text))
    if tags:
        cell.metadata["tags"] = list(tags)
    return cell


def code(text: str, check: bool = False):
    """A code cell; ``check``: its text output is stored and compared by nbval."""
    source = _clean(text)
    return nbf.new_code_cell(f"{CHECK}\n{source}" if check else source)


def info(title: str, track: str, prerequisites: str, periods: int, text: str = ""):
    """The lab's top cell (tag ``lab-info``): title, track, prerequisites, class time."""
    body = (f"# {title}\n\n**Track:** {track}  \n**Prerequisites:** {prerequisites}  \n"
            f"**Class time:** {periods} periods of 50 minutes\n\n{_clean(text)}")
    return md(body, tags=("lab-info",))


def section(track: str, heading: str, text: str = ""):
    """A ``## `` section cell with the track's badge and tag (``core`` or ``going-further``)."""
    body = f"## <kbd>{BADGES[track]}</kbd> {heading}"
    if text:
        body += "\n\n" + _clean(text)
    return md(body, tags=(track,))


def exercise(number: str, task: str, hint: str):
    """An exercise cell (tag ``exercise``): ``**Exercise <number>**``, the task and a hint."""
    body = (f"**Exercise {number}** {_clean(task)}\n\n"
            f"<details><summary>Hint</summary>\n\n{_clean(hint)}\n\n</details>")
    return md(body, tags=("exercise",))


class Key:
    """The answer key of one lab: a setup cell, then per exercise its heading and code cells."""

    def __init__(self, title: str, setup: str):
        self.cells = [md(f"# Answer key: {title}\n\nFor teachers. Every answer is computed and "
                         "checked with `assert`; CI runs this notebook."), code(setup)]

    def answer(self, number: str, explanation: str, *sources: str) -> None:
        """The worked answer of exercise ``number``: a markdown cell, then its code cells."""
        self.cells.append(md(f"**Exercise {number}** {_clean(explanation)}"))
        self.cells.extend(code(s) for s in sources)
