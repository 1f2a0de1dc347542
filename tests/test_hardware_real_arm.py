"""``RealArm`` on the real dynamixel-sdk against the emulated bus: moves arrive where the
emulator's simulation says they are, bad commands never reach the bus, and the arm is left safe.
"""

import re

import numpy as np
import pytest

from meiosis_lab.errors import HardwareError, InputError, JointLimitError
from meiosis_lab.hardware import EmulatedBus, RealArm, ServoMounting, load_calibration, save_calibration
from meiosis_lab.hardware.driver.bringup import Calibrator, guided_calibration
from meiosis_lab.hardware.driver.bus import Bus
from meiosis_lab.hardware.driver.control_table import ControlTable as CT
from meiosis_lab.hardware.driver.protocol import Instruction, sync_write_blocks
from meiosis_lab.hardware.driver.servo_mounting import SERVOS
from meiosis_lab.kinematics import fk
from meiosis_lab.model import default_model
from meiosis_lab.pose import pose_to_vector
from meiosis_lab.rotations import eigen_angle

MODEL = default_model()
JOINTS = ServoMounting.default(MODEL).joints(MODEL)
TICK = [j.resolution / j.reduction for j in JOINTS]  # [rad] (gripper: m) of a tick


@pytest.fixture(scope="module")
def emu():
    with EmulatedBus() as e:
        yield e


@pytest.fixture
def arm(emu):
    with RealArm(emu.port) as a:
        yield a


def truth(emu):
    return np.array(emu.state()["coords"])


def goals_written(packets):
    """(servo ID, goal ticks) of every goal position in WRITE, REG_WRITE and SYNC_WRITE."""
    out, lo = [], CT.GOAL_POSITION.address
    for p in packets:
        if p.code in (Instruction.WRITE, Instruction.REG_WRITE):
            blocks = {p.id: p.params[1:]}
            start = p.params[0]
        elif p.code == Instruction.SYNC_WRITE:
            start, blocks = sync_write_blocks(p.params)
        else:
            continue
        for servo_id, data in blocks.items():
            if start <= lo and start + len(data) >= lo + 2:
                out.append((servo_id, int.from_bytes(data[lo - start : lo - start + 2], "little")))
    return out


def test_move_joints_arrives_and_q_agrees_with_the_emulator(emu, arm):
    target = np.radians([25, 70, -95, 15, -60, -10])
    arm.move_joints(target)
    sim = truth(emu)[:6]
    assert np.all(np.abs(sim - target) <= 3 * np.array(TICK[:6]))
    assert np.all(np.abs(arm.q - sim) <= 1.5 * np.array(TICK[:6]))


def test_move_to_a_pose_vector_arrives_there(emu, arm):
    q_goal = np.radians([-20, 80, -100, -10, -50, 20])
    target = pose_to_vector(*fk(q_goal))
    arm.move_to(target, duration=2.0)
    p, R = fk(truth(emu)[:6])
    p_goal, R_goal = fk(q_goal)
    reach = sum(MODEL.lengths.values())
    slack = 3 * max(TICK[:6]) * reach  # a few ticks at full reach [m]
    assert np.linalg.norm(p - p_goal) < slack, (pose_to_vector(p, R), target)
    assert eigen_angle(R, R_goal) < 6 * max(TICK[:6])


def test_duration_is_kept_within_the_speed_limit(emu, arm):
    import time

    start = time.monotonic()
    arm.move_joints(np.radians([0, 60, -100, 0, -50, 0]), duration=1.5)
    assert 1.2 < time.monotonic() - start < 1.5 + arm.timeout + 1.0  # travel, then arrival
    limit = arm.speed_limit / MODEL.ax12a["resolution"]  # [ticks/s]
    with pytest.raises(
        InputError,
        match=r"duration 0\.050 s is too short: joint\d would need .*"
        r"use duration >= ",
    ):
        arm.move_joints(np.radians([120, 60, -100, 0, -50, 0]), duration=0.05)
    assert limit > 0


def test_grip_opens_and_closes(emu, arm):
    lo, hi = MODEL.gripper_width_range * 1e3
    arm.grip(lo + 0.75 * (hi - lo))
    assert abs(arm.gripper_width - (lo + 0.75 * (hi - lo))) < 1.0
    finger = truth(emu)[6]
    assert abs(MODEL.finger_to_width(finger) * 1e3 - arm.gripper_width) < 0.5


def limits_text(k):
    lo, hi = np.degrees(MODEL.limits[k])
    return re.escape(f"{lo:.1f} to {hi:.1f} deg by")  # the kit's one message (joint_limits)


@pytest.mark.parametrize("k, angle", [(2, 0.0), (1, 200.0), (4, 5.0), (0, 181.0)])
def test_bad_joint_commands_raise_naming_value_and_range(arm, k, angle):
    q = np.degrees(MODEL.home).copy()
    q[k] = angle
    with pytest.raises(
        JointLimitError,
        match=rf"joint{k + 1}: {angle:.2f} deg is outside its "
        rf"limits {limits_text(k)}",
    ):
        arm.move_joints(np.radians(q))


def test_nan_is_refused(arm):
    with pytest.raises(
        InputError,
        match=r"^q must be joint angles .* no NaN .* got nan at "
        r"index \(0,\)",
    ):
        arm.move_joints([float("nan"), *MODEL.home[1:]])


def test_nothing_outside_the_limits_ever_reaches_the_bus(emu, arm):
    before = len(emu.packets())
    bad = [
        lambda: arm.move_joints(np.radians([0, 60, -10, 0, -50, 0])),
        lambda: arm.move_joints(np.radians([181, 60, -100, 0, -50, 0])),
        lambda: arm.move_joints([0, 1, 2]),
        lambda: arm.move_to([0, 900, 200, 0, 0, 0]),  # out of reach
        lambda: arm.move_to([0, 300, 100, 0, 0, float("inf")]),
        lambda: arm.grip(1e3),
        lambda: arm.grip(-5.0),
    ]
    for command in bad:
        with pytest.raises(ValueError, match=r"\d"):  # every one names a value
            command()
    assert goals_written(emu.packets()[before:]) == []  # not one goal went out
    for servo_id, goal in goals_written(emu.packets()):  # nor ever, in this whole module
        joint = JOINTS[arm.ids.index(servo_id)]
        assert joint.lower - 1e-9 <= joint.angle(goal) <= joint.upper + 1e-9, (servo_id, goal)


def test_servo_angle_limits_back_the_model_limits(emu, arm):
    for k, servo_id in enumerate(arm.ids):
        assert (
            emu.register(servo_id, CT.CW_ANGLE_LIMIT),
            emu.register(servo_id, CT.CCW_ANGLE_LIMIT),
        ) == JOINTS[k].tick_limits()
        assert emu.register(servo_id, CT.RETURN_DELAY_TIME) == 0


def test_emergency_stop_and_resume_without_a_jump(emu, arm):
    arm.emergency_stop()
    assert all(emu.register(i, CT.TORQUE_ENABLE) == 0 for i in arm.ids)
    with pytest.raises(HardwareError, match="emergency stop"):
        arm.home()
    arm.resume()
    state = emu.state()
    for k, servo_id in enumerate(arm.ids):
        goal = emu.register(servo_id, CT.GOAL_POSITION)
        assert abs(goal - JOINTS[k].ticks_float(state["coords"][k])) <= 12  # held, no jump
    assert all(emu.register(i, CT.TORQUE_ENABLE) == 1 for i in arm.ids)


def test_leaving_a_with_block_by_exception_switches_torque_off(emu):
    with pytest.raises(RuntimeError):
        with RealArm(emu.port) as arm:
            assert all(emu.register(i, CT.TORQUE_ENABLE) == 1 for i in arm.ids)
            raise RuntimeError("a student's bug")
    assert all(emu.register(i, CT.TORQUE_ENABLE) == 0 for i in range(1, 8))
    assert not arm.bus.is_open
    arm.close()  # twice is fine


def test_calibration_is_measured_and_then_loaded(tmp_path):
    true = (
        ServoMounting.default(MODEL)
        .replace("joint4", direction=-1, offset=530.0)
        .replace("joint2", offset=ServoMounting.default(MODEL)["joint2"].offset + 25)
    )
    truth_file = save_calibration(true, tmp_path / "truth.toml")
    with EmulatedBus(calibration=truth_file) as emu, Bus(emu.port) as bus:
        home = np.append(MODEL.home, 0.0)  # the jig: home pose, gripper closed

        def hands(name, step, message):  # what the person does at each prompt
            k = SERVOS.index(name)
            nudge = np.zeros(7)
            nudge[k] = 40 * TICK[k]
            pose = {"start": home - nudge, "turn": home + nudge, "reference": home}[step]
            emu.command("place", q=pose.tolist(), hold=True)

        calibrator = Calibrator(bus, MODEL)
        guided_calibration(calibrator, hands)
        path = tmp_path / "calibration.toml"
        calibrator.save(path)
        emu.command("release")
    measured = load_calibration(path)
    for name in SERVOS:
        assert measured[name].direction == true[name].direction, name
        assert abs(measured[name].offset - true[name].offset) <= 1.0, name
    with EmulatedBus(calibration=truth_file) as emu:
        with RealArm(emu.port, calibration=path) as arm:
            emu.command("place", q=np.append(np.radians([10, 50, -90, 30, -40, 5]), 0.01).tolist(), hold=True)
            assert np.allclose(arm.q, np.radians([10, 50, -90, 30, -40, 5]), atol=1.5 * max(TICK[:6]))
            emu.command("release")
