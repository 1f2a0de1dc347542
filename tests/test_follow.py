"""``Arm.follow``: a timed joint path (a writing plan) runs on ``SimArm`` and on ``RealArm``
against the emulated bus; every sample is checked before anything moves, and the default
implementation works on any ``Arm``."""

import json
import time

import numpy as np
import pytest

import meiosis_lab as ml
from meiosis_lab.arm import Arm, check_path, resample_path
from meiosis_lab.hardware import EmulatedBus, RealArm, ServoMounting
from meiosis_lab.hardware.driver.control_table import ControlTable as CT
from meiosis_lab.hardware.driver.protocol import Instruction, sync_write_blocks
from meiosis_lab.marker.writing import plan_writing
from meiosis_lab.model import default_model
from meiosis_lab.sim import SimArm

MODEL = default_model()
JOINTS = ServoMounting.default(MODEL).joints(MODEL)
TICK = np.array([j.resolution / j.reduction for j in JOINTS[:6]])  # [rad] of a tick at the joint


@pytest.fixture(scope="module")
def plan():
    return plan_writing("ME")


def sync_goals(packets, stamps=None):
    """The goal ticks of every SYNC_WRITE to the six joints, one row (by ID 1..6) a packet
    (with ``stamps``, one time a packet: also the rows' times)."""
    rows, times, lo = [], [], CT.GOAL_POSITION.address
    for k, p in enumerate(packets):
        if p.code != Instruction.SYNC_WRITE:
            continue
        start, blocks = sync_write_blocks(p.params)
        if start == lo and all(i in blocks for i in range(1, 7)):
            rows.append([int.from_bytes(blocks[i][:2], "little") for i in range(1, 7)])
            times.append(None if stamps is None else stamps[k])
    rows = np.array(rows).reshape(-1, 6)
    return rows if stamps is None else (rows, np.array(times))


# -- the checks and the resampling --------------------------------------------------------


def test_resampling_is_linear_keeps_the_ends_and_never_speeds_up(plan):
    times, q = resample_path(plan.t, plan.q, 0.02)
    assert times[0] == 0 and times[-1] >= plan.t[-1] - plan.t[0] - 1e-12
    np.testing.assert_array_equal(q[0], plan.q[0])
    np.testing.assert_array_equal(q[-1], plan.q[-1])
    fastest = np.abs(np.diff(plan.q, axis=0) / np.diff(plan.t)[:, None]).max(axis=0)
    assert np.all(np.abs(np.diff(q, axis=0)).max(axis=0) / 0.02 <= fastest * (1 + 1e-9))
    lo, hi = MODEL.limits.T
    assert np.all((q >= lo) & (q <= hi))


def _outside(t, q):
    q[40, 2] = np.radians(-10)
    return t, q


def _jump(t, q):
    q[40:, 0] += 0.5  # half a radian in one 10 ms sample
    return t, q


@pytest.mark.parametrize(
    "change, error, message",
    [
        (
            _outside,
            ml.JointLimitError,
            r"joint 3: -10\.00 deg at t = 0\.400 s is outside its limits -150\.6 to -19\.3 deg by 9\.30 deg; "
            r"nothing moved \(sample 40",
        ),
        (_jump, ml.JointLimitError, r"joint 1 would turn at 50\.0\d\d rad/s between t = 0\.390 and 0\.400 s"),
        (lambda t, q: (t[::-1], q), ml.InputError, r"times must increase"),
        (lambda t, q: (t, q[:, :5]), ml.InputError, r"t \(n,\) \[s\] and q \(n, 6\)"),
        (lambda t, q: (t, q * np.nan), ml.InputError, "NaN"),
    ],
)
def test_a_bad_path_names_joint_time_and_value(plan, change, error, message):
    t, q = change(plan.t.copy(), plan.q.copy())
    with pytest.raises(error, match=message):
        check_path(t, q, MODEL.limits, MODEL.ax12a["no_load_speed"] / MODEL.reductions)


class Recorder(Arm):
    """The smallest ``Arm``: it records the calls ``follow`` makes."""

    def __init__(self):
        self.calls, self._q = [], MODEL.home.copy()

    q = property(lambda self: self._q)

    def move_joints(self, q, duration=None):
        self.calls.append((np.array(q), duration))
        self._q = np.array(q)

    move_to = grip = home = close = lambda self, *a: None


def test_the_default_follow_moves_sample_to_sample_on_any_arm(plan):
    arm = Recorder()
    arm.follow(plan.t[:30], plan.q[:30])
    assert len(arm.calls) == 30 and arm.calls[0][1] is None  # to the start, then each sample
    np.testing.assert_array_equal(np.array([c[0] for c in arm.calls]), plan.q[:30])
    durations = [c[1] for c in arm.calls[1:]]
    np.testing.assert_allclose(durations, 15 / 8 * np.diff(plan.t[:30]))
    too_fast = plan.q[:30].copy()
    too_fast[10:, 1] += 0.3
    with pytest.raises(ml.JointLimitError, match="joint 2 would turn"):
        Recorder().follow(plan.t[:30], too_fast)


# -- on the simulator ---------------------------------------------------------------------


def test_a_writing_plan_runs_on_simarm(plan):
    sim = SimArm(scene=False, compensation="offset", settle=0.3)
    tracking = sim.follow(plan.t, plan.q)
    dt = sim.mj_model.opt.timestep
    times, expected = resample_path(plan.t, plan.q, dt)
    assert len(tracking.t) == len(times) - 1 + round(sim.settle / dt)
    np.testing.assert_allclose(tracking.q_desired[: len(times) - 1], expected[1:], atol=1e-12)
    _, _, goals = sim.record.arrays()
    speed = np.abs(np.diff(goals, axis=0)) / dt
    assert np.all(speed <= sim.max_speed * (1 + 1e-6))
    assert np.abs(sim.q - plan.q[-1]).max() < np.radians(1.0)
    print(
        f"SimArm, ME: max {tracking.max_mm:.2f} mm, rms {tracking.rms_mm:.2f} mm, {tracking.max_deg:.2f} deg"
    )
    assert tracking.max_mm < 5.0 and tracking.max_deg < 3.0  # gravity offsets on


def test_simarm_refuses_a_bad_path_and_moves_nothing(plan):
    sim = SimArm(scene=False)
    q = plan.q.copy()
    q[-1, 4] = np.radians(5)
    before = sim.q
    with pytest.raises(ml.JointLimitError, match="joint 5"):
        sim.follow(plan.t, q)
    assert len(sim.record.time) == 0
    np.testing.assert_array_equal(sim.q, before)


# -- on the real driver, against the emulated bus -----------------------------------------


@pytest.fixture(scope="module")
def emu():
    with EmulatedBus() as e:
        yield e


def test_a_writing_plan_runs_on_realarm_against_the_emulated_bus(emu, plan):
    with RealArm(emu.port) as arm:
        bad = plan.q.copy()
        bad[100, 0] += 0.2  # 20 rad/s for one sample
        before = len(emu.packets())
        with pytest.raises(ml.JointLimitError, match="joint 1 would turn"):
            arm.follow(plan.t, bad)
        assert len(emu.packets()) == before  # not a byte went out

        arm.move_joints(plan.q[0])
        start = len(emu.packets())
        began = time.monotonic()
        tracking = arm.follow(plan.t, plan.q)
        took = time.monotonic() - began
        final = np.array(emu.state()["coords"][:6])
        stamps = [json.loads(line)["t"] for line in open(emu.log_path) if line.strip()]
        goals, times = sync_goals(emu.packets()[start:], stamps[start:])
    _, path = resample_path(plan.t, plan.q, 0.02)
    expected = np.array([[s.ticks(x) for s, x in zip(JOINTS, row)] for row in path])
    # the streamed goals are the plan's, every 20 ms, in order (then the sag corrections)
    n = len(expected)
    first = [k for k in range(len(goals) - n + 1) if np.array_equal(goals[k : k + n], expected)]
    assert first
    for j, joint in enumerate(JOINTS[:6]):  # never outside the limits
        assert np.all(joint.angle(goals[:, j]) >= joint.lower - 1e-9)
        assert np.all(joint.angle(goals[:, j]) <= joint.upper + 1e-9)
    # at the plan's pace: the streamed goals' span by the emulator's clock, then the arrival
    streamed = times[first[0] + n - 1] - times[first[0]]
    assert plan.t[-1] - 0.05 < streamed < plan.t[-1] + 1.0
    assert took < plan.t[-1] + 1.0 + arm.timeout + plan.t[-1] * 0.5 + 2.0
    assert isinstance(tracking, ml.arm.Tracking) and tracking.max_mm < 5.0
    error = np.abs(final - plan.q[-1]) / TICK
    print(
        f"RealArm on the emulated bus, ME: {len(expected)} goals in {streamed:.2f} s, "
        f"{took:.2f} s with arrival (plan {plan.t[-1]:.2f} s); end within {error.max():.1f} ticks"
    )
    assert error.max() <= 3.0
