"""Partial credit: a judge's ``Partial`` earns part of a check's points, the same in the kernel
(``evaluate``) and in the grader's re-judging (``score``), with a reason and a hint."""

import json

import numpy as np
import pytest

from meiosis_lab import grading
from meiosis_lab.grading import CHECKS, Check, Failure, Partial
from meiosis_lab.grading.two_link import hand_reference, wrist_reference


def _points(line: str) -> int:
    return int(line.rsplit(": ", 1)[1].split("/")[0])


def _both(name, function):
    """The kernel's verdict line and the grader's (points, reason) for the same outputs."""
    line, outputs = CHECKS[name].evaluate(function)
    return line, CHECKS[name].score(grading.PRACTICE_SEED, json.loads(json.dumps(outputs)))


HALF = {
    "elbow_point": lambda s, a: np.array([a * np.cos(np.radians(s)), 0.0]),
    "hand_point": lambda s, e, a, b: hand_reference(s, e, a, b) * [1, 0],
    "wrist_in_plane": lambda q2, q3: wrist_reference(q2, q3) - [0, 220.8],
    "reach_ring": lambda a, b: np.array([a - b, a + b]),
    "two_link_ik": lambda x, y, a, b: np.array([[0.0, 0.0], [0.0, 0.0]]) + 0,
    "split_pose": lambda v: (np.asarray(v[:3]) / 1000, np.asarray(v[3:])),
    "pose_down_at": lambda x, y, z: np.array([x, y, z, -90.0, 0.0, 0.0]),
    "pose_of": lambda q: np.zeros(6),
}


@pytest.mark.parametrize("name", sorted(set(HALF) - {"two_link_ik", "pose_of"}))
def test_half_right_earns_part_and_kernel_and_grader_agree(name):
    line, (points, reason) = _both(name, HALF[name])
    assert 0 < _points(line) < CHECKS[name].points, line
    assert points == _points(line) and reason and reason in line
    assert "hint" in reason.lower()


@pytest.mark.parametrize("name", ["two_link_ik", "pose_of"])
def test_all_wrong_earns_nothing(name):
    line, (points, reason) = _both(name, HALF[name])
    assert _points(line) == 0 and points == 0 and reason


def test_one_ik_branch_earns_half():
    def one_branch(x, y, a, b):
        e = np.arccos((x**2 + y**2 - a**2 - b**2) / (2 * a * b))
        s = np.arctan2(y, x) - np.arctan2(b * np.sin(e), a + b * np.cos(e))
        return np.degrees([[s, e], [s + 1.0, -e]])

    line, (points, reason) = _both("two_link_ik", one_branch)
    assert points == _points(line) == 2 and "one of the two answers" in reason


def test_fewest_points_over_the_inputs_and_a_failure_stops_at_zero():
    def judge(args, output):
        if output == "half":
            raise Partial(f"half at {args[0]}; hint: more", 1 + (args[0] > 0))
        if output == "wrong":
            raise Failure("wrong")

    check = Check("toy_partial", 3, lambda rng: [(k,) for k in range(3)], judge, encode=lambda out: out)
    line, outputs = check.evaluate(lambda k: "half")
    assert line == "toy_partial: half at 0; hint: more: 1/3 points"
    assert check.score(grading.PRACTICE_SEED, outputs) == (1, "half at 0; hint: more")
    assert check.verify(grading.PRACTICE_SEED, outputs) == "half at 0; hint: more"
    line, outputs = check.evaluate(lambda k: "half" if k < 2 else "wrong")
    assert line == "toy_partial: wrong: 0/3 points" and check.score(grading.PRACTICE_SEED, outputs) == (
        0,
        "wrong",
    )
    assert check.evaluate(lambda k: "right")[0] == "toy_partial: PASS (3/3 points)"
    assert check.score(grading.PRACTICE_SEED, ["right"] * 3) == (3, None)
    assert check.score(grading.PRACTICE_SEED, ["right"]) == (0, grading.core.INCOMPLETE)


def test_a_judge_giving_full_points_as_partial_is_a_bug():
    check = Check(
        "toy_partial_bug", 2, lambda rng: [(0,)], lambda args, output: (_ for _ in ()).throw(Partial("x", 2))
    )
    assert "raised ValueError" in check.evaluate(lambda k: 0)[0]
    assert check.score(0, [0])[0] == 0


def test_unit_slips_are_named():
    line, _ = _both("elbow_point", lambda s, a: np.array([a * np.cos(s), a * np.sin(s)]))
    assert "np.radians" in line and line.endswith("0/2 points")
    line, _ = _both("hand_point", lambda s, e, a, b: hand_reference(s, 0, a, 0) + hand_reference(e, 0, b, 0))
    assert "measured from the upper arm" in line

    def radians(x, y, a, b):
        e = np.arccos((x**2 + y**2 - a**2 - b**2) / (2 * a * b))
        return np.array(
            [[np.arctan2(y, x) - np.arctan2(b * np.sin(k), a + b * np.cos(k)), k] for k in (e, -e)]
        )

    assert "in radians" in _both("two_link_ik", radians)[0]
    line, _ = _both("pose_of", lambda q: np.concatenate([np.zeros(3), np.zeros(3)]))
    assert line.endswith("0/2 points")
