"""``meiosis-lab grade SUBMISSIONS/ --assignment A --out grades.csv``: grade a class in one command."""

from __future__ import annotations

import os
import pathlib
import secrets
import sys
import time

from ..errors import MeiosisError
from .core import SEED_ENV

__all__ = ["add_arguments", "run", "find_assignment"]


def add_arguments(parser) -> None:
    """The options of ``meiosis-lab grade``."""
    parser.add_argument("submissions", help="folder of submissions: alice.ipynb, or alice/<assignment>.ipynb")
    parser.add_argument("--assignment", required=True,
                        help="the pristine assignment: a path, or a name in assignments/ (e.g. rotations)")
    parser.add_argument("--out", default="grades.csv", help="the CSV of grades (default: grades.csv)")
    parser.add_argument("--feedback", default=None,
                        help="folder of per-student feedback (default: feedback/ beside --out)")
    parser.add_argument("--seed", type=int, default=None,
                        help=f"secret seed of the inputs (default: ${SEED_ENV}, else a fresh random one)")
    parser.add_argument("--workers", type=int, default=2, help="submissions graded at once (default: 2)")
    parser.add_argument("--cell-timeout", type=float, default=30.0, help="limit per cell [s] (default: 30)")
    parser.add_argument("--timeout", type=float, default=300.0,
                        help="limit per submission, wall clock and CPU [s] (default: 300)")
    parser.add_argument("--memory-mb", type=int, default=4096, help="memory limit per process [MiB]")


def find_assignment(name: str) -> pathlib.Path:
    """The assignment notebook ``name`` names: a path, or ``<name>.ipynb`` in ``assignments/`` of the
    current folder, of the checkout, or of the installed package (the wheel carries them)."""
    path = pathlib.Path(name)
    if path.is_file():
        return path
    stem = path.stem if path.suffix == ".ipynb" else path.name
    package = pathlib.Path(__file__).resolve().parents[1]
    folders = [pathlib.Path.cwd() / "assignments", package.parent / "assignments", package / "course" / "assignments"]
    for folder in folders:
        if (folder / f"{stem}.ipynb").is_file():
            return folder / f"{stem}.ipynb"
    known = sorted({p.stem for folder in folders if folder.is_dir() for p in folder.glob("*.ipynb")})
    raise MeiosisError(f"no assignment {name!r}: give a notebook path or one of the assignments "
                       f"({', '.join(known) or 'none found: reinstall meiosis-lab'}).")


def run(args) -> int:
    """Grade, write the CSV and the feedback; print each student's total. Exit status 0."""
    from .grader import Limits, grade_folder
    from .report import totals, write_csv, write_feedback

    folder = pathlib.Path(args.submissions)
    if not folder.is_dir():
        raise MeiosisError(f"no folder of submissions at {folder}.")
    assignment = find_assignment(args.assignment)
    secret = args.seed if args.seed is not None else os.environ.get(SEED_ENV)
    if secret in (None, ""):
        secret = secrets.randbelow(2**62)
        print(f"seed: {secret} (keep it to regrade with the same inputs: --seed {secret})", file=sys.stderr)
    limits = Limits(cell_timeout=args.cell_timeout, wall=args.timeout, cpu=args.timeout,
                    memory_mb=args.memory_mb)
    start = time.monotonic()
    rows, notes = grade_folder(folder, assignment, int(secret), workers=args.workers, limits=limits,
                               progress=lambda s: print(f"  graded {s}", file=sys.stderr))
    out = pathlib.Path(args.out)
    write_csv(rows, out)
    feedback = pathlib.Path(args.feedback) if args.feedback else out.parent / "feedback"
    write_feedback(rows, notes, feedback, assignment.stem)
    for student, (got, most) in totals(rows).items():
        print(f"{student}: {got}/{most}")
    print(f"wrote {out} and {feedback}/ in {time.monotonic() - start:.1f} s", file=sys.stderr)
    return 0
