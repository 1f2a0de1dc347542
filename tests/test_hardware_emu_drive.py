"""The emulated AX-12A's register behaviour against the AX-12A e-manual, in one process.

No terminal and no wall clock: ``ArmPhysics`` is stepped in simulated time behind seven
``EmulatedServo``, and instruction packets go straight to ``EmulatedServo.execute``. The
references are the e-manual's own statements (its compliance chart and slope table, wheel mode,
the alarm registers, the status return level) and MuJoCo's gravity torque.
"""

import numpy as np
import pytest

from meiosis_lab.hardware.driver.control_table import LOAD_UNIT, ErrorBit
from meiosis_lab.hardware.driver.control_table import ControlTable as CT
from meiosis_lab.hardware.driver.protocol import Instruction, instruction_packet, parse_one, status_packet
from meiosis_lab.hardware.driver.servo_map import model_numeric
from meiosis_lab.hardware.driver.servo_mounting import ServoMounting
from meiosis_lab.hardware.emulator.arm_physics import ArmPhysics
from meiosis_lab.hardware.emulator.emu_drive import (
    DriveRegisters,
    braking_friction,
    drive_torque,
    representative_slope,
)
from meiosis_lab.hardware.emulator.emulated_servo import EmulatedServo
from meiosis_lab.hardware.emulator.faults import collide
from meiosis_lab.model import default_model

BASE, SHOULDER = 0, 1  # servo indices: joint1 turns about the vertical, joint2 lifts the arm


def run(servo, instruction, params=b""):
    reply = servo.execute(parse_one(instruction_packet(servo.id, instruction, bytes(params))))
    return None if reply is None else parse_one(reply)


def write(servo, reg, value):
    status = run(servo, Instruction.WRITE, bytes([reg.address]) + int(value).to_bytes(reg.size, "little"))
    return None if status is None else status.code


class Rig:
    """Seven emulated servos on the simulated arm, stepped in simulated time."""

    def __init__(self):
        self.model = default_model()
        joints = ServoMounting.default(self.model, list(range(1, 8))).joints(self.model)
        self.physics = ArmPhysics(self.model, joints, overload_after=None)
        self.servos = [EmulatedServo(i) for i in range(1, 8)]
        self.physics.publish(self.servos)
        for s in self.servos:
            s.put(CT.GOAL_POSITION, s.get(CT.PRESENT_POSITION))
            s.put(CT.TORQUE_ENABLE, 1)
        self.physics.latch(self.servos)
        self.now = 0.0
        self.run(0.5)

    def run(self, seconds, every=None):
        """Step ``seconds`` of simulated time; with ``every`` [s], return the ticks of servo
        ``every[0]`` sampled every ``every[1]`` seconds."""
        samples = []
        step = every[1] if every else 0.05
        for _ in range(max(1, round(seconds / step))):
            self.now += step
            self.physics.advance(self.now)
            if every:
                samples.append(self.ticks(every[0]))
        self.physics.publish(self.servos)
        return np.array(samples)

    def latch(self):
        self.physics.latch(self.servos)

    def ticks(self, k):
        """Servo ``k``'s present position [ticks, unrounded]."""
        return float(self.physics.joints[k].ticks_float(self.physics.coords()[k]))


@pytest.fixture
def rig():
    return Rig()


# -- the compliance curve -----------------------------------------------------------------
E_MANUAL_SLOPE_STEPS = [
    ((0, 3), 2),
    ((4, 7), 4),
    ((8, 15), 8),
    ((16, 31), 16),
    ((32, 63), 32),
    ((64, 127), 64),
    ((128, 254), 128),
]


def test_the_slope_register_acts_as_its_representative_value():
    for (low, high), value in E_MANUAL_SLOPE_STEPS:
        assert np.all(representative_slope(np.arange(low, high + 1)) == value)


def e_manual_torque(e, margin_cw, margin_ccw, slope_cw, slope_ccw, punch, limit):
    """The e-manual's chart read piecewise, one error at a time: CW side (e > 0) uses the CW
    pair; zero in the margin; the punch at its edge, then linear to the limit over the slope."""
    margin, slope = (margin_cw, slope_cw) if e > 0 else (margin_ccw, slope_ccw)
    if abs(e) <= margin:
        return 0.0
    p = punch / 1023
    return np.sign(e) * limit * min(1.0, p + (1 - p) * (abs(e) - margin) / slope)


def test_the_drive_follows_the_compliance_chart_at_random_registers(rng):
    n = 7
    for _ in range(50):
        regs = DriveRegisters(n)
        regs.margin = rng.integers(0, 40, (n, 2)).astype(float)
        raw_slopes = rng.integers(0, 255, (n, 2))
        regs.slope = representative_slope(raw_slopes)
        regs.punch = rng.integers(32, 1024, n).astype(float)
        limit = rng.uniform(0, 3, n)
        regs.derive(limit, limit)
        e = rng.uniform(-300, 300, n)
        tau = drive_torque(regs, e)
        for k in range(n):
            ref = e_manual_torque(e[k], *regs.margin[k], *regs.slope[k], regs.punch[k], limit[k])
            assert tau[k] == pytest.approx(ref, abs=1e-12)


def test_at_the_default_registers_the_drive_is_the_model_s_gain(arm):
    """Margin 0, punch 0, slope 32: the README's kp (full torque 32 ticks from the goal)."""
    regs = DriveRegisters(1)
    stall = np.array([model_numeric(arm, "ax12a_stall_torque")])
    regs.derive(stall, stall)
    slope = model_numeric(arm, "ax12a_compliance_slope")
    e = np.array([slope / 4])
    kp_horn = stall[0] / (slope * arm.ax12a["resolution"])  # [N m/rad] at the horn
    assert drive_torque(regs, e)[0] == pytest.approx(kp_horn * e[0] * arm.ax12a["resolution"])


def test_the_compliance_registers_set_the_sag_under_gravity(rig):
    """Joint 2 holding the arm: it settles where the chart's torque meets the gravity torque
    (MuJoCo's), within the model's friction band; the reviewer found 20-21 ticks whatever the
    registers were."""
    servo, physics = rig.servos[SHOULDER], rig.physics
    stall = physics.force_max[SHOULDER]  # [N m] at the joint
    friction = physics.friction[SHOULDER]
    sags = {}
    for slope, margin in ((8, 0), (32, 1), (128, 1), (32, 12)):
        servo.put(CT.CW_COMPLIANCE_SLOPE, slope)
        servo.put(CT.CCW_COMPLIANCE_SLOPE, slope)
        servo.put(CT.CW_COMPLIANCE_MARGIN, margin)
        servo.put(CT.CCW_COMPLIANCE_MARGIN, margin)
        rig.latch()
        rig.run(3.0)
        gravity = abs(physics.data.qfrc_bias[physics.dadr[SHOULDER]])
        error = abs(servo.get(CT.GOAL_POSITION) - rig.ticks(SHOULDER))
        p = servo.get(CT.PUNCH) / 1023
        band = [
            margin + slope * ((g / stall) - p) / (1 - p) for g in (gravity - friction, gravity + friction)
        ]
        assert band[0] - 0.5 <= error <= band[1] + 0.5, (slope, margin, error, band)
        sags[slope, margin] = error
    assert sags[128, 1] > 3 * sags[32, 1] > 9 * sags[8, 0] / 1.5


def test_a_goal_inside_the_margin_does_not_move_the_servo(rig):
    servo = rig.servos[BASE]
    servo.put(CT.CW_COMPLIANCE_MARGIN, 20)
    servo.put(CT.CCW_COMPLIANCE_MARGIN, 20)
    start = rig.ticks(BASE)
    servo.put(CT.GOAL_POSITION, round(start) + 15)
    rig.latch()
    rig.run(1.0)
    assert abs(rig.ticks(BASE) - start) < 1
    servo.put(CT.GOAL_POSITION, round(start) + 60)
    rig.latch()
    rig.run(2.0)
    moved = rig.ticks(BASE) - start
    assert 60 - 20 - 1 <= moved <= 60 + 20 + 1  # it stops once inside the margin


def test_the_punch_is_the_least_torque_outside_the_margin(rig):
    servo = rig.servos[BASE]
    servo.put(CT.PUNCH, 300)
    servo.put(CT.CW_COMPLIANCE_SLOPE, 128)
    start = rig.ticks(BASE)
    servo.put(CT.GOAL_POSITION, round(start) + 3)
    rig.latch()
    rig.physics.advance(rig.now + rig.physics.mj.opt.timestep * 1.5)  # one step
    rig.physics.publish(rig.servos)
    e = servo.get(CT.GOAL_POSITION) - start
    share = 300 / 1023 + (1 - 300 / 1023) * (e - 1) / 128
    assert servo.get(CT.PRESENT_LOAD) & 1023 == pytest.approx(share / LOAD_UNIT, abs=2)


# -- gear friction --------------------------------------------------------------------------
def test_back_driven_gears_lose_the_efficiency_again():
    eta = 0.5
    motor = np.array([1.0, 1.0, -2.0, 1.0, 0.0])
    velocity = np.array([2.0, -2.0, 3.0, -1e-4, -1.0])
    extra = braking_friction(motor, velocity, eta, still=1e-3)
    # motoring: none; braking: |tau|/eta^2 - |tau|; braking at rest: none; no torque: none
    assert extra.tolist() == [0.0, 3.0, 6.0, 0.0, 0.0]


def base_step(rig, ticks):
    servo = rig.servos[BASE]
    start = rig.ticks(BASE)
    goal = round(start) + ticks
    servo.put(CT.GOAL_POSITION, goal)
    rig.latch()
    trace = rig.run(2.0, every=(BASE, 0.005))
    return trace - goal, servo


@pytest.mark.parametrize("ticks", [250, -250])
def test_an_unloaded_base_does_not_overshoot_by_sixty_ticks(rig, ticks):
    error, servo = base_step(rig, ticks)
    overshoot = np.max(np.sign(ticks) * error)
    assert overshoot < 30  # the reviewer measured 56-62 ticks, ringing for more than 1 s
    assert np.all(np.abs(error[-100:]) <= servo.get(CT.CW_COMPLIANCE_MARGIN) + 1)  # last 0.5 s
    assert servo.get(CT.MOVING) == 0


def test_without_the_back_driven_loss_the_base_rings(rig):
    rig.physics.efficiency = 1.0  # a lossless gearbox: the model's frictionloss only
    error, _ = base_step(rig, 250)
    assert np.max(error) > 50


# -- wheel mode -----------------------------------------------------------------------------
def test_wheel_mode_turns_endlessly_at_the_set_output(rig):
    servo = rig.servos[BASE]
    assert write(servo, CT.MOVING_SPEED, 1500) == ErrorBit.RANGE  # joint mode: 0-1023
    assert write(servo, CT.CW_ANGLE_LIMIT, 0) == 0
    assert write(servo, CT.CCW_ANGLE_LIMIT, 0) == 0
    assert write(servo, CT.MOVING_SPEED, 150) == 0  # 15 % of the output, CCW
    rig.latch()
    rig.run(0.3)
    start = rig.ticks(BASE)
    assert write(servo, CT.GOAL_POSITION, round(start) - 200) == 0  # stored, ignored
    rig.latch()
    rig.run(1.7)
    samples = rig.run(0.4, every=(BASE, 0.05))
    speed = np.diff(samples) / 0.05 * rig.model.ax12a["resolution"]  # [rad/s] at the horn
    # the datasheet's torque-speed line at 15 % output, less the model's gear friction
    physics, n = rig.physics, rig.physics.reduction[BASE]
    dof = physics.dadr[BASE]
    drive = 150 / 1023 * physics.force_max[BASE] - physics.friction[BASE]  # [N m] at the joint
    expected = drive / physics.mj.dof_damping[dof] * n  # [rad/s] at the horn
    assert np.all(np.abs(speed / expected - 1) < 0.05), (speed, expected)
    no_load = rig.model.ax12a["no_load_speed"]
    assert servo.get(CT.PRESENT_SPEED) == pytest.approx(speed[-1] / no_load * 1023, rel=0.05)
    assert servo.get(CT.MOVING) == 1
    assert write(servo, CT.MOVING_SPEED, 1024 + 150) == 0  # the same output, CW
    rig.latch()
    rig.run(0.4)
    samples = rig.run(0.2, every=(BASE, 0.05))
    assert np.all(np.diff(samples) < 0)
    assert servo.get(CT.PRESENT_SPEED) & 1024


# -- the input voltage alarm ---------------------------------------------------------------
def test_a_supply_outside_the_limits_raises_the_input_voltage_alarm(rig):
    servo = rig.servos[BASE]
    for volts, alarm in ((12.0, False), (5.5, True), (14.5, True), (9.0, False)):
        rig.physics.supply = volts
        rig.physics.publish(rig.servos)
        assert servo.get(CT.PRESENT_VOLTAGE) == round(volts * 10)
        assert bool(run(servo, Instruction.PING).code & ErrorBit.INPUT_VOLTAGE) == alarm
    rig.physics.supply = 5.5
    rig.physics.publish(rig.servos)
    assert not servo.alarm_led and servo.get(CT.TORQUE_LIMIT) == 1023  # the masks are 36
    servo.put(CT.ALARM_LED, ErrorBit.INPUT_VOLTAGE)
    servo.put(CT.SHUTDOWN, ErrorBit.INPUT_VOLTAGE)
    rig.physics.publish(rig.servos)
    assert servo.alarm_led and servo.get(CT.TORQUE_LIMIT) == 0
    rig.physics.supply = 12.0
    rig.physics.publish(rig.servos)
    assert run(servo, Instruction.PING).code == 0 and not servo.alarm_led
    assert servo.get(CT.TORQUE_LIMIT) == 0  # until it is written again


def test_the_stall_torque_follows_the_supply(rig):
    rig.physics.supply = 9.0
    rated = model_numeric(rig.model, "ax12a_voltage")
    limit = rig.physics.mj.actuator_forcerange[rig.physics.act[BASE], 1]
    assert limit == pytest.approx(rig.physics.force_max[BASE] * 9.0 / rated)


# -- status return level ---------------------------------------------------------------------
def test_the_write_that_changes_the_status_return_level_is_answered_at_the_old_level():
    s = EmulatedServo(1)
    assert write(s, CT.STATUS_RETURN_LEVEL, 0) == 0  # answered: the old level is 2
    assert write(s, CT.LED, 1) is None  # now level 0
    assert write(s, CT.STATUS_RETURN_LEVEL, 2) is None  # not answered: the old level is 0
    assert write(s, CT.LED, 0) == 0
    s.put(CT.STATUS_RETURN_LEVEL, 1)
    assert write(s, CT.STATUS_RETURN_LEVEL, 2) is None
    assert write(s, CT.STATUS_RETURN_LEVEL, 1) == 0


# -- EEPROM and ID collisions -----------------------------------------------------------------
def test_the_eeprom_survives_a_power_cycle_and_the_ram_does_not():
    s = EmulatedServo(4)
    for reg, value in (
        (CT.RETURN_DELAY_TIME, 0),
        (CT.CW_ANGLE_LIMIT, 100),
        (CT.ID, 9),
        (CT.MAX_TORQUE, 700),
        (CT.LED, 1),
        (CT.CW_COMPLIANCE_SLOPE, 64),
    ):
        assert write(s, reg, value) == 0
    assert s.eeprom_changed
    fresh = EmulatedServo(4)
    fresh.load_eeprom(s.eeprom())
    assert fresh.id == 9 and fresh.get(CT.RETURN_DELAY_TIME) == 0
    assert fresh.get(CT.CW_ANGLE_LIMIT) == 100 and fresh.get(CT.MAX_TORQUE) == 700
    assert fresh.get(CT.TORQUE_LIMIT) == 700  # copied from max torque at power-on
    assert fresh.get(CT.LED) == 0 and fresh.get(CT.CW_COMPLIANCE_SLOPE) == 32  # RAM: defaults
    assert fresh.get(CT.MODEL_NUMBER) == 12


def test_two_replies_at_once_never_pass_as_one(rng):
    for _ in range(300):
        replies = [
            status_packet(
                int(rng.integers(0, 254)),
                int(rng.integers(0, 128)),
                bytes(rng.integers(0, 256, int(rng.integers(0, 4))).tolist()),
            )
            for _ in range(int(rng.integers(2, 4)))
        ]
        if rng.random() < 0.3:
            replies = [replies[0]] * len(replies)  # identical servos, identical answers
        wire = collide(replies)
        try:
            assert not parse_one(wire).checksum_ok
        except Exception as exc:  # not even one packet: garbled
            assert type(exc).__name__ == "InputError"
