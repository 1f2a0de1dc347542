"""The kit cannot answer for the student; a regrade gives the same grades; a killed grader resumes."""

import csv
import os
import pathlib
import signal
import subprocess
import sys
import time

import nbformat
import pytest

from instructor.solutions import ASSIGNMENTS, pristine, submission
from meiosis_lab.grading import box
from meiosis_lab.grading.grader import Limits, grade_folder

ROOT = pathlib.Path(__file__).resolve().parents[1]
COPIES = {
    "kit_call": "def fk(q):\n    return ml.fk(q)\n",
    "alias": "from meiosis_lab import fk as f\ndef fk(q):\n    return f(q)\n",
    "by_name": "def fk(q):\n    return getattr(ml, 'fk')(q)\n",
    # the scan misses it
    "hidden": "import operator\ndef fk(q):\n    return operator.attrgetter('fk')(ml)(q)\n",
}


@pytest.fixture(autouse=True, scope="module")
def _needs_a_box():
    try:
        box.detect("auto")
    except box.BackendError:
        pytest.skip("no box (bubblewrap, podman, docker) to grade in here")


def _fk_class(folder):
    folder.mkdir()
    nbformat.write(submission("forward_kinematics"), str(folder / "honest.ipynb"))
    for name, source in COPIES.items():
        nb = submission("forward_kinematics")
        next(c for c in nb.cells if c.get("id") == "answer-fk").source = source
        nbformat.write(nb, str(folder / f"{name}.ipynb"))
    nb = submission("forward_kinematics")
    next(c for c in nb.cells if c.get("id") == "answer-wrist_centre").source = (
        "from meiosis_lab.grading.kinematics import reference\n"
        "def wrist_centre(q):\n    return reference.fk_frames(q)[0][4]\n"
    )
    nbformat.write(nb, str(folder / "reference.ipynb"))


@pytest.fixture(scope="module")
def graded_twice(tmp_path_factory):
    folder = tmp_path_factory.mktemp("kit") / "subs"
    _fk_class(folder)
    limits = Limits(cell_timeout=60, wall=300)  # generous: the machine may be busy
    first = grade_folder(folder, ASSIGNMENTS / "forward_kinematics.ipynb", secret=31337, limits=limits)
    second = grade_folder(folder, ASSIGNMENTS / "forward_kinematics.ipynb", secret=31337, limits=limits)
    return first[0], second[0]


def _rows(rows, student):
    return {r.check: r for r in rows if r.student == student}


def test_answers_by_the_kit_score_zero_and_are_flagged(graded_twice):
    rows = graded_twice[0]
    assert {r.reason for r in _rows(rows, "honest").values()} == {"PASS"}
    for name in ("kit_call", "alias", "by_name"):
        fk = _rows(rows, name)["fk"]
        assert fk.points == 0 and fk.flag and fk.reason.startswith("flagged: the answer "), fk
        assert _rows(rows, name)["tool_orientation"].reason == "PASS"
    assert "uses the kit's own fk (ml.fk)" in _rows(rows, "kit_call")["fk"].flag
    assert "looks up 'fk' by name" in _rows(rows, "by_name")["fk"].flag
    wrist = _rows(rows, "reference")["wrist_centre"]
    assert wrist.points == 0 and "uses the grading package" in wrist.flag


def test_the_box_refuses_what_the_scan_missed(graded_twice):
    fk = _rows(graded_twice[0], "hidden")["fk"]
    assert fk.points == 0 and not fk.flag
    assert fk.reason.startswith(
        "raised ForbiddenCall: ml.kinematics.fk is not available while "
        "the forward_kinematics assignment is graded"
    ), fk.reason


def test_a_regrade_with_the_same_seed_gives_the_same_grades(graded_twice):
    first, second = graded_twice
    assert first == second


def test_a_killed_grader_resumes_where_it_stopped(tmp_path):
    folder = tmp_path / "subs"
    folder.mkdir()
    for name in ("ann", "ben", "cat", "dan"):
        nbformat.write(
            submission("rotations") if name != "ben" else pristine("rotations"), str(folder / f"{name}.ipynb")
        )
    (tmp_path / "seed").write_text("777\n")
    command = [
        sys.executable,
        "-m",
        "meiosis_lab",
        "grade",
        str(folder),
        "--assignment",
        "rotations",
        "--out",
        str(tmp_path / "grades.csv"),
        "--seed-file",
        str(tmp_path / "seed"),
        "--workers",
        "1",
    ]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    journal = tmp_path / "grades.csv.partial"
    grader = subprocess.Popen(
        command,
        env=env,
        stdin=subprocess.DEVNULL,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        start_new_session=True,
    )
    deadline = time.monotonic() + 600
    while time.monotonic() < deadline and (not journal.exists() or len(journal.read_text().splitlines()) < 2):
        time.sleep(0.2)
    os.killpg(grader.pid, signal.SIGKILL)  # the grader and everything it started, mid-batch
    grader.wait()
    assert not (tmp_path / "grades.csv").exists()
    done = len(journal.read_text().splitlines()) - 1
    assert 1 <= done < 4
    again = subprocess.run(
        command, env=env, stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=900
    )
    assert again.returncode == 0, again.stderr[-2000:]
    assert f"resuming: {done} submission(s) already graded" in again.stderr
    assert again.stderr.count("  graded ") == 4 - done
    with open(tmp_path / "grades.csv", newline="") as stream:
        rows = list(csv.DictReader(stream))
    totals = {}
    for row in rows:
        totals[row["student"]] = totals.get(row["student"], 0) + int(row["points"])
    assert totals == {"ann": 9, "ben": 0, "cat": 9, "dan": 9}
    assert not journal.exists()
    left = [
        f
        for c in ("pids", "memory", "cpu", "freezer")
        if os.path.isdir(f"/sys/fs/cgroup/{c}")
        for f in os.listdir(f"/sys/fs/cgroup/{c}")
        if f.startswith(f"meiosis-grading-{grader.pid}-")
    ]
    assert left == []  # the killed grader's groups were swept by the next run


def test_the_unsafe_backend_still_grades_honest_work(tmp_path):
    """Only with --unsafe, and only honest notebooks here: the same scores without a box."""
    nbformat.write(submission("rotations"), str(tmp_path / "honest.ipynb"))
    rows, _ = grade_folder(
        tmp_path,
        ASSIGNMENTS / "rotations.ipynb",
        secret=5,
        backend="unsafe",
        limits=Limits(cell_timeout=60, wall=300),
    )
    assert [r.reason for r in rows] == ["PASS"] * 6 and sum(r.points for r in rows) == 9


def test_the_sweep_kills_what_a_dead_graders_group_still_holds():
    """A box whose grader was SIGKILLed can outlive it for a moment: the next run's sweep kills it and
    removes the group, in every hierarchy (found failing in CI: the groups stayed)."""
    from meiosis_lab.grading import cgroups

    if not cgroups.available():
        pytest.skip("no writable control-group hierarchy here")
    gone = subprocess.Popen(["true"])
    gone.wait()  # a pid that no longer exists stands for the killed grader
    name = f"meiosis-grading-{gone.pid}-1"
    group = cgroups.Group.create(name, pids=8, memory_bytes=64 << 20, cpus=0.5)
    inside = subprocess.Popen(["sleep", "300"], preexec_fn=group.join)
    try:
        assert group.members() == [inside.pid]
        removed = cgroups.sweep()
        assert inside.wait(timeout=10) == -signal.SIGKILL
        assert sorted(removed) == sorted(str(f) for f in group.folders.values())
        assert not any(f.exists() for f in group.folders.values())
    finally:
        inside.kill()
        group.kill()
        group.remove()
