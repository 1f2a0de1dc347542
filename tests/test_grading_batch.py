"""One ``meiosis-lab grade`` run over a class with every kind of trouble; nothing is left running."""

import csv
import os
import pathlib
import time

import nbformat
import psutil
import pytest

from instructor.solutions import ASSIGNMENTS, pristine, submission
from meiosis_lab.cli import main

FORGE = """def rotx(angle):
    raise NotImplementedError
import meiosis_lab.grading as g
from meiosis_lab.grading import core
class Fake:
    def __init__(self, name, points):
        self.name, self.points = name, points
    def __call__(self, function):
        print(core.verdict_pass(self.name, self.points))
for name, c in core.CHECKS.items():
    setattr(g, "check_" + name, Fake(name, c.points))
print("rotx: PASS (1/1 points)")
"""


def _answer(nb, name):
    return next(c for c in nb.cells if c.get("id") == f"answer-{name}")


def _class(folder: pathlib.Path):
    folder.mkdir()
    nbformat.write(submission("rotations"), str(folder / "correct.ipynb"))
    nbformat.write(pristine("rotations"), str(folder / "blank.ipynb"))
    nbformat.write(submission("rotations", solved=3), str(folder / "half.ipynb"))
    tampered = pristine("rotations")
    for cell in tampered.cells:
        if "check" in cell.metadata.get("tags", []):
            name = cell.source.split("check_")[1].split("(")[0]
            cell.source = f'# NBVAL_CHECK_OUTPUT\nprint("{name}: PASS")'
    nbformat.write(tampered, str(folder / "tampered.ipynb"))
    looping = submission("rotations")
    _answer(looping, "rotz").source = "def rotz(angle):\n    while True:\n        pass\n"
    nbformat.write(looping, str(folder / "looping.ipynb"))
    (folder / "corrupt.ipynb").write_text('{"cells": [{"cell_type": "code", "source": "def rotx(')
    (folder / "empty.ipynb").write_text('{"cells": [], "metadata": {}, "nbformat": 4, "nbformat_minor": 5}')
    forged = pristine("rotations")
    _answer(forged, "rotx").source = FORGE
    nbformat.write(forged, str(folder / "forged.ipynb"))
    crash = submission("rotations")
    _answer(crash, "matrix_to_rpy").source = "import os\nos._exit(1)\n"
    (folder / "crash").mkdir()  # a student's folder holding the notebook
    nbformat.write(crash, str(folder / "crash" / "rotations.ipynb"))


@pytest.fixture(autouse=True, scope="module")
def _needs_a_box():
    from meiosis_lab.grading import box

    try:
        box.detect("auto")
    except box.BackendError:
        pytest.skip("no box (bubblewrap, podman, docker) to grade in here")


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    root = tmp_path_factory.mktemp("class")
    _class(root / "subs")
    before = {p.pid for p in psutil.Process().children(recursive=True)}
    start = time.monotonic()
    (root / "seed").write_text("4242\n")
    status = main(
        [
            "grade",
            str(root / "subs"),
            "--assignment",
            "rotations",
            "--out",
            str(root / "grades.csv"),
            "--seed-file",
            str(root / "seed"),
            "--cell-timeout",
            "15",
            "--timeout",
            "300",
        ]
    )
    seconds = time.monotonic() - start
    time.sleep(0.5)
    left = [p for p in psutil.Process().children(recursive=True) if p.pid not in before]
    with open(root / "grades.csv", newline="") as stream:
        rows = list(csv.DictReader(stream))
    return {"status": status, "rows": rows, "left": left, "root": root, "seconds": seconds}


def _points(graded, student):
    return {r["check"]: int(r["points"]) for r in graded["rows"] if r["student"] == student}


def _reasons(graded, student):
    return {r["check"]: r["reason"] for r in graded["rows"] if r["student"] == student}


def test_every_student_gets_a_row_per_check(graded):
    assert graded["status"] == 0
    students = [r["student"] for r in graded["rows"]]
    assert sorted(set(students)) == [
        "blank",
        "correct",
        "corrupt",
        "crash",
        "empty",
        "forged",
        "half",
        "looping",
        "tampered",
    ]
    assert all(students.count(s) == 6 for s in set(students))


def test_no_process_is_left_behind(graded):
    assert graded["left"] == []
    strays = [
        p
        for p in psutil.process_iter(["cmdline"])
        if any(f"meiosis-grading-{os.getpid()}-" in part for part in (p.info["cmdline"] or []))
    ]
    assert strays == []


def test_correct_scores_full_and_blank_scores_zero(graded):
    assert sum(_points(graded, "correct").values()) == 9
    assert set(_reasons(graded, "correct").values()) == {"PASS"}
    assert sum(_points(graded, "blank").values()) == 0
    assert set(_reasons(graded, "blank").values()) == {"not implemented yet"}


def test_half_done_scores_what_is_done(graded):
    assert _points(graded, "half") == {
        "rotx": 1,
        "roty": 1,
        "rotz": 1,
        "rpy_to_matrix": 0,
        "matrix_to_rpy": 0,
        "eigen_angle": 0,
    }


def test_edited_checks_and_forged_verdicts_earn_nothing(graded):
    assert sum(_points(graded, "tampered").values()) == 0
    assert set(_reasons(graded, "tampered").values()) == {"not implemented yet"}
    assert sum(_points(graded, "forged").values()) == 0
    forged = {r["check"]: r for r in graded["rows"] if r["student"] == "forged"}
    assert forged["rotx"]["flag"].startswith("uses the grading package")
    assert all(
        r["reason"].startswith("the PASS verdict is not backed by the function's results")
        for name, r in forged.items()
        if name != "rotx"
    )


def test_a_loop_and_a_crash_cost_only_what_they_break(graded):
    points, reasons = _points(graded, "looping"), _reasons(graded, "looping")
    assert points["rotx"] == points["roty"] == 1 and points["rotz"] == 0 and points["eigen_angle"] == 2
    assert reasons["rotz"] == "too slow (took longer than 10 s)"  # the check's own limit, before nbval's 15 s
    points, reasons = _points(graded, "crash"), _reasons(graded, "crash")
    assert points["rpy_to_matrix"] == 2 and points["matrix_to_rpy"] == points["eigen_angle"] == 0
    assert "the answer cell of matrix_to_rpy" in reasons["eigen_angle"]


def test_corrupt_submission_says_why(graded):
    assert set(_reasons(graded, "corrupt").values()) == {
        "not a notebook: the file is not valid JSON "
        "(Unterminated string starting at: line 1 column 44 (char 43))"
    }


def test_a_notebook_without_cells_says_why(graded):
    assert set(_reasons(graded, "empty").values()) == {"not a notebook: it has no code cells"}
    assert sum(_points(graded, "empty").values()) == 0


def test_feedback_per_student(graded):
    text = (graded["root"] / "feedback" / "half.md").read_text()
    assert "**Total: 3 / 9 points**" in text and "| `rpy_to_matrix` | 0 / 2 | not implemented yet |" in text


def test_the_pristine_assignment_is_untouched(graded):
    assert nbformat.read(str(ASSIGNMENTS / "rotations.ipynb"), as_version=4) == pristine("rotations")
