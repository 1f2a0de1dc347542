"""Grading speed: a class of thirty submissions of one assignment, each in its own box, on 2
workers (issue 15: < 2 min on 2 cores).

Run: ``.venv/bin/python benchmarks/grading.py [--n 30] [--assignment forward_kinematics]``.
The class is a realistic mix: two thirds correct, one sixth half done, one sixth blank. Prints
the wall-clock time of the whole batch, the time per submission, the figure beside its goal, and
the machine's load average before and after (the goal assumes the two cores are free).
"""

from __future__ import annotations

import argparse
import os
import pathlib
import sys
import tempfile
import time

import nbformat

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
os.environ.setdefault("MUJOCO_GL", "egl")

from instructor.solutions import pristine, submission  # noqa: E402
from meiosis_lab.grading.grader import Limits, grade_folder  # noqa: E402
from meiosis_lab.grading.report import totals  # noqa: E402

GOAL = 120.0  # [s] thirty submissions on 2 cores


def make_class(folder: pathlib.Path, stem: str, n: int) -> None:
    """``n`` submissions of ``stem`` in ``folder``: correct, half done and blank ones."""
    for i in range(n):
        if i % 6 == 4:
            nb = submission(stem, solved=1)
        elif i % 6 == 5:
            nb = pristine(stem)
        else:
            nb = submission(stem)
        nbformat.write(nb, str(folder / f"student{i:02d}.ipynb"))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=30, help="submissions (default 30)")
    parser.add_argument("--assignment", default="forward_kinematics")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--backend", default="auto", help="auto, bwrap, podman, docker or unsafe")
    args = parser.parse_args(argv)
    load_before = os.getloadavg()
    with tempfile.TemporaryDirectory() as folder:
        folder = pathlib.Path(folder)
        make_class(folder, args.assignment, args.n)
        start = time.monotonic()
        rows, _ = grade_folder(
            folder,
            ROOT / "assignments" / f"{args.assignment}.ipynb",
            secret=2026,
            workers=args.workers,
            limits=Limits(),
            backend=args.backend,
        )
        seconds = time.monotonic() - start
    scores = sorted(got for got, _ in totals(rows).values())
    goal = GOAL * args.n / 30
    print(
        f"grading {args.n} submissions of {args.assignment} on {args.workers} workers: {seconds:.1f} s "
        f"({seconds / args.n:.2f} s per submission; goal < {goal:.0f} s: "
        f"{'met' if seconds < goal else 'MISSED'})"
    )
    print(f"scores: lowest {scores[0]}, highest {scores[-1]}, {len(rows)} rows")
    print(
        f"load average (1 min) before {load_before[0]:.1f}, after {os.getloadavg()[0]:.1f}, on "
        f"{os.cpu_count()} cores"
    )
    return 0 if seconds < goal else 1


if __name__ == "__main__":
    sys.exit(main())
