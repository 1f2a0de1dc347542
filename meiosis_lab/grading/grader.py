"""Grade a folder of submissions of one assignment: merge, run under nbval, verify, score.

Points are given for a check only if nbval passed its cell (the PASS verdict was printed there)
*and* the outputs the check recorded out of band are right when the grader judges them again on
inputs it draws itself from the student's secret seed. A partly right answer (a check's judge
says so with ``Partial``) prints a verdict other than PASS, so nbval fails its cell; it earns the
points the grader's own re-judging gives it. Every submission gets one row per check,
whatever went wrong with it, and the batch goes on.
"""

from __future__ import annotations

import concurrent.futures
import dataclasses
import hashlib
import json
import os
import pathlib
import re
import shutil
import sys
import tempfile

import nbformat

from . import landlock, sandbox
from .core import CHECKS, INCOMPLETE as _INCOMPLETE, RESULTS_ENV, SEED_ENV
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


@dataclasses.dataclass(frozen=True)
class Limits:
    """Time and memory limits of one submission's run.

    Attributes:
        cell_timeout: nbval's limit per cell [s].
        wall: wall-clock budget of the whole notebook [s].
        cpu: CPU-time limit of each process [s].
        memory_mb: address-space limit of each process [MiB].
    """

    cell_timeout: float = 30.0
    wall: float = 300.0
    cpu: float = 300.0
    memory_mb: int = 4096


def student_seed(secret: int, student: str) -> int:
    """The seed of one student's inputs, derived from the instructor's secret."""
    digest = hashlib.sha256(f"{int(secret)}/{student}".encode()).digest()
    return int.from_bytes(digest[:8], "big") % 2**63


def _safe(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]", "_", name)[:80] or "_"


def find_submissions(folder, assignment: str) -> list:
    """``(student, notebook path or None, problem)`` for each entry of ``folder``, sorted.

    A file ``alice.ipynb`` is Alice's; so is a folder ``alice/`` holding one notebook (or one
    named like the assignment).
    """
    found = []
    for entry in sorted(pathlib.Path(folder).iterdir()):
        if entry.name.startswith("."):
            continue
        if entry.is_file() and entry.suffix == ".ipynb":
            found.append((entry.stem, entry, None))
        elif entry.is_dir():
            books = sorted(p for p in entry.glob("*.ipynb") if not p.name.startswith("."))
            named = [p for p in books if p.stem == assignment]
            if named or len(books) == 1:
                found.append((entry.name, (named or books)[0], None))
            else:
                problem = "no notebook in the folder" if not books else \
                    f"{len(books)} notebooks in the folder and none named {assignment}.ipynb"
                found.append((entry.name, None, problem))
    return found


def _environment(workdir: pathlib.Path, seed: int) -> dict:
    """The whole environment of a run: its own home, caches and the grading variables."""
    env = {key: os.environ[key] for key in ("PATH", "LANG", "LC_ALL", "MUJOCO_GL") if key in os.environ}
    env.update(HOME=str(workdir), TMPDIR=str(workdir / "tmp"), IPYTHONDIR=str(workdir / "ipython"),
               JUPYTER_RUNTIME_DIR=str(workdir / "runtime"), JUPYTER_CONFIG_DIR=str(workdir / "jupyter"),
               JUPYTER_DATA_DIR=str(workdir / "jupyter"), MPLCONFIGDIR=str(workdir / "mpl"),
               MPLBACKEND="Agg", MEIOSIS_CACHE_DIR=str(workdir / "cache"), PYTHONDONTWRITEBYTECODE="1",
               OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1", MKL_NUM_THREADS="1",
               PYDEVD_DISABLE_FILE_VALIDATION="1")
    env.setdefault("MUJOCO_GL", "egl")
    env[SEED_ENV] = str(seed)
    env[RESULTS_ENV] = str(workdir / "results.jsonl")
    return env


def _records(path: pathlib.Path) -> dict:
    """The last record of each check in the result file (unreadable lines are skipped)."""
    records = {}
    try:
        with open(path, "rb") as stream:
            lines = stream.read(20_000_000).decode("utf-8", "replace").splitlines()[:10_000]
    except OSError:
        return records
    for line in lines:
        try:
            record = json.loads(line)
            records[str(record["check"])] = record
        except (ValueError, KeyError, TypeError):
            continue
    return records


def _score(student, checks, labels, seed, outcome, records) -> list:
    """One row per check from nbval's cell results and the verified records."""
    rows = []
    for number, name in checks:
        check = CHECKS[name]
        record = records.get(name)
        earned, wrong = check.score(seed, record.get("outputs")) if record else (0, "no result recorded")
        cell = outcome.cells.get(number, "not run")
        if cell is None and wrong is None:
            rows.append(Row(student, name, check.points, check.points, "PASS"))
            continue
        if cell not in (None, "not run") and 0 < earned < check.points:  # partial credit, verified
            rows.append(Row(student, name, earned, check.points, wrong))
            continue
        if cell == "not run" and wrong is None and outcome.status == sandbox.TIMED_OUT:
            rows.append(Row(student, name, check.points, check.points,
                            "PASS (results verified; the notebook ran out of time later)"))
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


def _grade_one(student, path, problem, pristine, checks, secret, root, limits) -> tuple:
    """Rows and merge notes of one submission; never raises, whatever the submission holds."""
    try:
        return _run_one(student, path, problem, pristine, checks, secret, root, limits)
    except SubmissionError as error:
        reason = str(error)
    except Exception as error:  # a submission must never stop the batch
        reason = f"could not be graded: {type(error).__name__}: {str(error)[:200]}"
    return [Row(student, n, 0, CHECKS[n].points, reason) for _, n in checks], []


def _run_one(student, path, problem, pristine, checks, secret, root, limits) -> tuple:
    if problem:
        raise SubmissionError(problem)
    merged = merge(pristine, read_submission(path))
    workdir = pathlib.Path(tempfile.mkdtemp(prefix=_safe(student) + "-", dir=root))
    for sub in ("tmp", "ipython", "runtime", "jupyter", "mpl"):
        (workdir / sub).mkdir()
    _copy_cache(workdir / "cache")
    nbformat.write(merged.notebook, str(workdir / "merged.ipynb"))
    seed = student_seed(secret, student)
    outcome = sandbox.run(workdir, _environment(workdir, seed), limits.cell_timeout, limits.wall,
                          limits.cpu, limits.memory_mb)
    _kill_strays(workdir)
    rows = _score(student, checks, cell_labels(pristine), seed, outcome,
                  _records(workdir / "results.jsonl"))
    shutil.rmtree(workdir, ignore_errors=True)
    return rows, merged.notes


def _copy_cache(target: pathlib.Path):
    """A private copy of the generated kinematics, so no run can alter the grader's."""
    from ..codegen import cache_dir

    target.mkdir()
    for source in cache_dir().glob("*kinematics*.py"):
        shutil.copy2(source, target / source.name)


def _kill_strays(workdir: pathlib.Path):
    """Kill any process still working in ``workdir`` (one that escaped its supervisor)."""
    import psutil

    for process in psutil.process_iter(["cwd"]):
        try:
            if process.info["cwd"] and pathlib.Path(process.info["cwd"]).is_relative_to(workdir):
                process.kill()
        except (psutil.Error, OSError, ValueError):
            continue


def grade_folder(folder, assignment_path, secret: int, workers: int = 2, limits: Limits = Limits(),
                 progress=None) -> tuple[list, dict]:
    """Grade every submission in ``folder``; all rows and the merge notes per student.

    Args:
        folder: the submissions (``alice.ipynb`` or ``alice/...ipynb`` per student).
        assignment_path: the pristine assignment, read once before any submission runs.
        secret: the instructor's secret seed; each student's inputs derive from it.
        workers: submissions graded at the same time.
        limits: time and memory limits of each run.
        progress: called with each student's name as their grading finishes.
    """
    from ..kinematics import kinematics_for

    kinematics_for()  # warm the generated code once, before any submission runs
    if not landlock.available():
        print("warning: Linux Landlock is not available: submissions' writes are not confined to "
              "their folders", file=sys.stderr)
    pristine = nbformat.read(str(assignment_path), as_version=4)
    checks = check_cells(pristine)
    unknown = [name for _, name in checks if name not in CHECKS]
    if unknown or not checks:
        raise SubmissionError(f"{assignment_path}: no checks, or unknown checks {unknown}")
    stem = pathlib.Path(assignment_path).stem
    submissions = find_submissions(folder, stem)
    rows, notes = [], {}
    with tempfile.TemporaryDirectory(prefix="meiosis-grading-") as root:
        with concurrent.futures.ThreadPoolExecutor(max(1, workers)) as pool:
            jobs = {pool.submit(_grade_one, s, p, why, pristine, checks, secret, root, limits): s
                    for s, p, why in submissions}
            for job in concurrent.futures.as_completed(jobs):
                student = jobs[job]
                student_rows, notes[student] = job.result()
                rows.extend(student_rows)
                if progress:
                    progress(student)
    order = {s: i for i, (s, _, _) in enumerate(submissions)}
    rows.sort(key=lambda r: (order[r.student], [n for _, n in checks].index(r.check)))
    print(f"graded {len(submissions)} submission(s) of {stem}", file=sys.stderr)
    return rows, notes
