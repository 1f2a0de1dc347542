"""SimArm: the Arm interface on MuJoCo, checked before anything moves."""

import numpy as np
import pytest

import meiosis_lab as ml
from meiosis_lab.sim import SimArm


@pytest.fixture(scope="module")
def sim():
    return SimArm()


def test_starts_at_home_and_moves_to_joint_goals(sim):
    np.testing.assert_allclose(sim.q, sim.arm.home, atol=0.05)
    goal = sim.arm.home + np.radians([20, -10, 15, 30, 10, -20])
    sim.move_joints(goal)
    assert np.abs(sim.q - goal).max() < np.radians(6)  # position servos sag under gravity
    t, q, commanded = sim.record.arrays()
    assert len(t) == len(q) == len(commanded) and np.all(np.diff(t) > 0)
    lo, hi = sim.arm.limits.T
    assert np.all(commanded >= lo) and np.all(commanded <= hi)


def test_moves_never_outrun_the_servos(sim):
    sim.move_joints(sim.arm.home)
    t, _, goal = sim.record.arrays()
    speed = np.abs(np.diff(goal, axis=0)) / np.diff(t)[:, None]
    assert np.all(speed <= sim.max_speed * (1 + 1e-6))
    with pytest.raises(ml.SpeedLimitError, match="too short: joint 1 would need"):
        sim.move_joints(sim.arm.home + np.radians([90, 0, 0, 0, 0, 0]), duration=0.1)


def test_move_to_pose_vector_and_grip(sim):
    sim.move_to([0, 300, 100, 180, 0, 0])
    p, _R = ml.fk(sim.q)
    assert np.linalg.norm(p - [0, 0.3, 0.1]) < 0.04  # without gravity compensation it sags
    sim.grip(40)
    finger = sim.data.qpos[sim.mj_model.joint("finger_left").qposadr[0]]
    assert sim.arm.finger_to_width(finger) == pytest.approx(0.040, abs=1e-3)


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda a: a.move_joints(np.zeros(6)), r"joint 3: 0.00 deg is outside its limits -150.6 to -19.3"),
        (lambda a: a.move_joints(np.full(6, np.nan)), "NaN"),
        (lambda a: a.move_joints(np.zeros(5)), "shape"),
        (lambda a: a.grip(5), r"gripper width 5 mm is outside its range"),
        (lambda a: a.move_to([0, 2000, 0, 0, 0, 0]), "out of reach"),
    ],
)
def test_bad_commands_move_nothing(sim, call, message):
    before, steps = sim.q, len(sim.record.time)
    with pytest.raises(ValueError, match=message):
        call(sim)
    assert len(sim.record.time) == steps
    np.testing.assert_array_equal(sim.q, before)


# Closed loop: a quintic across the workspace, with and without gravity compensation.
from meiosis_lab.servo import ServoParams, read_csv, servo_model, write_csv  # noqa: E402
from meiosis_lab.trajectory import joint_trajectory, servo_speed  # noqa: E402


def across_the_workspace(arm):
    _, R = ml.fk(arm.home)
    qa = ml.ik_nearest(np.array([-0.12, 0.22, 0.19]), R, arm.home)
    qb = ml.ik_nearest(np.array([0.12, 0.40, 0.19]), R, arm.home)
    return joint_trajectory(qa, qb, vmax=servo_speed(arm, 0.25), dt=arm.mj_model.opt.timestep)


@pytest.fixture(scope="module")
def tracked():
    out = {}
    for mode in (None, "offset", "feedforward", "torque"):
        arm = SimArm(scene=False, compensation=mode, record=False)
        out[mode] = arm.track(across_the_workspace(arm.arm), settle=0.5)
    return out


def test_gravity_compensation_measurably_reduces_the_tracking_error(tracked):
    plain, offset, torque = tracked[None], tracked["offset"], tracked["torque"]
    assert plain.max_mm > 30 and plain.position_error[-1] > 30  # it sags ~4 cm
    assert offset.max_mm < 0.4 * plain.max_mm and offset.rms_mm < 0.25 * plain.rms_mm
    assert offset.position_error[-1] < 3 and offset.angle_error[-1] < 1
    assert offset.max_mm == pytest.approx(torque.max_mm, rel=0.1)  # the offset is as good
    assert not plain.meets() and offset.saturated == 0


def test_inverse_dynamics_feedforward_meets_the_requirement(tracked):
    ff, offset = tracked["feedforward"], tracked["offset"]
    assert ff.max_mm < 0.3 * offset.max_mm and ff.max_mm < 1.5 and ff.max_deg < 5.0


def _reported_by_notebook_08():
    """The tracking errors lab 08 stores in its check cell: {mode: (max mm, max deg)}."""
    import pathlib
    import re

    import nbformat

    path = pathlib.Path(__file__).parents[1] / "notebooks" / "08_closed_loop_control.ipynb"
    text = "".join(
        o.get("text", "")
        for c in nbformat.read(path, as_version=4).cells
        if c.cell_type == "code" and c.source.startswith("# NBVAL_CHECK_OUTPUT")
        for o in c.outputs
    )
    rows = re.findall(r"^\s*(\w+): max ([0-9.]+) mm, ([0-9.]+) deg", text, re.M)
    return {(None if mode == "None" else mode): (float(mm), float(deg)) for mode, mm, deg in rows}


def test_tracking_errors_are_the_ones_notebook_08_reports(tracked):
    reported = _reported_by_notebook_08()
    assert {None, "offset", "feedforward"} <= set(reported)
    for mode, (mm, deg) in reported.items():
        assert tracked[mode].max_mm == pytest.approx(mm, abs=0.1), mode
        assert tracked[mode].max_deg == pytest.approx(deg, abs=0.1), mode


def test_tracking_reports_its_samples(tracked):
    r = tracked["offset"]
    assert r.position_error.shape == r.angle_error.shape == r.t.shape
    assert np.all(np.diff(r.t) > 0) and r.q.shape == r.q_desired.shape == (len(r.t), 6)


def test_identified_servos_go_into_the_simulation_and_the_record_is_servo_csv(tmp_path):
    stiff = ServoParams.from_model().replace(kp=2 * ServoParams.from_model().kp)
    arm = SimArm(scene=False, model=servo_model(ml.load_model(), stiff))
    assert arm.kp[1] == pytest.approx(2 * SimArm(scene=False, record=False).kp[1], rel=1e-5)
    arm.move_joints(arm.arm.home + np.radians([10, 0, 0, 0, 0, 0]))
    data = read_csv(write_csv(tmp_path / "j1.csv", *arm.record.joint("joint1")))
    assert len(data.time) == len(arm.record.time) and np.isfinite(data.load).all()


def test_realtime_stepping_keeps_the_wall_clock():
    import time

    arm = SimArm(scene=False, realtime=True, settle=0.0, record=False)
    start = time.perf_counter()
    arm._hold(0.2)
    assert time.perf_counter() - start >= 0.19


def test_track_refuses_a_plan_outside_the_limits_or_too_fast_and_moves_nothing():
    from types import SimpleNamespace

    arm = SimArm(scene=False, record=True)
    t = np.arange(50) * arm.mj_model.opt.timestep
    fast = np.repeat(arm.arm.home[None], 50, axis=0)
    fast[25:, 0] += 0.1  # 0.1 rad in one 2 ms step: 50 rad/s
    with pytest.raises(
        ml.JointLimitError, match=r"joint 1 would turn at 50.000 rad/s between t = 0.048 and 0.050 s"
    ):
        arm.track(SimpleNamespace(t=t, q=fast))
    outside = np.repeat(arm.arm.home[None], 50, axis=0)
    outside[:, 2] = np.radians(-10)
    with pytest.raises(ml.JointLimitError, match="joint 3"):
        arm.track(SimpleNamespace(t=t, q=outside))
    assert len(arm.record.time) == 0
