"""Grade a folder of submissions of one assignment: merge, scan, run each in its own box, score.

Points are given for a check only if nbval passed its cell (the PASS verdict was printed there)
*and* the grader itself judged right the outputs that came back for the inputs it sent into the
box for that check (``channel``), *and* the answer does not let the kit answer (``scan``). Every
entry of the folder gets one row per check, whatever went wrong with it, and the batch goes on.
A partly right answer (a check's judge says so with ``Partial``) prints a verdict other than
PASS, so nbval fails its cell; it earns the points the grader's own judging gave it.
"""

from __future__ import annotations

import concurrent.futures
import dataclasses
import hashlib
import os
import pathlib
import shutil
import sys
import tempfile

import nbformat

from . import box, cgroups, sandbox
from .core import CHECKS
from .core import INCOMPLETE as _INCOMPLETE
from .entries import find_submissions
from .merge import SubmissionError, cell_labels, check_cells, merge, read_submission
from .reasons import cell_reason, earlier_reason, run_reason

__all__ = ["Row", "Limits", "grade_folder", "find_submissions", "student_seed"]


@dataclasses.dataclass(frozen=True)
class Row:
    """One student's result on one check."""

    student: str
    check: str
    points: int
    max_points: int
    reason: str
    flag: str = ""


@dataclasses.dataclass(frozen=True)
class Limits:
    """Limits of one submission's box.

    Attributes:
        cell_timeout: nbval's limit per cell [s].
        wall: wall-clock budget of the whole notebook [s] (also its CPU-time limit).
        memory_mb: memory of the whole box, its tmpfs files included [MiB] (per process where
            the machine offers no control groups).
        pids: most processes and threads in the box at once.
        cpus: CPU cores' worth of time the box may use.
        tmp_mb: size of each of the box's private /tmp, /dev/shm and working folder [MiB].
    """

    cell_timeout: float = 30.0
    wall: float = 300.0
    memory_mb: int = 2048
    pids: int = 256
    cpus: float = 1.0
    tmp_mb: int = 256


def student_seed(secret: int, student: str) -> int:
    """The seed of one student's inputs, derived from the instructor's secret."""
    digest = hashlib.sha256(f"{int(secret)}/{student}".encode()).digest()
    return int.from_bytes(digest[:8], "big") % 2**63


def _score(student, checks, labels, outcome, flags) -> list:
    """One row per check from nbval's cell results, the grader's own judgments and the flags."""
    rows = []
    for number, name in checks:
        check = CHECKS[name]
        if flags.get(name):
            flag = "; ".join(flags[name])[:500]
            rows.append(Row(student, name, 0, check.points, f"flagged: the answer {flag}", flag))
            continue
        record = outcome.records.get(name)
        wrong = record["wrong"] if record else "no result came back to the grader"
        earned = record.get("earned", 0) if record else 0
        cell = outcome.cells.get(number, "not run")
        if cell is None and wrong is None:
            rows.append(Row(student, name, check.points, check.points, "PASS"))
            continue
        if cell not in (None, "not run") and 0 < earned < check.points:  # partial credit, verified
            rows.append(Row(student, name, earned, check.points, wrong))
            continue
        if cell == "not run" and wrong is None and outcome.status == sandbox.TIMED_OUT:
            rows.append(
                Row(
                    student,
                    name,
                    check.points,
                    check.points,
                    "PASS (results verified; the notebook ran out of time later)",
                )
            )
            continue
        if cell is None:  # the PASS verdict was printed but the results do not bear it out
            reason = f"the PASS verdict is not backed by the function's results ({wrong})"
        elif record and wrong == _INCOMPLETE and record.get("verdict"):
            reason = str(record["verdict"]).split(": ", 1)[-1].rsplit(": 0/", 1)[0][:300]
        elif record and wrong:
            reason = wrong
        elif cell == "not run":
            reason = run_reason(outcome)
        elif "Previous cell timed out" in cell:
            reason = earlier_reason(outcome.cells, number, labels)
        else:
            reason = cell_reason(cell)
        rows.append(Row(student, name, 0, check.points, reason))
    return rows


def _grade_one(job, pristine, checks, secret, root, limits, backend, stem, image) -> tuple:
    """Rows and merge notes of one submission; never raises, whatever the submission holds."""
    number, (student, path, problem) = job
    try:
        if problem:
            raise SubmissionError(problem)
        merged = merge(pristine, read_submission(path), stem)
        host = tempfile.mkdtemp(prefix=f"{number:04d}-", dir=root)
        seed = student_seed(secret, student)
        name = f"meiosis-grading-{os.getpid()}-{number}"
        outcome = sandbox.run(
            host,
            nbformat.writes(merged.notebook),
            stem,
            seed,
            [n for _, n in checks],
            backend,
            limits,
            name,
            image,
        )
        shutil.rmtree(host, ignore_errors=True)
        rows = _score(student, checks, cell_labels(pristine), outcome, merged.flags)
        return rows, merged.notes
    except SubmissionError as error:
        reason = str(error)
    except Exception as error:  # a submission must never stop the batch
        reason = f"could not be graded: {type(error).__name__}: {str(error)[:200]}"
    return [Row(student, n, 0, CHECKS[n].points, reason) for _, n in checks], []


def grade_folder(
    folder,
    assignment_path,
    secret: int,
    workers: int = 2,
    limits: Limits = Limits(),
    progress=None,
    backend: str = "auto",
    journal=None,
    image: str = "meiosis-lab",
) -> tuple[list, dict]:
    """Grade every entry of ``folder``; all rows and the merge notes per student.

    Args:
        folder: the submissions (``alice.ipynb`` or ``alice/...ipynb`` per student).
        assignment_path: the pristine assignment, read once before any submission runs.
        secret: the instructor's secret seed; each student's inputs derive from it.
        workers: submissions graded at the same time.
        limits: limits of each box.
        progress: called with each student's name as their grading finishes.
        backend: ``auto``, ``bwrap``, ``docker``, ``podman`` or ``unsafe`` (see ``box.detect``).
        journal: a ``journal.Journal``: students it holds are not graded again; each new result
            is added to it as soon as it is known.
        image: the container image (podman, docker).
    """
    from ..dynamics import dynamics_for
    from ..kinematics import kinematics_for

    backend = box.detect(backend)
    cgroups.sweep()  # what a killed grader could not remove
    kinematics_for()  # warm the generated code once, before any submission runs
    dynamics_for()
    pristine = nbformat.read(str(assignment_path), as_version=4)
    checks = check_cells(pristine)
    unknown = [name for _, name in checks if name not in CHECKS]
    if unknown or not checks:
        raise SubmissionError(f"{assignment_path}: no checks, or unknown checks {unknown}")
    stem = pathlib.Path(assignment_path).stem
    submissions = find_submissions(folder, stem)
    rows: list[Row] = []
    notes: dict[str, list] = {}
    done = journal.done if journal is not None else {}
    for student, (old_rows, old_notes) in done.items():
        rows.extend(Row(**row) for row in old_rows)
        notes[student] = old_notes
    todo = [(i, entry) for i, entry in enumerate(submissions) if entry[0] not in done]
    with tempfile.TemporaryDirectory(prefix=f"meiosis-grading-{os.getpid()}-") as root:
        os.chmod(root, 0o711)  # the boxes' user reaches its own folder, lists none
        with concurrent.futures.ThreadPoolExecutor(max(1, workers)) as pool:
            jobs = {
                pool.submit(
                    _grade_one, job, pristine, checks, secret, root, limits, backend, stem, image
                ): job[1][0]
                for job in todo
            }
            for job in concurrent.futures.as_completed(jobs):
                student = jobs[job]
                student_rows, notes[student] = job.result()
                rows.extend(student_rows)
                if journal is not None:
                    journal.add(student, [dataclasses.asdict(r) for r in student_rows], notes[student])
                if progress:
                    progress(student)
    order = {s: i for i, (s, _, _) in enumerate(submissions)}
    names = [n for _, n in checks]
    rows = [r for r in rows if r.student in order]
    rows.sort(key=lambda r: (order[r.student], names.index(r.check) if r.check in names else 0))
    print(
        f"graded {len(submissions)} entr{'y' if len(submissions) == 1 else 'ies'} of {stem} (box: {backend})",
        file=sys.stderr,
    )
    return rows, notes
