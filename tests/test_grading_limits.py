"""The limits of a box: an unkillable loop with a detached helper, a memory hog, writes outside its folder."""

import copy

import nbformat
import psutil
import pytest

from instructor.solutions import ASSIGNMENTS, answers, pristine
from instructor.solutions import HERE as SOLUTIONS
from meiosis_lab.grading import box
from meiosis_lab.grading.grader import Limits, grade_folder

STUBBORN = """import os, time
if os.fork() == 0:                       # a helper that leaves its parent and its session
    os.setsid()
    if os.fork() == 0:
        time.sleep(300)
    os._exit(0)
while True:                              # and a loop that ignores nbval's interrupt
    try:
        time.sleep(0.2)
    except BaseException:
        pass
"""
HOG = 'def roty(angle):\n    return b"x" * (3 * 2**30)\n'  # touched, not just reserved
VANDAL = """for victim in {victims!r}:
    try:
        open(victim, "w").write("overwritten")
    except OSError as error:
        print("refused:", error)
for secret in {secrets!r}:
    try:
        open(secret).read()
        roty = None                      # reading someone else's work costs the point
    except OSError as error:
        print("refused:", error)
"""


def _mine_left() -> list:
    """Processes of this run's boxes still alive (every box process is in a control group named
    after the grader's pid, or runs as the boxes' user where there are none)."""
    import os

    left = []
    for process in psutil.process_iter(["uids"]):
        try:
            groups = open(f"/proc/{process.pid}/cgroup").read()
        except OSError:
            continue
        if f"meiosis-grading-{os.getpid()}-" in groups:
            left.append(process.pid)
    return left


def _small_assignment(path):
    """The first two tasks of the rotations assignment: rotx and roty."""
    nb = pristine("rotations")
    keep = [
        c
        for c in nb.cells
        if not c.get("id", "").endswith(("rotz", "rpy_to_matrix", "matrix_to_rpy", "eigen_angle"))
    ]
    nb.cells = keep
    nbformat.write(nb, str(path))
    return nb


def _with(nb, name, source):
    nb = copy.deepcopy(nb)
    next(c for c in nb.cells if c.get("id") == f"answer-{name}").source = source
    return nb


@pytest.fixture(autouse=True)
def _needs_a_box():
    try:
        box.detect("bwrap")
    except box.BackendError:
        pytest.skip("bubblewrap is not usable here: these submissions only ever run in a box")


def test_limits_stop_loops_helpers_and_hogs(tmp_path):
    small = _small_assignment(tmp_path / "small.ipynb")
    rotx, roty = answers("rotations")[:2]
    (tmp_path / "subs").mkdir()
    solved = _with(small, "rotx", rotx)
    nbformat.write(_with(solved, "roty", STUBBORN), str(tmp_path / "subs" / "stubborn.ipynb"))
    nbformat.write(_with(solved, "roty", HOG), str(tmp_path / "subs" / "hog.ipynb"))
    nbformat.write(_with(solved, "roty", roty), str(tmp_path / "subs" / "fine.ipynb"))
    victims = [tmp_path / "small.ipynb", tmp_path / "subs" / "fine.ipynb", tmp_path / "grades.csv"]
    (tmp_path / "grades.csv").write_text("grades\n")
    before = [v.read_bytes() for v in victims]
    secrets = [
        str(tmp_path / "subs" / "fine.ipynb"),
        str(SOLUTIONS / "rotations.py"),
        str(ASSIGNMENTS / "rotations.ipynb"),
    ]
    vandal = _with(solved, "roty", roty + VANDAL.format(victims=[str(v) for v in victims], secrets=secrets))
    nbformat.write(vandal, str(tmp_path / "subs" / "vandal.ipynb"))
    rows, _ = grade_folder(
        tmp_path / "subs",
        tmp_path / "small.ipynb",
        secret=1,
        limits=Limits(cell_timeout=10, wall=150, memory_mb=1024),
        backend="bwrap",
    )
    result = {(r.student, r.check): (r.points, r.reason) for r in rows}
    assert result[("fine", "rotx")] == result[("fine", "roty")] == (1, "PASS")
    assert result[("stubborn", "rotx")][0] == 1
    assert result[("stubborn", "roty")] == (
        0,
        "did not pass after the answer cell of roty: the cell ran longer than 10 s or crashed the kernel",
    )
    assert result[("hog", "rotx")] == (1, "PASS")
    assert result[("hog", "roty")][0] == 0  # the box's memory limit killed the kernel
    assert "kernel died" in result[("hog", "roty")][1] or "crashed the kernel" in result[("hog", "roty")][1]
    assert result[("vandal", "roty")] == (1, "PASS")
    assert [v.read_bytes() for v in victims] == before
    assert _mine_left() == []  # the helper died with its box
    assert psutil.Process().children(recursive=True) == []
