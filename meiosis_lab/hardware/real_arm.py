"""``RealArm``: the ``Arm`` interface on seven AX-12A servos (real, or the emulated bus).

Safety rules, in the order a command meets them:

1. Every joint and gripper command is checked against the model's limits, and its ticks against
   the servo's range, before any byte is sent (``JointLimitError`` / ``InputError`` name the
   value and the range). The servos' own angle limits are set to the joints' limits as well,
   so a stray goal from another program is refused by the servo too.
2. Speeds are limited to ``speed_limit`` times the AX-12A's no-load speed; a ``duration`` that
   would need more raises ``InputError`` with the shortest one allowed. Moves follow a quintic
   path (``motion.py``) streamed as goals, so they start and stop without a jolt.
3. Before torque comes on, each goal is set to the present position, so nothing jumps.
4. ``emergency_stop`` switches torque off on every servo with one broadcast packet and refuses
   motion until ``resume``. ``close`` (and leaving a ``with`` block, by exception or not)
   switches torque off and closes the port.
5. An overload or overheating shutdown shows as ``OverloadError`` / ``OverheatingError`` naming
   the joint; ``restore_torque`` writes the torque limits back once the cause is gone.

Two calibrations meet here. The servo calibration (``calibration=``, ``hw calibrate``) says how
each servo is mounted: its ID, the tick at joint angle 0 and its direction. The kinematic
calibration (``kinematic_calibration=``, report 4.3.3.a, ``meiosis_lab.calibration``) refines
it from measured tool points: true angle = reported angle + offset, and the identified link
lengths. Its offsets are folded into each joint's tick conversion, ``ticks = offset_t +
direction * reduction * (q - dq) / resolution``, so commands, read-backs, the limit checks and
the servos' own angle limits all speak true angles; ``move_to`` solves IK on the model with
the identified lengths (``calibration.apply_calibration``).

``follow(t, q)`` streams a timed joint path: resampled every 20 ms, every goal converted (and
so checked) before the first is sent, then sync-written at its time.
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np

from ..arm import Arm, check_path, resample_path
from ..errors import HardwareError, InputError, JointLimitError
from .bus import Bus
from .bus_errors import CorruptReplyError, NoReplyError, ServoError
from .calibration import SERVOS, Calibration, load_calibration
from .control_table import MODEL_NUMBER_AX12A, ControlTable as CT
from .motion import plan_move, quintic, wait_until_settled
from .protocol import BROADCAST_ID
from .status import ServoStatus, read_status
from .units import speed_to_units

__all__ = ["RealArm"]

_TOLERANCE = 2  # [ticks] from the goal that count as arrived
_HOLD_SLACK = 10  # [ticks] a present reading may lie past a limit (soft stop) when holding it
_STREAM_PERIOD = 0.02  # [s] between the goals of a streamed move


class RealArm(Arm):
    """The MEIOSIS arm on a serial port.

    Args:
        port: serial device (``/dev/ttyUSB0`` on Linux, ``COM3`` on Windows,
                ``/dev/tty.usbserial-*`` on macOS) or an emulated bus's ``/dev/pts/N``.
        baudrate: bus speed [bit/s].
        calibration: a ``Calibration``, a TOML path, or None for ``Calibration.default``.
        model: an ``ArmModel`` (default: the kit's model).
        speed_limit: fraction (0, 1] of the AX-12A's no-load speed a servo may use.
        torque: switch torque on at start (holding the present pose).
        configure: set angle limits and return delay in the servos' EEPROM where they differ.
        return_delay: return delay to configure [s] (AX-12A default 500 us; 0 is fastest).
        corrections: rounds of correcting compliance sag after a move (0: none).
        kinematic_calibration: None, a ``meiosis_lab.calibration.Calibration`` or its TOML
            path: joint zero offsets [rad] applied at the boundary, link lengths for ``move_to``.
        **bus_options: passed to ``Bus`` (``retries``, ``latency_ms``).
    """

    def __init__(self, port: str, baudrate: int = 1_000_000, calibration=None, *, model=None,
                 speed_limit: float = 0.5, torque: bool = True, configure: bool = True,
                 return_delay: float = 0.0, corrections: int = 2, kinematic_calibration=None,
                 **bus_options) -> None:
        from ..calibration import for_arm
        from ..model import default_model

        if not 0 < speed_limit <= 1:
            raise InputError(f"speed_limit = {speed_limit!r}; it is a fraction of the no-load "
                             f"speed in (0, 1].")
        self.model = model if model is not None else default_model()
        if calibration is None:
            calibration = Calibration.default(self.model)
        elif not isinstance(calibration, Calibration):
            calibration = load_calibration(calibration)
        self.calibration = calibration
        self.kinematic_calibration, offsets, self.kinematic_model = for_arm(
            kinematic_calibration, self.model)
        self.servos = _with_zero_offsets(calibration.joints(self.model), offsets)
        self.ids = calibration.ids
        self.speed_limit = speed_limit * float(self.model.ax12a["no_load_speed"])  # [rad/s]
        self.corrections = int(corrections)
        self.stopped = False
        self.bus = Bus(port, baudrate, **bus_options)
        try:
            self._check_servos()
            if configure:
                self._configure(round(CT.RETURN_DELAY_TIME.check(round(return_delay / 2e-6))))
            if torque:
                self.torque_on()
        except BaseException:
            self.bus.close()
            raise

    # -- state -----------------------------------------------------------------------------
    @property
    def q(self) -> np.ndarray:
        """Measured joint angles [rad], shape (6,)."""
        ticks = self._read_ticks(range(6))
        return np.array([s.angle(t) for s, t in zip(self.servos, ticks)])

    @property
    def gripper_width(self) -> float:
        """Measured finger gap [mm]."""
        finger = self.servos[6].angle(self._read_ticks([6])[0])
        return float(self.model.finger_to_width(finger)) * 1e3

    def status(self) -> list[ServoStatus]:
        """Every servo's error bits in words, temperature, voltage, load and torque limit."""
        return [read_status(self.bus, i, n) for i, n in zip(self.ids, SERVOS)]

    # -- motion ----------------------------------------------------------------------------
    def move_joints(self, q, duration: float | None = None, wait: bool = True) -> None:
        """Move to joint angles ``q`` [rad], shape (6,), in ``duration`` [s] (None: as fast as
        ``speed_limit`` allows), all joints arriving together.

        Raises:
            JointLimitError: a joint is outside its limits (nothing is sent).
            InputError: wrong shape, NaN, or a duration too short for the speed limit.
        """
        q = np.asarray(q, dtype=float)
        if q.shape != (6,):
            raise InputError(f"q must be six joint angles [rad], got shape {q.shape}.")
        goals = [s.ticks(x) for s, x in zip(self.servos, q)]
        self._move(list(range(6)), goals, duration, wait)

    def move_to(self, pose_vector, duration: float | None = None, wait: bool = True) -> None:
        """Move the tool to the pose vector ``[x, y, z] mm, [roll, pitch, yaw] deg`` (report
        4.4.2.a) through the IK solution nearest the present ``q``."""
        from ..kinematics import ik_nearest
        from ..pose import vector_to_pose

        p, R = vector_to_pose(pose_vector)
        self.move_joints(ik_nearest(p, R, self.q, model=self.kinematic_model), duration, wait)

    def grip(self, width_mm: float, duration: float | None = None, wait: bool = True) -> None:
        """Open or close the gripper to a finger gap of ``width_mm`` [mm]."""
        lo, hi = np.asarray(self.model.gripper_width_range) * 1e3
        if not np.isfinite(width_mm) or not lo <= width_mm <= hi:
            raise InputError(f"gripper width {width_mm!r} mm is outside the gripper's range "
                             f"{lo:.1f}..{hi:.1f} mm.")
        finger = float(self.model.width_to_finger(width_mm * 1e-3))
        # no sag correction: a gripper stopped by the object it holds must not squeeze harder
        self._move([6], [self.servos[6].ticks(finger)], duration, wait, correct=False)

    def home(self) -> None:
        """Move to the model's ``home`` keyframe."""
        self.move_joints(self.model.home)

    def path_bounds(self):
        """Joint limits [rad] (6, 2) and ``speed_limit`` at the joints [rad/s] (6,)."""
        return self.model.limits, self.speed_limit / np.asarray(self.model.reductions)

    def follow(self, t, q) -> None:
        """Track the timed joint path ``t`` [s] (n,), ``q`` [rad] (n, 6).

        Every sample is checked against the limits and the speed limit (``arm.check_path``)
        and the path, resampled every ``_STREAM_PERIOD`` (linear between samples), converted to
        goal ticks (each checked again) before anything moves. The arm then moves to ``q[0]``
        and the goals are sync-written at their times; at the end it waits for the servos to
        arrive and corrects their sag as ``move_joints`` does.

        Raises:
            JointLimitError, InputError: a sample outside the limits or too fast (nothing sent).
            HardwareError: the emergency stop is (or gets) engaged.
        """
        t, q = check_path(t, q, *self.path_bounds())
        _, path = resample_path(t, q, _STREAM_PERIOD)
        rows = [[s.ticks(x) for s, x in zip(self.servos, row)] for row in path]
        self.move_joints(q[0])
        self._send_timed(self.ids[:6], rows, _STREAM_PERIOD)
        self._arrive(list(range(6)), rows[-1], 0.0, True)

    def _move(self, index, goals, duration, wait, correct: bool = True) -> None:
        if self.stopped:
            raise HardwareError("the emergency stop is engaged; call resume() first.")
        present = self._read_ticks(index)
        travel = [abs(g - p) * self.servos[k].resolution for k, g, p in zip(index, goals, present)]
        plan = plan_move(travel, self.speed_limit, duration, [SERVOS[k] for k in index])
        ids = [self.ids[k] for k in index]
        if not wait or plan.duration < 2 * _STREAM_PERIOD:
            self.bus.sync_write((CT.GOAL_POSITION, CT.MOVING_SPEED),
                                dict(zip(ids, zip(goals, plan.speeds))))
            if not wait:
                return
        else:
            self._stream(ids, present, goals, plan.duration)
        self._arrive(index, goals, plan.duration, correct)

    def _arrive(self, index, goals, duration: float, correct: bool) -> None:
        """Wait for the servos ``index`` to reach ``goals`` [ticks] (or stop short), then
        correct their sag ``corrections`` times if ``correct``."""
        ticks = wait_until_settled(lambda: self._read_ticks(index), goals, 0.0, _TOLERANCE,
                                   1.0 + 0.5 * duration)
        aims = list(goals)
        for _ in range(self.corrections if correct else 0):
            ticks = self._correct(index, goals, aims, ticks)

    def _stream(self, ids, start, goals, duration: float) -> None:
        """Send the quintic path from ``start`` to ``goals`` [ticks] as a goal about every
        ``_STREAM_PERIOD``; each goal lies between start and end, so inside the limits."""
        n = max(1, math.ceil(duration / _STREAM_PERIOD))
        rows = [[round(a + (b - a) * quintic(k / n)) for a, b in zip(start, goals)]
                for k in range(n + 1)]
        self._send_timed(ids, rows, duration / n)

    def _send_timed(self, ids, rows, period: float) -> None:
        """Sync-write the goal ``rows[k]`` [ticks] (one per servo of ``ids``) at ``k * period``
        [s] from now, at the speed limit (the path is slower: the servos just follow); late
        rows go out at once, in order. Stops with ``HardwareError`` if the emergency stop is
        engaged meanwhile."""
        units = speed_to_units(self.speed_limit)
        t0 = time.monotonic()
        for k, row in enumerate(rows):
            if self.stopped:
                raise HardwareError("the emergency stop was engaged during the move; call "
                                    "resume() first.")
            time.sleep(max(0.0, t0 + k * period - time.monotonic()))
            self.bus.sync_write((CT.GOAL_POSITION, CT.MOVING_SPEED),
                                {i: (g, units) for i, g in zip(ids, row)})

    def _correct(self, index, goals, aims, ticks):
        """Aim past each goal by the sag its loaded servo shows (its compliance slope), by
        integrating the remaining error; an aim never passes the joint's limits."""
        changed = {}
        for n, (k, g, t) in enumerate(zip(index, goals, ticks)):
            if abs(g - t) > _TOLERANCE:
                lo, hi = self.servos[k].tick_limits()
                aims[n] = min(max(aims[n] + g - t, lo), hi)
                changed[self.ids[k]] = aims[n]
        if not changed:
            return ticks
        self.bus.sync_write(CT.GOAL_POSITION, changed)
        return wait_until_settled(lambda: self._read_ticks(index), goals, 0.0, _TOLERANCE, 1.0)

    # -- torque ----------------------------------------------------------------------------
    def torque_on(self) -> None:
        """Hold the present pose: goals to the present positions, then torque on."""
        for k, servo_id in enumerate(self.ids):
            if self._read(servo_id, CT.TORQUE_LIMIT, tolerate=0x7F) == 0:
                raise HardwareError(f"{SERVOS[k]} (servo {servo_id}) has torque limit 0 after a "
                                    f"shutdown (overload or overheating): remove the cause, "
                                    f"then call restore_torque().")
        hold = {}
        for k, t in enumerate(self._read_ticks(range(7))):
            lo, hi = self.servos[k].tick_limits()
            if not lo - _HOLD_SLACK <= t <= hi + _HOLD_SLACK:
                raise JointLimitError(f"{SERVOS[k]} reads tick {t}, outside its range {lo}..{hi}"
                                      f"; move it inside by hand, or recalibrate.")
            hold[self.ids[k]] = min(max(t, lo), hi)
        self.bus.sync_write(CT.GOAL_POSITION, hold)
        self.bus.sync_write(CT.TORQUE_ENABLE, {i: 1 for i in self.ids})
        self.stopped = False

    def torque_off(self) -> None:
        """Let every servo go limp."""
        self.bus.sync_write(CT.TORQUE_ENABLE, {i: 0 for i in self.ids})

    def emergency_stop(self) -> None:
        """Torque off on every servo on the bus with one broadcast packet (sent twice), and
        refuse motion until ``resume``. Never raises while the port is open."""
        self.stopped = True
        for _ in range(2):
            try:
                self.bus.write(BROADCAST_ID, CT.TORQUE_ENABLE, 0)
            except HardwareError:
                pass

    def resume(self) -> None:
        """Leave the emergency stop: hold the present pose with torque on."""
        self.torque_on()

    def restore_torque(self) -> None:
        """Write each servo's torque limit back to its max torque (after a shutdown)."""
        for servo_id, name in zip(self.ids, SERVOS):
            limit = self._read(servo_id, CT.MAX_TORQUE, tolerate=0x7F)
            self._named(name, lambda: self.bus.write(servo_id, CT.TORQUE_LIMIT, limit))

    def close(self) -> None:
        """Torque off and close the port; safe to call twice, and after any failure."""
        if not self.bus.is_open:
            return
        try:
            self.bus.write(BROADCAST_ID, CT.TORQUE_ENABLE, 0)
        except HardwareError:
            pass
        finally:
            self.bus.close()

    # -- internals -------------------------------------------------------------------------
    def _check_servos(self) -> None:
        for servo_id, name in zip(self.ids, SERVOS):
            number = self._named(name, lambda: self.bus.read(servo_id, CT.MODEL_NUMBER,
                                                             tolerate=0x7F))
            if number != MODEL_NUMBER_AX12A:
                raise HardwareError(f"{name} (servo {servo_id}) is model {number}, not an AX-12A "
                                    f"({MODEL_NUMBER_AX12A}); check the IDs (`hw scan`).")

    def _configure(self, return_delay: int) -> None:
        for k, servo_id in enumerate(self.ids):
            cw, ccw = self.servos[k].tick_limits()
            for reg, value in ((CT.CW_ANGLE_LIMIT, cw), (CT.CCW_ANGLE_LIMIT, ccw),
                               (CT.RETURN_DELAY_TIME, return_delay)):
                if self._read(servo_id, reg) != value:  # EEPROM: write only what differs
                    self._named(SERVOS[k], lambda: self.bus.write(servo_id, reg, value))

    def _read(self, servo_id, reg, tolerate=0):
        name = SERVOS[self.ids.index(servo_id)]
        return self._named(name, lambda: self.bus.read(servo_id, reg, tolerate=tolerate))

    def _read_ticks(self, index) -> list[int]:
        return [self._read(self.ids[k], CT.PRESENT_POSITION) for k in index]

    @staticmethod
    def _named(name, call):
        try:
            return call()
        except (ServoError, NoReplyError, CorruptReplyError) as exc:
            exc.args = (f"{name}: {exc.args[0]}",)
            raise


def _with_zero_offsets(servos, offsets):
    """The joints' tick conversions with the kinematic zero offsets ``offsets`` [rad] (6,)
    folded in: the goal of true angle ``q`` is that of reported angle ``q - dq``,
    ``offset_t - direction * reduction * dq / resolution``; the gripper is unchanged."""
    return tuple(dataclasses.replace(s, offset=s.offset - s.direction * s.reduction * float(dq)
                                     / s.resolution) for s, dq in zip(servos[:6], offsets)) \
        + tuple(servos[6:])
