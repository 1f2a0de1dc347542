"""The course as a student opens it: a working copy of the labs and assignments, and JupyterLab on lab 00.

The course's own notebooks stay clean: ``meiosis-lab lab`` (and ``make lab``) copies ``notebooks/``
(with ``notebooks/img``) and ``assignments/`` into a working folder once, and opens JupyterLab
there. A later run adds what is new in the course and updates the files the student never changed,
but keeps every file the student edited (a manifest of what was copied tells them apart).

Saved notebooks forget their live views: a live viewer (an iframe on a port of the kernel) and
widgets (sliders, the pendant) cannot work after the kernel is gone, so the save hook
``forget_live_views`` replaces those outputs by a line that says to run the cell again.
"""

from __future__ import annotations

import hashlib
import json
import os
import pathlib
import shutil
import subprocess
import sys
from dataclasses import dataclass, field

from .errors import MeiosisError

__all__ = [
    "course_source",
    "default_folder",
    "copy_course",
    "CourseCopy",
    "lab_command",
    "forget_live_views",
    "FIRST_LAB",
    "RERUN_NOTE",
]

PARTS = ("notebooks", "assignments")
FIRST_LAB = "notebooks/00_welcome.ipynb"
MANIFEST = ".meiosis-course.json"
RERUN_NOTE = "This output was live in an earlier session: run this cell again to see it."
WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
_SKIP_PARTS = {".ipynb_checkpoints", "__pycache__"}


class CourseError(MeiosisError):
    """The course's files cannot be found or copied."""


def course_source() -> pathlib.Path:
    """The folder that holds ``notebooks/`` and ``assignments/``.

    An installed wheel carries them in ``meiosis_lab/course/``; a checkout has them beside the package.
    """
    package = pathlib.Path(__file__).resolve().parent
    for root in (package / "course", package.parent):
        if (root / FIRST_LAB).is_file():
            return root
    raise CourseError(
        f"no course files in {package / 'course'} or {package.parent}: reinstall with "
        "pip install 'meiosis-lab[lab]' (the wheel carries the notebooks)."
    )


def default_folder() -> pathlib.Path:
    """Where the working copy goes: ``work/`` in a checkout (git ignores it), else ``~/meiosis-lab``."""
    source = course_source()
    if source == pathlib.Path(__file__).resolve().parent.parent and (source / ".git").exists():
        return source / "work"
    return pathlib.Path.home() / "meiosis-lab"


def _digest(path: pathlib.Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


@dataclass
class CourseCopy:
    """What ``copy_course`` did, path by path (relative to the working folder, POSIX style)."""

    folder: pathlib.Path
    added: list[str] = field(default_factory=list)
    updated: list[str] = field(default_factory=list)
    kept: list[str] = field(default_factory=list)  # the student changed these: left as they are

    def summary(self) -> str:
        """One line for the terminal."""
        line = f"course in {self.folder}: {len(self.added)} new, {len(self.updated)} updated"
        if self.kept:
            line += f", {len(self.kept)} of your edited files kept as they are ({', '.join(self.kept[:3])}"
            line += ", ...)" if len(self.kept) > 3 else ")"
        return line


def copy_course(folder: os.PathLike | str, source: os.PathLike | str | None = None) -> CourseCopy:
    """Copy the course into ``folder`` without overwriting a student's edits.

    A file is written when it is missing, or when it still holds exactly what an earlier copy wrote
    and the course has changed it since. A file the student changed is never touched.

    Args:
        folder: the working folder (created if missing).
        source: the folder holding ``notebooks/`` and ``assignments/`` (default: ``course_source()``).

    Returns:
        A ``CourseCopy`` listing what was added, updated and kept.
    """
    source = pathlib.Path(source) if source is not None else course_source()
    folder = pathlib.Path(folder).expanduser().resolve()
    if not (source / FIRST_LAB).is_file():
        raise CourseError(
            f"no course at {source}: it needs {FIRST_LAB}; give the folder that holds "
            "notebooks/ and assignments/."
        )
    if folder.exists() and not folder.is_dir():
        raise CourseError(f"the working folder {folder} is a file; give a folder (--folder PATH).")
    manifest_path = folder / MANIFEST
    copied = json.loads(manifest_path.read_text()) if manifest_path.is_file() else {}
    report = CourseCopy(folder)
    for part in PARTS:
        if not (source / part).is_dir():
            continue
        for path in sorted((source / part).rglob("*")):
            relative = path.relative_to(source)
            if path.is_dir() or _SKIP_PARTS.intersection(relative.parts):
                continue
            key, target, new = relative.as_posix(), folder / relative, _digest(path)
            if not target.exists():
                report.added.append(key)
            elif _digest(target) == new:
                copied[key] = new
                continue
            elif copied.get(key) == _digest(target):
                report.updated.append(key)
            else:
                report.kept.append(key)
                continue
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(path, target)
            copied[key] = new
    folder.mkdir(parents=True, exist_ok=True)
    manifest_path.write_text(json.dumps(copied, indent=1, sort_keys=True))
    return report


def lab_command(folder: pathlib.Path, *, port: int | None = None, browser: bool = True) -> list[str]:
    """The command that starts JupyterLab in ``folder`` on lab 00, bound to 127.0.0.1."""
    command = [
        sys.executable,
        "-m",
        "jupyter",
        "lab",
        f"--ServerApp.root_dir={folder}",
        "--ServerApp.ip=127.0.0.1",
        f"--LabApp.default_url=/lab/tree/{FIRST_LAB}",
        "--FileContentsManager.pre_save_hook=meiosis_lab.course.forget_live_views",
    ]
    if port is not None:
        command.append(f"--ServerApp.port={port}")
    if not browser:
        command.append("--no-browser")
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        command.append("--allow-root")  # JupyterLab refuses root without it (containers, CI boxes)
    return command


def _is_live(output: dict) -> bool:
    data = output.get("data", {})
    html = data.get("text/html", "")
    html = "".join(html) if isinstance(html, list) else html
    return WIDGET_VIEW in data or "<iframe src=" in html


def forget_live_views(model: dict, **_) -> None:
    """Jupyter's pre-save hook: replace live outputs (widgets, live viewers) by ``RERUN_NOTE``.

    Everything else (text, tables, static pictures) is saved as it is, and widget state is not
    stored, so a reopened notebook shows the note instead of "Error displaying widget".
    """
    if model.get("type") != "notebook" or not isinstance(model.get("content"), dict):
        return
    notebook = model["content"]
    notebook.get("metadata", {}).pop("widgets", None)
    for cell in notebook.get("cells", []):
        outputs = cell.get("outputs")
        if not outputs or not any(_is_live(o) for o in outputs):
            continue
        kept = [o for o in outputs if not _is_live(o)]
        kept.append(
            {
                "output_type": "display_data",
                "metadata": {},
                "data": {"text/markdown": f"*{RERUN_NOTE}*", "text/plain": RERUN_NOTE},
            }
        )
        cell["outputs"] = kept


def add_arguments(parser) -> None:
    """The options of ``meiosis-lab lab``."""
    parser.add_argument(
        "--folder", default=None, help="the working folder (default: work/ in a checkout, else ~/meiosis-lab)"
    )
    parser.add_argument("--port", type=int, default=None, help="JupyterLab's port on 127.0.0.1")
    parser.add_argument("--no-browser", action="store_true", help="start the server without a browser")
    parser.add_argument("--copy-only", action="store_true", help="copy the course, do not start JupyterLab")


def run(args) -> int:
    """Copy the course to the working folder, then run JupyterLab there until it stops."""
    folder = pathlib.Path(args.folder).expanduser() if args.folder else default_folder()
    report = copy_course(folder)
    print(report.summary(), file=sys.stderr)
    if args.copy_only:
        return 0
    return subprocess.call(lab_command(report.folder, port=args.port, browser=not args.no_browser))
