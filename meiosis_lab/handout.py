"""What students get: ``meiosis-lab handout OUT/`` writes the labs, the assignments and the kit.

The handout is built from a list of what to include, never from a list of what to leave out, so
a folder added to the repository later (answer keys, grading notes) stays out until someone
decides students should have it. It holds:

- ``notebooks/`` - the labs, their pictures (``img/``) and the course table;
- ``assignments/`` - the blank assignments (their check cells call the kit's checks);
- the package's source (``meiosis_lab/``), the arm's model (``models/``) and the files that
  install it (``pyproject.toml``, ``setup.py``, ``environment.txt``, ``README.md``, ``LICENSE``,
  ``Makefile``), so ``pip install ".[lab]"`` works inside the handout.

It never holds ``instructor/`` (reference solutions, answer keys), ``tests/``, ``docs/`` (the
instructor's guide) or the grader's secret seed, which lives only on the command line of
``meiosis-lab grade``. Hand the folder out (zip it, or push it to the class's repository).
"""

from __future__ import annotations

import pathlib
import shutil

from .errors import InputError, MeiosisError

__all__ = ["INCLUDED", "write_handout", "add_arguments", "run"]

INCLUDED = (
    "notebooks",
    "assignments",
    "meiosis_lab",
    "models",
    "pyproject.toml",
    "setup.py",
    "environment.txt",
    "README.md",
    "LICENSE",
    "Makefile",
)
_SKIP = shutil.ignore_patterns(
    "__pycache__", "*.pyc", ".ipynb_checkpoints", ".*", "conftest.py", "*.egg-info"
)


def repository_root() -> pathlib.Path:
    """The repository the kit runs from (the folder holding ``notebooks/`` and ``meiosis_lab/``)."""
    root = pathlib.Path(__file__).resolve().parents[1]
    if not (root / "notebooks").is_dir() or not (root / "pyproject.toml").is_file():
        raise MeiosisError(
            f"no course repository at {root} (the kit is installed without its labs); "
            f"run meiosis-lab handout from a checkout of the repository."
        )
    return root


def write_handout(out, root=None) -> list:
    """Write the student handout into the empty or new folder ``out``; the paths written, sorted.

    Args:
        out: the folder to write (made if missing; it must be empty and outside the repository).
        root: the repository to take it from (default: the one the kit runs from).

    Raises:
        InputError: ``out`` is a file, is not empty, or lies inside the repository.
    """
    root = pathlib.Path(root).resolve() if root else repository_root()
    out = pathlib.Path(out).resolve()
    if out.exists() and not out.is_dir():
        raise InputError(f"{out} is a file; give a folder for the handout.")
    if out.is_dir() and any(out.iterdir()):
        raise InputError(f"{out} is not empty; give a new or empty folder, so nothing old is handed out.")
    if out == root or root in out.parents:
        raise InputError(f"{out} lies inside the repository {root}; write the handout outside it.")
    out.mkdir(parents=True, exist_ok=True)
    for name in INCLUDED:
        source = root / name
        if source.is_dir():
            shutil.copytree(source, out / name, ignore=_SKIP)
        elif source.is_file():
            shutil.copy2(source, out / name)
    return sorted(p for p in out.rglob("*") if p.is_file())


def add_arguments(parser) -> None:
    parser.add_argument("out", help="a new or empty folder for what students get")


def run(args) -> int:
    files = write_handout(args.out)
    labs = sum(1 for p in files if p.parent.name == "notebooks" and p.suffix == ".ipynb")
    assignments = sum(1 for p in files if p.parent.name == "assignments" and p.suffix == ".ipynb")
    print(
        f"wrote {len(files)} files to {args.out}: {labs} labs, {assignments} assignments and the kit "
        f'(install it there with: pip install ".[lab]"); no solutions, answer keys or tests'
    )
    return 0
