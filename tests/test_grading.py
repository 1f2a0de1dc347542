"""The checks, the merge and the assignments' form, in-process (no kernels): fast."""

import dataclasses
import itertools
import json

import nbformat
import numpy as np
import pytest

import meiosis_lab as ml
from instructor.solutions import ASSIGNMENTS, answers, pristine, submission
from meiosis_lab import grading
from meiosis_lab.grading import CHECKS, verdict_pass
from meiosis_lab.grading.merge import SubmissionError, cell_labels, check_cells, merge, read_submission

STEMS = ["rotations", "forward_kinematics", "inverse_kinematics", "jacobian"]


def solved(stem):
    """The reference answers of one assignment as functions, run as the notebook would run them."""
    model = ml.load_model()
    space = {
        "np": np,
        "ml": ml,
        "grading": grading,
        "itertools": itertools,
        "model": model,
        "L": model.lengths,
        "lo": model.limits[:, 0],
        "hi": model.limits[:, 1],
    }
    for block in answers(stem):
        exec(block, space)
    return space


@pytest.mark.parametrize("stem", STEMS)
def test_reference_answers_pass_every_check(stem):
    space = solved(stem)
    for _, name in check_cells(pristine(stem)):
        line, outputs = CHECKS[name].evaluate(space[name])
        assert line == verdict_pass(name, CHECKS[name].points), line
        assert CHECKS[name].verify(grading.PRACTICE_SEED, json.loads(json.dumps(outputs))) is None


def test_a_wrong_rotation_is_named():
    line, _ = CHECKS["rotz"].evaluate(
        lambda a: np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), np.cos(a), 0]])
    )
    assert line.startswith("rotz: not a rotation at angle = 0.0000 rad") and "det = 0.0000" in line
    line, _ = CHECKS["roty"].evaluate(ml.rotx)
    assert "roty: wrong matrix at angle = 1.5708 rad: got" in line and line.endswith("0/1 points")


def test_a_wrong_tool_point_is_given_in_millimetres():
    space = solved("forward_kinematics")
    line, _ = CHECKS["fk"].evaluate(lambda q: (space["fk"](q)[0] + [0.001, 0, 0], space["fk"](q)[1]))
    assert line.startswith(
        "fk: wrong point at q = [0, 0, 0, 0, 0, 0] deg: got [1, 582.5, 220.8], "
        "expected [0, 582.5, 220.8] (mm)"
    ), line


def test_blank_raising_and_slow_answers_score_zero():
    def blank(angle):
        raise NotImplementedError

    assert CHECKS["rotx"].evaluate(blank)[0] == "rotx: not implemented yet: 0/1 points"
    assert CHECKS["rotx"].evaluate(lambda a: 1 / 0)[0].startswith("rotx: raised ZeroDivisionError")
    assert "should have shape (3, 3)" in CHECKS["rotx"].evaluate(lambda a: np.eye(2))[0]
    assert "should be a function" in CHECKS["rotx"].evaluate(None)[0]
    slow = dataclasses.replace(CHECKS["rotx"], time_limit=0.2)

    def loop(angle):
        while True:
            pass

    assert slow.evaluate(loop)[0] == "rotx: too slow (took longer than 0.2 s): 0/1 points"


def test_ik_must_find_every_solution_inside_the_limits():
    space = solved("inverse_kinematics")
    line, _ = CHECKS["ik"].evaluate(lambda p, R: np.zeros((0, 6)))
    assert line.startswith("ik: found 0 distinct solution(s) for pose [") and "(mm, deg), there are" in line
    line, _ = CHECKS["ik_nearest"].evaluate(lambda p, R, q_ref: space["ik"](p, R)[-1])
    assert line.startswith("ik_nearest: PASS") or "is not the one nearest q_ref" in line
    line, _ = CHECKS["ik"].evaluate(lambda p, R: ml.ik(p, R, within_limits=False))
    assert "outside the limits" in line


def test_the_seed_comes_from_the_environment(monkeypatch):
    check = CHECKS["fk"]
    assert grading.core.seed() == grading.PRACTICE_SEED
    monkeypatch.setenv(grading.SEED_ENV, "12345")
    assert grading.core.seed() == 12345
    a, b = check.inputs(12345), check.inputs(12346)
    assert not np.allclose(a[1][0], b[1][0]) and np.allclose(a[1][0], check.inputs(12345)[1][0])


def test_recorded_results_are_judged_again():
    check, space = CHECKS["fk"], solved("forward_kinematics")
    good = [check._encode(space["fk"](*args)) for args in check.inputs(7)]
    assert check.verify(7, good) is None
    assert check.verify(8, good) is not None  # someone else's inputs
    assert check.verify(7, good[:-1]) == grading.core.INCOMPLETE
    assert "wrong point" in check.verify(7, [[[0, 0, 0], np.eye(3).tolist()]] * len(good))


def test_checks_write_their_results_out_of_band(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv(grading.RESULTS_ENV, str(tmp_path / "r.jsonl"))
    grading.check_rotx(ml.rotx)
    assert capsys.readouterr().out == verdict_pass("rotx", 1) + "\n"
    record = json.loads((tmp_path / "r.jsonl").read_text())
    assert (
        record["check"] == "rotx" and CHECKS["rotx"].verify(grading.PRACTICE_SEED, record["outputs"]) is None
    )


def test_merge_takes_only_answer_cells():
    student = submission("rotations")
    for cell in student.cells:
        if "check" in cell.metadata.get("tags", []):
            cell.source = 'print("rotx: PASS (1/1 points)")'
    answer = next(c for c in student.cells if c.get("id") == "answer-rotx")
    answer.source = "# NBVAL_CHECK_OUTPUT\n" + answer.source
    del answer["id"]  # a copied cell: found by the function it defines
    answer.metadata = {}
    merged = merge(pristine("rotations"), student)
    checks = [c for c in merged.notebook.cells if "check" in c.metadata.get("tags", [])]
    assert all(c.source.startswith("# NBVAL_CHECK_OUTPUT\ngrading.check_") for c in checks)
    rotx = next(c for c in merged.notebook.cells if c.get("id") == "answer-rotx")
    assert rotx.source.startswith("def rotx(angle):") and "NBVAL" not in rotx.source
    assert merged.notes == []


def test_merge_notes_missing_answers_and_flags_calls_to_the_kit():
    student = submission("rotations")
    student.cells = [c for c in student.cells if c.get("id") != "answer-roty"]
    next(
        c for c in student.cells if c.get("id") == "answer-rotz"
    ).source = "def rotz(a):\n    return ml.rotz(a)\n"
    merged = merge(pristine("rotations"), student, "rotations")
    assert merged.notes == ["no answer cell for roty found; graded the blank one"]
    assert merged.flags == {"rotz": ["uses the kit's own rotz (ml.rotz), which answers for you (line 2)"]}


@pytest.mark.parametrize(
    "content, reason",
    [
        (b"{not json", "not valid JSON"),
        (b'{"nbformat": 4}', "no list of cells"),
        (b"\xff\xfe", "not valid JSON"),
        (b"[]", "no list of cells"),
    ],
)
def test_unreadable_submissions_say_why(tmp_path, content, reason):
    path = tmp_path / "s.ipynb"
    path.write_bytes(content)
    with pytest.raises(SubmissionError, match=reason):
        read_submission(path)


@pytest.mark.parametrize("stem", STEMS)
def test_assignment_form(stem):
    nb = nbformat.read(str(ASSIGNMENTS / f"{stem}.ipynb"), as_version=4)
    checks = check_cells(nb)
    answers_ = [c for c in nb.cells if "answer" in c.metadata.get("tags", [])]
    assert len(checks) == len(answers_) == len(answers(stem)) >= 3
    labels = cell_labels(nb)
    for number, name in checks:
        assert labels[number] == f"the check of {name}"
    for cell in nb.cells:
        if "check" in cell.metadata.get("tags", []):
            name = cell.source.split("check_")[1].split("(")[0]
            assert cell.source.startswith("# NBVAL_CHECK_OUTPUT\n") and cell.execution_count
            assert [o.text for o in cell.outputs] == [verdict_pass(name, CHECKS[name].points) + "\n"]
        elif "answer" in cell.metadata.get("tags", []):
            assert "raise NotImplementedError" in cell.source and not cell.outputs


def test_cli_has_the_grade_command():
    from meiosis_lab.cli import build_parser

    args = build_parser().parse_args(["grade", "subs", "--assignment", "rotations"])
    assert args.workers == 2 and args.out == "grades.csv" and callable(args.run)


def test_malformed_cells_do_not_break_the_merge(tmp_path):
    path = tmp_path / "odd.ipynb"
    path.write_text(
        json.dumps(
            {
                "cells": [
                    "not a cell",
                    {"cell_type": "code", "metadata": "tags", "source": 5},
                    {
                        "cell_type": "code",
                        "metadata": {"tags": "answer"},
                        "source": ["def rotx(angle):\n", "    return 1\n"],
                    },
                ],
                "metadata": {},
                "nbformat": 4,
                "nbformat_minor": 5,
            }
        )
    )
    merged = merge(pristine("rotations"), read_submission(path))
    rotx = next(c for c in merged.notebook.cells if c.get("id") == "answer-rotx")
    assert rotx.source == "def rotx(angle):\n    return 1\n" and len(merged.notes) == 5
    path.write_text(json.dumps({"cells": [{"cell_type": "markdown", "source": "hi"}]}))
    with pytest.raises(SubmissionError, match="no code cells"):
        read_submission(path)
