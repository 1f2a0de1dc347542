"""``meiosis-lab grade SUBMISSIONS/ --assignment A --seed-file S --out grades.csv``: grade a class."""

from __future__ import annotations

import getpass
import os
import pathlib
import secrets
import sys
import time

from ..errors import MeiosisError

__all__ = ["add_arguments", "run", "find_assignment", "read_seed"]


def add_arguments(parser) -> None:
    """The options of ``meiosis-lab grade``."""
    parser.add_argument("submissions", help="folder of submissions: alice.ipynb, or alice/<assignment>.ipynb")
    parser.add_argument(
        "--assignment",
        required=True,
        help="the pristine assignment: a path, or a name in assignments/ (e.g. rotations)",
    )
    parser.add_argument("--out", default="grades.csv", help="the CSV of grades (default: grades.csv)")
    parser.add_argument(
        "--feedback", default=None, help="folder of per-student feedback (default: feedback/ beside --out)"
    )
    parser.add_argument(
        "--seed-file",
        default=None,
        help="file holding the secret seed of the inputs; a new one is written there if "
        "it does not exist (default: ask, or a new seed in <out>.seed)",
    )
    parser.add_argument(
        "--seed",
        default=None,
        help="refused: a seed on the command line is visible to every process; use --seed-file",
    )
    parser.add_argument("--workers", type=int, default=2, help="submissions graded at once (default: 2)")
    parser.add_argument("--cell-timeout", type=float, default=30.0, help="limit per cell [s] (default: 30)")
    parser.add_argument(
        "--timeout",
        type=float,
        default=300.0,
        help="limit per submission, wall clock and CPU [s] (default: 300)",
    )
    parser.add_argument(
        "--memory-mb",
        type=int,
        default=2048,
        help="memory of each submission's box, its files in /tmp included [MiB] (default: 2048)",
    )
    parser.add_argument(
        "--backend",
        default="auto",
        choices=["auto", "bwrap", "podman", "docker"],
        help="what boxes each submission (default: the first that works of bwrap, podman, docker)",
    )
    parser.add_argument(
        "--image",
        default="meiosis-lab",
        help="the container image with the kit installed (podman, docker; default: meiosis-lab)",
    )
    parser.add_argument(
        "--unsafe",
        action="store_true",
        help="grade without a box when none is available (a submission can then read and "
        "change your files, the other submissions and the grades)",
    )


def find_assignment(name: str) -> pathlib.Path:
    """The assignment notebook ``name`` names: a path, or ``<name>.ipynb`` in ``assignments/`` of the
    current folder, of the checkout, or of the installed package (the wheel carries them)."""
    path = pathlib.Path(name)
    if path.is_file():
        return path
    stem = path.stem if path.suffix == ".ipynb" else path.name
    package = pathlib.Path(__file__).resolve().parents[1]
    folders = [
        pathlib.Path.cwd() / "assignments",
        package.parent / "assignments",
        package / "course" / "assignments",
    ]
    for folder in folders:
        if (folder / f"{stem}.ipynb").is_file():
            return folder / f"{stem}.ipynb"
    known = sorted({p.stem for folder in folders if folder.is_dir() for p in folder.glob("*.ipynb")})
    raise MeiosisError(
        f"no assignment {name!r}: give a notebook path or one of the assignments "
        f"({', '.join(known) or 'none found: reinstall meiosis-lab'})."
    )


def read_seed(path) -> tuple[int, str]:
    """The secret in ``path`` (a new one is written there, readable by you only, if it does not
    exist); and a sentence for the instructor."""
    path = pathlib.Path(path)
    if path.exists():
        text = path.read_text().strip()
        if not text.isdigit():
            raise MeiosisError(
                f"{path} should hold one whole number (the seed), not {text[:20]!r}: "
                f"fix the file, or remove it to draw a new seed."
            )
        return int(text), f"seed read from {path}"
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    secret = secrets.randbelow(2**62)
    with os.fdopen(fd, "w") as stream:
        stream.write(f"{secret}\n")
    return secret, f"a new seed was written to {path} (keep it to regrade with the same inputs)"


def _secret(args) -> tuple[int, str]:
    if args.seed is not None:
        raise MeiosisError(
            "--seed is refused: a seed on the command line can be read by every process "
            "on this computer. Put it in a file and give --seed-file FILE."
        )
    if args.seed_file:
        return read_seed(args.seed_file)
    if sys.stdin.isatty():
        text = getpass.getpass("secret seed (Enter for a new one): ").strip()
        if text:
            if not text.isdigit():
                raise MeiosisError(f"the seed should be a whole number, got {len(text)} other characters.")
            return int(text), "seed typed in"
    return read_seed(pathlib.Path(args.out).with_suffix(".seed"))


def run(args) -> int:
    """Grade, write the CSV and the feedback; print each student's total and flags. Exit status 0."""
    from .box import detect
    from .grader import Limits, grade_folder
    from .journal import Journal, run_key
    from .names import printable
    from .report import summary, write_csv, write_feedback

    folder = pathlib.Path(args.submissions)
    if not folder.is_dir():
        raise MeiosisError(f"no folder of submissions at {folder}.")
    assignment = find_assignment(args.assignment)
    try:
        backend = detect(args.backend)
    except MeiosisError:
        if not args.unsafe:
            raise
        backend = "unsafe"
        print(
            "warning: --unsafe: grading without a box; every notebook runs with your files, network "
            "and rights",
            file=sys.stderr,
        )
    secret, said = _secret(args)
    print(said, file=sys.stderr)
    limits = Limits(cell_timeout=args.cell_timeout, wall=args.timeout, memory_mb=args.memory_mb)
    out = pathlib.Path(args.out)
    journal = Journal(out.with_name(out.name + ".partial"), run_key(assignment.read_bytes(), secret))
    if journal.done:
        print(
            f"resuming: {len(journal.done)} submission(s) already graded in {journal.path}", file=sys.stderr
        )
    start = time.monotonic()
    rows, notes = grade_folder(
        folder,
        assignment,
        secret,
        workers=args.workers,
        limits=limits,
        progress=lambda s: print(f"  graded {printable(s)}", file=sys.stderr),
        backend=backend,
        journal=journal,
        image=args.image,
    )
    write_csv(rows, out)
    journal.finish()
    feedback = pathlib.Path(args.feedback) if args.feedback else out.parent / "feedback"
    write_feedback(rows, notes, feedback, assignment.stem)
    for line in summary(rows):
        print(line)
    print(f"wrote {out} and {feedback}/ in {time.monotonic() - start:.1f} s", file=sys.stderr)
    return 0
