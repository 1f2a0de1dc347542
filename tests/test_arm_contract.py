"""The one ``Arm`` contract (``meiosis_lab/arm.py``), the same cases on ``SimArm`` and on
``RealArm`` over the emulated bus: the same exceptions for the same refusals (nothing moves),
the same IK seed, one unit for speed, a ``Tracking`` record from ``follow``, and arrival."""

import numpy as np
import pytest

import meiosis_lab as ml
from meiosis_lab.arm import ARRIVAL_TICKS, MoveRecord, Tracking, available_torque, holding_torque
from meiosis_lab.hardware import EmulatedBus, RealArm
from meiosis_lab.model import default_model
from meiosis_lab.sim import SimArm

MODEL = default_model()
Q_A = np.radians([20, 70, -100, 10, -60, 15])
Q_B = np.radians([-25, 80, -95, -10, -50, 20])


@pytest.fixture(scope="module")
def emu():
    with EmulatedBus() as e:
        yield e


@pytest.fixture(scope="module", params=["SimArm", "RealArm"])
def arm(request):
    if request.param == "SimArm":
        sim = SimArm(scene=False, record=False)
        sim.move_joints(Q_A)  # at rest, so that "nothing moved" is a fair test
        yield sim
    else:
        emu = request.getfixturevalue("emu")
        with RealArm(emu.port) as real:
            real.move_joints(Q_A)
            yield real


def true_q(arm):
    """The joint angles the physics has [rad] (6,): MuJoCo's, or the emulator's."""
    if isinstance(arm, SimArm):
        return arm.data.qpos[arm.arm.qpos_ids].copy()
    return np.array(arm_emulator(arm).state()["coords"][:6])


def arm_emulator(arm):
    return arm._emulator


@pytest.fixture(autouse=True)
def _attach(request, arm):
    if isinstance(arm, RealArm):
        arm._emulator = request.getfixturevalue("emu")


def nothing_moves(arm, call, error, match):
    before = true_q(arm)
    with pytest.raises(error, match=match):
        call()
    assert np.abs(true_q(arm) - before).max() < np.radians(0.5)


def test_one_unit_for_speed(arm):
    expected = 0.5 * MODEL.ax12a["no_load_speed"] / MODEL.reductions  # [rad/s] at the joints
    np.testing.assert_allclose(arm.max_speed, expected, rtol=1e-12)
    np.testing.assert_allclose(arm.path_bounds()[1], expected, rtol=1e-12)


@pytest.mark.parametrize(
    "case, error, match",
    [
        ("gripper", ml.JointLimitError, r"gripper width 90.0 mm is outside its range"),
        ("limits", ml.JointLimitError, r"joint 3|joint3"),
        ("too short", ml.SpeedLimitError, r"too short: joint ?1 would need"),
        ("out of reach", ml.UnreachableError, r"."),
        ("cannot hold", ml.TorqueLimitError, r"joint2 would need \d\.\d\d N m to hold this pose"),
    ],
)
def test_the_same_refusals_before_anything_moves(arm, case, error, match):
    calls = {
        "gripper": lambda: arm.grip(90.0),
        "limits": lambda: arm.move_joints(np.radians([0, 60, -10, 0, -50, 0])),
        "too short": lambda: arm.move_joints(arm.goal + np.radians([90, 0, 0, 0, 0, 0]), duration=0.1),
        "out of reach": lambda: arm.move_to([0, 900, 200, -90, 0, 0]),
        "cannot hold": lambda: arm.move_joints(np.radians([0, 12, -20, 0, -90, 0])),
    }
    nothing_moves(arm, calls[case], error, match)
    assert issubclass(error, ml.MeiosisError)


def test_a_pose_it_cannot_hold_is_the_one_gravity_says(arm):
    q = np.radians([0, 12, -20, 0, -90, 0])  # stretched out, nearly level
    need, have = np.abs(holding_torque(q, MODEL)), available_torque(MODEL)
    assert need[1] > 0.9 * have[1]  # joint 2 at its stall torque (lab 05)
    tau = holding_torque(Q_A, MODEL, 0.05) - holding_torque(Q_A, MODEL)
    J = ml.jacobian(Q_A)
    np.testing.assert_allclose(tau, 0.05 * 9.81 * J[2], rtol=1e-3, atol=1e-9)  # m g z: J^T


def test_move_joints_arrives_and_records_the_move(arm):
    arm.move_joints(Q_A)
    np.testing.assert_array_equal(arm.goal, Q_A)
    tick = MODEL.ax12a["resolution"] / MODEL.reductions
    assert np.all(np.abs(true_q(arm) - Q_A) <= (ARRIVAL_TICKS + 0.5) * tick)
    record = arm.last_move
    assert isinstance(record, MoveRecord) and record.still
    np.testing.assert_allclose(record.goal[:6], Q_A, atol=0.6 * tick.max())


def test_move_to_seeds_ik_with_the_last_goal(arm):
    arm.move_joints(Q_B)
    target = ml.pose_to_vector(*ml.fk(Q_A))
    p, R = ml.vector_to_pose(target)
    expected = ml.ik_nearest(p, R, Q_B)
    arm.move_to(target)
    np.testing.assert_allclose(arm.goal, expected, atol=1e-9)


def test_follow_returns_a_tracking_record(arm):
    t = np.linspace(0, 1.0, 51)
    q = Q_A + np.outer(np.sin(np.pi * t / 2), np.radians([5, 3, -3, 5, 4, 5]))
    tracking = arm.follow(t, q)
    assert isinstance(tracking, Tracking) and len(tracking.t) >= 1
    assert tracking.q.shape == tracking.q_desired.shape and tracking.q.shape[1] == 6
    assert tracking.position_error[-1] < 3.0  # [mm] at the end, once arrived
    np.testing.assert_allclose(arm.goal, q[-1])


def test_a_missed_arrival_names_joint_error_and_reason():
    from meiosis_lab.arm import arrival_error

    tick = MODEL.ax12a["resolution"] / MODEL.reductions
    error = np.zeros(6)
    error[1] = -5 * tick[1]
    miss = arrival_error(ml.arm.JOINT_NAMES, error, tick, ["friction band"] + ["saturated servo"] * 5)
    assert isinstance(miss, ml.ArrivalError) and isinstance(miss, ml.MeiosisError)
    assert miss.joint == "joint2" and miss.reason == "saturated servo"
    assert miss.error == pytest.approx(error[1])
    assert "joint2 stopped -0.98 deg (5.0 ticks)" in str(miss)
    assert arrival_error(ml.arm.JOINT_NAMES, error / 5, tick, ["x"] * 6) is None
