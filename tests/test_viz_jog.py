"""Jogging: each step lands where it says, checked by forward kinematics, through move_to's IK."""

import numpy as np
import pytest

import meiosis_lab as ml
from meiosis_lab.rotations import rotx, roty, rotz
from meiosis_lab.viz.jog import jog_cartesian, jog_joint

Q = np.radians([20, 70, -100, 10, -60, 15])  # well inside the limits, away from singularities


def test_a_joint_jog_turns_one_joint_and_stops_at_its_limit(arm):
    out = jog_joint(Q, 2, np.radians(5), arm.limits)
    np.testing.assert_allclose(out - Q, np.radians([0, 0, 5, 0, 0, 0]))
    with pytest.raises(ml.JointLimitError, match="q3 would go to"):
        jog_joint(Q, 2, np.radians(90), arm.limits)  # q3 must stay below -19.3 deg
    with pytest.raises(ml.InputError, match=r"0\.\.5"):
        jog_joint(Q, 6, 0.1, arm.limits)


@pytest.mark.parametrize("axis", ["x", "y", "z"])
def test_a_cartesian_step_moves_the_tool_point_along_the_axis(axis):
    e = np.eye(3)["xyz".index(axis)]
    p0, R0 = ml.fk(Q)
    for frame, direction in (("base", e), ("tool", R0 @ e)):
        p, R = ml.fk(jog_cartesian(Q, axis, 0.01, frame))
        np.testing.assert_allclose(p - p0, 0.01 * direction, atol=1e-9)
        assert ml.eigen_angle(R, R0) < 1e-9


@pytest.mark.parametrize("axis, rot", [("rx", rotx), ("ry", roty), ("rz", rotz)])
def test_a_turn_keeps_the_tool_point_and_turns_about_the_axis(axis, rot):
    p0, R0 = ml.fk(Q)
    turn = np.asarray(rot(np.radians(5)), dtype=float)
    for frame, expected in (("base", turn @ R0), ("tool", R0 @ turn)):
        p, R = ml.fk(jog_cartesian(Q, axis, np.radians(5), frame))
        np.testing.assert_allclose(p, p0, atol=1e-9)
        assert ml.eigen_angle(R, expected) < 1e-9


def test_the_jog_is_the_solution_nearest_the_present_joints():
    q = jog_cartesian(Q, "z", -0.005, "base")
    assert np.abs(q - Q).max() < np.radians(5)  # a small step is a small joint change


def test_bad_jogs_are_refused():
    with pytest.raises(ml.InputError, match="axis must be"):
        jog_cartesian(Q, "w", 0.01)
    with pytest.raises(ml.InputError, match="frame must be"):
        jog_cartesian(Q, "x", 0.01, "world")
    with pytest.raises(ml.UnreachableError):
        jog_cartesian(Q, "y", 2.0)  # 2 m further out
