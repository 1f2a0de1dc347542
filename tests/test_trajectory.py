"""Trajectories: exact ends, the servos' speed never exceeded, limits kept, clear errors."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import meiosis_lab as ml
from meiosis_lab.model import default_model
from meiosis_lab.trajectory import arc, check_trajectory, joint_trajectory, line, servo_speed

ARM = default_model()
LO, HI = ARM.limits.T


def inside(fractions):
    return LO + (HI - LO) * (0.05 + 0.9 * np.asarray(fractions))


unit6 = st.lists(st.floats(0, 1), min_size=6, max_size=6)


@settings(max_examples=25, deadline=None)
@given(unit6, unit6, st.sampled_from(["cubic", "quintic"]))
def test_joint_trajectories_end_exactly_and_stay_within_servo_speed(a, b, kind):
    q0, q1 = inside(a), inside(b)
    traj = joint_trajectory(q0, q1, kind=kind, model=ARM)
    np.testing.assert_allclose(traj.q[0], q0, atol=1e-12)
    np.testing.assert_allclose(traj.q[-1], q1, atol=1e-12)
    assert np.all(np.abs(traj.qd) <= servo_speed(ARM) * (1 + 1e-9))
    assert np.all(traj.q >= LO - 1e-12) and np.all(traj.q <= HI + 1e-12)
    if len(traj.t) < 50:  # too few samples for finite differences to mean much
        return
    # the tabulated speed is the derivative of the positions
    np.testing.assert_allclose(
        np.gradient(traj.q, traj.t, axis=0)[1:-1], traj.qd[1:-1], atol=0.02 * servo_speed(ARM).max()
    )


def test_acceleration_limit_sets_the_duration():
    q0, q1 = ARM.home, ARM.home + np.radians([40, 0, 0, 0, 0, 0])
    traj = joint_trajectory(q0, q1, amax=5.0, model=ARM)
    assert np.abs(traj.qdd).max() <= 5.0 * (1 + 1e-3)
    with pytest.raises(ml.JointLimitError, match=r"joint 1 needs .* s too short"):
        joint_trajectory(q0, q1, duration=0.2, amax=5.0, model=ARM)


def test_too_fast_names_the_joint_and_the_excess():
    q1 = ARM.home + np.radians([0, 0, 60, 0, 0, 0])
    with pytest.raises(
        ml.JointLimitError,
        match=r"joint 3 would move at .* rad/s .* faster "
        r"than its servo allows",
    ):
        joint_trajectory(ARM.home, q1, duration=0.1, model=ARM)


def test_outside_the_limits_names_the_joint_and_by_how_much():
    q1 = ARM.home.copy()
    q1[2] = np.radians(-10)
    with pytest.raises(ml.JointLimitError, match=r"joint 3: -10.00 deg .* by 9.30 deg"):
        joint_trajectory(ARM.home, q1, model=ARM)


def test_line_is_straight_with_slerped_orientation_and_servo_speed():
    p0, R0 = ml.fk(ARM.home)
    R1 = R0 @ ml.rotx(np.radians(10)) @ ml.rotz(np.radians(15))
    p1 = p0 + [0.08, 0.05, -0.03]
    traj = line(p0, R0, p1, R1, ARM.home, model=ARM)
    p, R = ml.fk(traj.q)
    u = (p - p0) @ (p1 - p0) / np.dot(p1 - p0, p1 - p0)
    assert np.abs(p - (p0 + np.outer(u, p1 - p0))).max() < 1e-9
    assert np.degrees(ml.eigen_angle(R[-1], R1)) < 1e-6
    assert np.all(np.abs(traj.qd) <= servo_speed(ARM))
    angle = np.degrees(ml.eigen_angle(R0, R))
    assert np.all(np.diff(angle) >= -1e-9)  # the slerp turns monotonically


def test_arc_stays_on_its_circle():
    p0, R0 = ml.fk(ARM.home)
    centre = p0 + [0, 0.05, 0]
    traj = arc(centre, [0, 0, 1], p0, np.pi, R0, R0, ARM.home, model=ARM)
    p, _ = ml.fk(traj.q)
    np.testing.assert_allclose(np.linalg.norm(p - centre, axis=1), 0.05, atol=1e-9)
    np.testing.assert_allclose(p[-1], p0 + [0, 0.1, 0], atol=1e-9)


def test_unreachable_line_and_bad_scaling():
    p0, R0 = ml.fk(ARM.home)
    with pytest.raises(ml.MeiosisError, match=r"out of reach|outside the joint limits"):
        line(p0, R0, p0 + [0, 2.0, 0], R0, ARM.home, model=ARM)
    with pytest.raises(ml.InputError, match="time scaling"):
        joint_trajectory(ARM.home, ARM.home, kind="septic", model=ARM)


def test_check_trajectory_catches_a_hand_made_overspeed():
    traj = joint_trajectory(ARM.home, ARM.home + np.radians([30, 0, 0, 0, 0, 0]), model=ARM)
    with pytest.raises(ml.JointLimitError, match=r"joint 1 .* \(.* %\) faster"):
        check_trajectory(traj, vmax=servo_speed(ARM, 0.5), model=ARM)


@pytest.mark.parametrize(
    "change, message",
    [
        ({"p0": "0, 0.3, 0.1"}, "p0 must be a tool point"),
        ({"p1": [0.0, np.nan, 0.1]}, "p1 must be a tool point .* no NaN"),
        ({"R0": np.eye(2)}, "R0 must be a rotation matrix"),
        ({"q_ref": [0.0] * 5}, "q_ref must be joint angles"),
        ({"duration": -1.0}, r"duration must be a duration \[s\] in \(0"),
        ({"kind": ["cubic"]}, "kind must be one of"),
        ({"vmax": [1.0, 2.0]}, "vmax must be joint speed limits"),
        ({"dt": 0.0}, r"dt must be a time step \[s\] in \(0, 1\]"),
    ],
)
def test_a_line_names_its_bad_argument(change, message):
    q = default_model().home
    p, R = ml.fk(q)
    args = {"p0": p, "R0": R, "p1": p + [0.0, 0.0, 0.01], "R1": R, "q_ref": q, **change}
    with pytest.raises(ml.InputError, match=message):
        line(**args)


def test_an_arc_and_a_check_name_their_bad_argument():
    q = default_model().home
    p, R = ml.fk(q)
    with pytest.raises(ml.InputError, match="axis must be a non-zero direction"):
        arc(p + [0.0, 0.01, 0.0], [0.0, 0.0, 0.0], p, 1.0, R, R, q)
    with pytest.raises(ml.InputError, match=r"angle must be the arc's angle \[rad\]"):
        arc(p + [0.0, 0.01, 0.0], [0.0, 0.0, 1.0], p, np.inf, R, R, q)
    with pytest.raises(ml.InputError, match="traj must be a Trajectory"):
        check_trajectory({"t": [0.0], "q": [q]})


def test_a_joint_trajectory_checks_dt_before_using_it():
    home = default_model().home
    with pytest.raises(ml.InputError, match=r"dt must be a time step \[s\] \(one number\)"):
        joint_trajectory(home, home + 0.01, dt="0.002")
