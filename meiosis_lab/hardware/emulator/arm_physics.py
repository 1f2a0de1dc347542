"""The emulated servos' motion: the arm's MuJoCo model stepped in real time.

Each step, every servo with torque on moves its set point toward its goal no faster than its
moving speed and the AX-12A's no-load speed (``ax12a_no_load_speed``), both taken through the
joint's reduction. Its drive (``emu_drive``) turns the error to the set point into a torque
through the compliance margin, slope and punch registers (wheel mode: the moving speed is the
output), at most the torque-limit register's share of the stall torque (zero with torque off:
the joint goes limp); the model's position actuator applies that torque. A back-driven servo
loses more in its gears (``emu_drive.braking_friction``, from the model's efficiency). The
stall torque and the no-load speed scale with the supply voltage (a DC motor), which is
settable: outside the min/max voltage limits it raises the input-voltage alarm. The present
position, speed and load registers are read off the simulation through the same ``ServoJoint``
conversions the real arm uses, with the emulated arm's own calibration (how its servos are
mounted), which the driver under test does not see.

Temperature follows an excess over ambient that decays with ``COOLING_TIME``; overheating and a
sustained stall (force at its limit for ``overload_after`` seconds) raise the servo's alarms.
"""

from __future__ import annotations

import copy
import math

import numpy as np

from ..driver.control_table import DIRECTION_BIT, LOAD_UNIT, SPEED_UNIT_RPM, ErrorBit
from ..driver.control_table import ControlTable as CT
from ..driver.servo_map import model_numeric
from ..driver.units import rad_s_to_rpm, rpm_to_rad_s, units_to_speed
from .emu_drive import DriveRegisters, braking_friction, drive_torque

__all__ = ["ArmPhysics", "COOLING_TIME"]

COOLING_TIME = 30.0  # [s] time constant of a servo's temperature excess
_MAX_LAG = 0.25  # [s] of simulated time caught up at once; more is dropped (the host stalled)
_SATURATED = 0.98  # fraction of the force limit counted as stalled
_TURNING = 2  # [units of 0.111 rpm] a horn faster than this is turning (Moving stays 1) ...
_MOVING_HOLD = 0.05  # [s] ... and for this long after, so a swing's reversal is no arrival
_GEARS_AT_REST = 10  # [units of 0.111 rpm] slower than this the gears lose the model's friction
# only: a loaded servo then settles onto its compliance curve within a second, not creeping


class ArmPhysics:
    """MuJoCo simulation behind the seven emulated servos (joint1..joint6, gripper).

    Args:
        model: an ``ArmModel``.
        joints: the seven ``ServoJoint`` conversions of the emulated arm (its true mounting).
        ambient: ambient temperature [deg C].
        supply: supply voltage [V]; None: the model's ``ax12a_voltage``.
        overload_after: a force pinned at its limit this long [s] is an overload (None: never).
    """

    def __init__(
        self,
        model,
        joints,
        *,
        ambient: float = 30.0,
        supply: float | None = None,
        overload_after: float | None = 1.0,
    ) -> None:
        import mujoco

        self._mujoco = mujoco
        self.mj = copy.deepcopy(model.mj_model)
        self.data = mujoco.MjData(self.mj)
        key = mujoco.mj_name2id(self.mj, mujoco.mjtObj.mjOBJ_KEY, "home")
        if key >= 0:
            mujoco.mj_resetDataKeyframe(self.mj, self.data, key)
        mujoco.mj_forward(self.mj, self.data)
        self.joints = tuple(joints)
        names = [f"joint{k}" for k in range(1, 7)]
        self.act = np.array([self.mj.actuator(n).id for n in names + ["gripper"]])
        jids = [self.mj.joint(n).id for n in names + ["finger_left"]]
        self.qadr = self.mj.jnt_qposadr[jids]
        self.dadr = self.mj.jnt_dofadr[jids]
        self._q, self._v, self._u = (_fast(i) for i in (self.qadr, self.dadr, self.act))
        self.turned = np.full(7, -np.inf)  # [s] simulated time each horn last turned
        self.scale = self._actuator_scale()  # actuator length per servo coordinate
        self.reduction = np.array([j.reduction for j in self.joints])
        self.direction = np.array([j.direction for j in self.joints], dtype=float)
        self.stall = float(model.ax12a["stall_torque"])  # [N m] at the horn
        self.no_load = float(model.ax12a["no_load_speed"])  # [rad/s] at the horn
        limited = self.mj.actuator_forcelimited[self.act].astype(bool)
        own = np.abs(self.mj.actuator_forcerange[self.act]).max(axis=1)
        self.force_max = np.where(limited, own, self.stall * self.reduction / self.scale)
        self.mj.actuator_forcelimited[self.act] = 1
        self.mj.actuator_ctrllimited[self.act] = 0  # ctrl carries a torque, not a reachable goal
        self.kp = self.mj.actuator_gainprm[self.act, 0].copy()
        self.length0 = self.data.actuator_length[self.act] - self.scale * self.coords()
        per_tick = np.array([abs(float(j.angle(1) - j.angle(0))) for j in self.joints])
        self._ticks = self.direction / per_tick  # servo ticks a coordinate, signed
        self.drive = DriveRegisters(7)
        self.efficiency = float(model.ax12a["efficiency"])
        self.friction = self.mj.dof_frictionloss[self.dadr].copy()
        self.still = rpm_to_rad_s(_GEARS_AT_REST * SPEED_UNIT_RPM) / self.reduction  # [rad/s]
        self.setpoint = self.coords()
        self.goal = self.setpoint.copy()
        self.speed_limit = np.full(7, self.no_load) / self.reduction
        self.torque = np.zeros(7)  # fraction of force_max each servo may use
        self.ambient = ambient
        self.rated = model_numeric(model, "ax12a_voltage")  # [V] the datasheet numbers hold at
        self._supply = supply if supply is not None else self.rated
        self._derive()
        self.heat = np.zeros(7)  # [deg C] above ambient
        self.overload_after = overload_after
        self.stalled = np.zeros(7)  # [s] spent with the force at its limit
        self.hold: np.ndarray | None = None
        self._t0: float | None = None

    def _actuator_scale(self) -> np.ndarray:
        """d(actuator length)/d(servo coordinate): 1 for the joints, 2 for the gripper tendon
        (it sums both fingers, which the equality keeps together)."""
        qpos = self.data.qpos.copy()
        right = self._right = self.mj.jnt_qposadr[self.mj.joint("finger_right").id]
        lengths = []
        for delta in (0.0, 1e-3):
            self.data.qpos[self.qadr] = qpos[self.qadr] + delta
            self.data.qpos[right] = self.data.qpos[self.qadr[-1]]
            self._mujoco.mj_fwdPosition(self.mj, self.data)
            lengths.append(self.data.actuator_length[self.act].copy())
        self.data.qpos[:] = qpos
        self._mujoco.mj_forward(self.mj, self.data)
        return (lengths[1] - lengths[0]) / 1e-3

    def coords(self) -> np.ndarray:
        """Joint angles [rad] and the finger slide [m], shape (7,)."""
        return self.data.qpos[self.qadr].copy()

    def place(self, coords, hold: bool = False) -> None:
        """Put the arm at ``coords`` (a hand moving it); ``hold`` keeps it there until released."""
        self.data.qpos[self.qadr] = coords
        self.data.qpos[self._right] = coords[-1]
        self.data.qvel[self.dadr] = 0.0
        self._mujoco.mj_forward(self.mj, self.data)
        self.hold = np.array(coords, dtype=float) if hold else None

    # -- registers -> simulation -----------------------------------------------------------
    def latch(self, servos, which=None) -> None:
        """Read goals, speeds and torque settings from the servos' registers (``which``: the
        indices to read, default all)."""
        for k in range(7) if which is None else which:
            servo, joint = servos[k], self.joints[k]
            self.goal[k] = joint.angle(servo.get(CT.GOAL_POSITION))
            self.drive.latch(k, servo)
            raw = 0 if self.drive.wheel[k] else servo.get(CT.MOVING_SPEED)
            speed = min(self.no_load, units_to_speed(raw))
            self.speed_limit[k] = speed / joint.reduction
            on = servo.get(CT.TORQUE_ENABLE)
            self.torque[k] = on * servo.get(CT.TORQUE_LIMIT) / CT.TORQUE_LIMIT.high
        self._derive()

    # -- time ------------------------------------------------------------------------------
    def advance(self, now: float, max_steps: int | None = None) -> None:
        """Step the simulation up to wall-clock time ``now`` [s], or by ``max_steps`` at most
        (a reply is due: catch up on the rest later)."""
        dt = self.mj.opt.timestep
        if self._t0 is None:
            self._t0 = now - self.data.time
        behind = now - self._t0 - self.data.time
        if behind > _MAX_LAG:
            self._t0 += behind - _MAX_LAG
            behind = _MAX_LAG
        steps = int(behind / dt) if max_steps is None else min(int(behind / dt), max_steps)
        for _ in range(steps):
            self._step(dt)
        self.heat *= math.exp(-steps * dt / COOLING_TIME)

    @property
    def volts(self) -> float:
        """Supply over the rated voltage: the share of stall torque and no-load speed left."""
        return max(0.0, self.supply / self.rated)

    @property
    def supply(self) -> float:
        """Supply voltage [V]; setting it rescales the servos' stall torque and speed."""
        return self._supply

    @supply.setter
    def supply(self, volts: float) -> None:
        self._supply = float(volts)
        self._derive()

    def _derive(self) -> None:
        """The per-step settings that change only with the registers or the supply."""
        self._stall = self.force_max * self.volts
        self._limit = self._stall * self.torque
        self.mj.actuator_forcerange[self.act] = np.stack([-self._limit, self._limit], axis=1)
        self._cap = self.speed_limit * min(1.0, self.volts)  # [rad/s] the set point's speed
        self._free = (self.torque <= 0) | self.drive.wheel  # set point = present position
        self._on = (self.torque > 0).astype(float)  # a servo with torque off has no motor torque
        self.drive.derive(self._stall, self._limit)

    def _step(self, dt: float) -> None:
        d, m = self.data, self.mj
        q = d.qpos[self._q].copy()
        cap = self._cap * dt
        setpoint = self.setpoint + np.minimum(np.maximum(self.goal - self.setpoint, -cap), cap)
        np.copyto(setpoint, q, where=self._free)
        self.setpoint = setpoint
        # goal - present in the servo's ticks, + where the goal lies CCW (ticks grow CCW)
        tau = self.direction * drive_torque(self.drive, self._ticks * (setpoint - q))
        d.ctrl[self._u] = self.length0 + self.scale * q + tau / self.kp
        motor = d.qfrc_actuator[self._v] + self._on * d.qfrc_damper[self._v]
        net = motor - d.qfrc_bias[self._v]  # what the motor does beyond holding the load
        m.dof_frictionloss[self._v] = self.friction + braking_friction(
            net, d.qvel[self._v], self.efficiency, self.still
        )
        self._mujoco.mj_step(m, d)
        if self.hold is not None:
            self.data.qpos[self.qadr] = self.hold
            self.data.qpos[self._right] = self.hold[-1]
            self.data.qvel[self.dadr] = 0.0
        force = np.abs(self.data.actuator_force[self.act])
        pinned = ~self._free & (force >= _SATURATED * self._limit)
        self.stalled = np.where(pinned, self.stalled + dt, 0.0)

    # -- simulation -> registers -----------------------------------------------------------
    def publish(self, servos, which=None) -> None:
        """Write present position, speed, load, voltage, temperature and moving; raise alarms.

        Args:
            servos: the seven ``EmulatedServo``.
            which: indices of the servos to update (default all).
        """
        q, qd = self.coords(), self.data.qvel[self.dadr]
        ticks = np.clip(np.rint([j.ticks_float(x) for j, x in zip(self.joints, q)]), 0, 1023)
        horn_rpm = self.direction * self.reduction * qd * rad_s_to_rpm(1.0)  # [rpm] + counter-clockwise
        force = self.data.actuator_force[self.act]
        load = self.direction * force * self.scale / self.reduction / self.stall / LOAD_UNIT
        for k in range(7) if which is None else which:
            servo = servos[k]
            servo.put(CT.PRESENT_POSITION, int(ticks[k]))
            wheel = self.drive.wheel[k]  # wheel mode: speed as 0.1 % of the no-load speed
            unit = rad_s_to_rpm(self.no_load) / (DIRECTION_BIT - 1) if wheel else SPEED_UNIT_RPM
            servo.put(CT.PRESENT_SPEED, _signed(horn_rpm[k] / unit))
            servo.put(CT.PRESENT_LOAD, _signed(load[k]))
            servo.put(CT.PRESENT_VOLTAGE, min(255, round(self.supply * 10)))
            temperature = self.ambient + self.heat[k]
            servo.put(CT.PRESENT_TEMPERATURE, round(temperature))
            if abs(horn_rpm[k]) > _TURNING * SPEED_UNIT_RPM:
                self.turned[k] = self.data.time
            turning = self.data.time - self.turned[k] < _MOVING_HOLD
            moving = self.torque[k] > 0 and (
                turning or (not wheel and abs(self.goal[k] - self.setpoint[k]) > 1e-9)
            )
            servo.put(CT.MOVING, int(moving))
            if temperature > servo.get(CT.TEMPERATURE_LIMIT):
                servo.raise_alarm(ErrorBit.OVERHEATING)
            else:
                servo.clear_alarm(ErrorBit.OVERHEATING)
            volts = round(self.supply * 10)  # [0.1 V], as the registers count
            if not servo.get(CT.MIN_VOLTAGE_LIMIT) <= volts <= servo.get(CT.MAX_VOLTAGE_LIMIT):
                servo.raise_alarm(ErrorBit.INPUT_VOLTAGE)
            else:
                servo.clear_alarm(ErrorBit.INPUT_VOLTAGE)
            if self.overload_after is not None and self.stalled[k] >= self.overload_after:
                servo.raise_alarm(ErrorBit.OVERLOAD)
                self.stalled[k] = 0.0

    def overheat(self, k: int, servo, margin: float = 5.0) -> None:
        """Heat servo ``k`` to ``margin`` [deg C] above its temperature limit."""
        self.heat[k] = servo.get(CT.TEMPERATURE_LIMIT) + margin - self.ambient

    def cool(self, k: int) -> None:
        """Bring servo ``k`` back to ambient temperature."""
        self.heat[k] = 0.0


def _fast(index: np.ndarray):
    """``index`` as a slice where it is a run of consecutive indices (a view, not a copy)."""
    index = np.asarray(index)
    if len(index) and np.array_equal(index, np.arange(index[0], index[0] + len(index))):
        return slice(int(index[0]), int(index[0]) + len(index))
    return index


def _signed(value: float) -> int:
    """Speed / load register: magnitude in bits 0-9, bit 10 set for clockwise (negative)."""
    magnitude = min(1023, round(abs(value)))
    return magnitude | (DIRECTION_BIT if value < 0 and magnitude else 0)
