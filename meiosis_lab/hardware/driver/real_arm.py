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
   parks the arm slowly on its rest pose, then switches torque off and closes the port; a
   Ctrl-C inside a move or ``follow`` first sets every goal to the present position, so the
   arm holds where it is, torque on.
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

import os
import time
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from ...arm import (
    Arm,
    MoveRecord,
    Tracking,
    check_holdable,
    check_seconds,
    checked_path,
    tracking_of,
)
from ...checks import as_flag, as_instance, as_integer, as_number
from ...deprecated import renamed_attribute
from ...errors import ArrivalError, HardwareError, InputError, JointLimitError
from . import holding
from .arm_setup import check_models, holding_goals, named, with_zero_offsets
from .arm_setup import configure as configure_servos
from .bus import Bus
from .control_table import ControlTable as CT
from .motion import plan_move
from .servo_mounting import SERVOS, ServoMounting, load_calibration
from .settle import settle
from .status import ServoStatus, read_status
from .stopping import REST, broadcast_torque_off, close_safely, park_duration
from .streaming import STREAM_PERIOD, quintic_rows, send_timed
from .units import speed_to_units

if TYPE_CHECKING:
    from ...calibration import Calibration
    from ...model import ArmModel

__all__ = ["RealArm", "REST"]  # REST: the rest pose ``close`` parks on (``stopping``)


class RealArm(Arm):
    """The MEIOSIS arm on a serial port.

    Args:
        port: serial device (``/dev/ttyUSB0`` on Linux, ``COM3`` on Windows,
                ``/dev/tty.usbserial-*`` on macOS) or an emulated bus's ``/dev/pts/N``.
        baudrate: bus speed [bit/s].
        calibration: a ``ServoMounting``, a TOML path, or None for ``ServoMounting.default``.
        model: an ``ArmModel`` (default: the kit's model).
        speed: fraction (0, 1] of the AX-12A's no-load speed a servo may use (``SimArm``'s
            ``speed``; ``speed_limit`` is the same, its older name).
        torque: switch torque on at start (holding the present pose).
        configure: set angle limits and return delay in the servos' EEPROM where they differ.
        return_delay: return delay to configure [s] (AX-12A default 500 us; 0 is fastest).
        corrections: rounds of correcting compliance sag at rest after a move (0: none).
        timeout: longest wait [s] for the servos to come to rest after a move.
        payload: mass [kg] held at the tool point (for the hold check).
        kinematic_calibration: None, a ``meiosis_lab.calibration.Calibration`` or its TOML
            path: joint zero offsets [rad] applied at the boundary, link lengths for ``move_to``.
        **bus_options: passed to ``Bus`` (``retries``, ``latency_ms``; ``exclusive`` is True:
            a second program opening the port gets a clear error).
    """

    model = renamed_attribute("model", "arm_model", "RealArm")  # arm_model: the ArmModel it drives

    def __init__(
        self,
        port: str,
        baudrate: int = 1_000_000,
        calibration: ServoMounting | str | os.PathLike | None = None,
        *,
        model: ArmModel | None = None,
        speed: float = 0.5,
        speed_limit: float | None = None,
        torque: bool = True,
        configure: bool = True,
        return_delay: float = 0.0,
        corrections: int = 6,
        timeout: float = 3.0,
        payload: float = 0.0,
        kinematic_calibration: Calibration | str | os.PathLike | None = None,
        **bus_options: Any,
    ) -> None:
        from ...calibration import for_arm
        from ...model import ArmModel, default_model
        from .bringup import _baudrate, _port_name

        port, baudrate = _port_name(port), _baudrate("baudrate", baudrate)
        speed_limit = as_number(
            "speed" if speed_limit is None else "speed_limit",
            speed if speed_limit is None else speed_limit,
            "a fraction of the no-load speed",
            0.0,
            1.0,
            above=True,
        )
        torque, configure = as_flag("torque", torque), as_flag("configure", configure)
        return_delay = as_number(
            "return_delay", return_delay, "the return delay [s]", 0.0, CT.RETURN_DELAY_TIME.high * 2e-6
        )
        corrections = as_integer("corrections", corrections, "rounds of sag correction", 0, 100)
        timeout = check_seconds("timeout", timeout)
        payload = as_number("payload", payload, "a held mass [kg]", 0.0, 100.0)
        as_instance("model", model, ArmModel, "an ArmModel (ml.load_model(...)), or None", True)
        self.arm_model = model if model is not None else default_model()
        if calibration is None:
            calibration = ServoMounting.default(self.model)
        elif not isinstance(calibration, ServoMounting):
            calibration = load_calibration(calibration)
        self.calibration = calibration
        self.kinematic_calibration, offsets, self.kinematic_model = for_arm(kinematic_calibration, self.model)
        self.servos = with_zero_offsets(calibration.joints(self.model), offsets)
        self.ids = calibration.ids
        self.speed_limit = speed_limit * float(self.model.ax12a["no_load_speed"])  # [rad/s]
        self.max_speed = self.speed_limit / np.asarray(self.model.reductions)  # [rad/s] joints
        self.corrections, self.timeout, self.payload = int(corrections), timeout, float(payload)
        self.tick = np.array([s.resolution / s.reduction for s in self.servos[:6]])  # [rad]
        self.goal: np.ndarray | None = None  # [rad] (6,) the last commanded joint angles
        self.last_move: MoveRecord | None = None
        self.stopped = False
        self.bus = Bus(port, baudrate, **{"exclusive": True, **bus_options})
        try:
            check_models(self.bus, self.ids, SERVOS)
            if configure:
                configure_servos(
                    self.bus,
                    self.ids,
                    SERVOS,
                    self.servos,
                    round(CT.RETURN_DELAY_TIME.check(round(return_delay / 2e-6))),
                )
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
    def move_joints(self, q: ArrayLike, duration: float | None = None, wait: bool = True) -> None:
        """Move to joint angles ``q`` [rad], shape (6,), in ``duration`` [s] (None: as fast as
        ``speed_limit`` allows), all joints arriving together.

        Raises:
            JointLimitError: a joint is outside its limits (nothing is sent).
            TorqueLimitError: a servo could not hold the pose (nothing is sent).
            SpeedLimitError: a duration too short for the speed limit (nothing is sent).
            InputError: wrong shape or NaN.
            ArrivalError: a joint ended more than ``ARRIVAL_TICKS`` from its goal.
        """
        from ...kinematics import check_q

        duration = check_seconds("duration", duration, allow_none=True)
        wait = as_flag("wait", wait)
        q = check_q(q)
        if q.shape != (6,):
            raise InputError(f"q must be six joint angles [rad], got shape {q.shape}.")
        goals = [s.ticks(x) for s, x in zip(self.servos, q)]
        check_holdable(q, self.model, self.payload, holding.HOLD_FRACTION)
        try:
            self._move(list(range(6)), goals, duration, wait, q=q)
        except ArrivalError:
            self.goal = q.copy()  # it was sent: the next move starts from it
            raise
        self.goal = q.copy()

    def move_to(self, pose_vector: ArrayLike, duration: float | None = None, wait: bool = True) -> None:
        """Move the tool to the pose vector ``[x, y, z] mm, [roll, pitch, yaw] deg`` (report
        4.4.2.a) through the IK solution nearest the last commanded ``goal`` (the ``Arm``
        contract; the measured ``q`` before the first move)."""
        from ...kinematics import ik_nearest
        from ...pose import vector_to_pose

        duration = check_seconds("duration", duration, allow_none=True)
        wait = as_flag("wait", wait)
        p, R = vector_to_pose(pose_vector)
        seed = self.q if self.goal is None else self.goal
        self.move_joints(ik_nearest(p, R, seed, model=self.kinematic_model), duration, wait)

    def grip(self, width_mm: float, duration: float | None = None, wait: bool = True) -> None:
        """Open or close the gripper to a finger gap of ``width_mm`` [mm]."""
        width_mm = as_number("width_mm", width_mm, "the finger gap [mm]")
        duration = check_seconds("duration", duration, allow_none=True)
        wait = as_flag("wait", wait)
        lo, hi = np.asarray(self.model.gripper_width_range) * 1e3
        if not np.isfinite(width_mm) or not lo <= width_mm <= hi:
            raise JointLimitError(
                f"gripper width {width_mm!r} mm is outside its range "
                f"{lo:.1f} to {hi:.1f} mm (report 4.3.7.a); nothing moved."
            )
        finger = float(self.model.width_to_finger(width_mm * 1e-3))
        # no sag correction: a gripper stopped by the object it holds must not squeeze harder
        self._move([6], [self.servos[6].ticks(finger)], duration, wait, correct=False)

    def home(self) -> None:
        """Move to the model's ``home`` keyframe."""
        self.move_joints(self.model.home)

    def path_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Joint limits [rad] (6, 2) and ``speed_limit`` at the joints [rad/s] (6,)."""
        return self.model.limits, self.speed_limit / np.asarray(self.model.reductions)

    def follow(self, t: ArrayLike, q: ArrayLike) -> Tracking:
        """Track the timed joint path ``t`` [s] (n,), ``q`` [rad] (n, 6).

        Every sample is checked against the limits and the speed limit (``arm.check_path``)
        and the path, resampled every ``STREAM_PERIOD`` (linear between samples), converted to
        goal ticks (each checked again) before anything moves. The arm then moves to ``q[0]``
        and the goals are sync-written at their times; at the end it waits for the servos to
        arrive and corrects their sag as ``move_joints`` does.

        Returns:
            Tracking: the tool's error where the driver measures it, once the arm has arrived
            at the path's end (a servo bus cannot read six positions every 20 ms and keep the
            stream on time).

        Raises:
            JointLimitError, SpeedLimitError, TorqueLimitError: before anything is sent.
            HardwareError: the emergency stop is (or gets) engaged.
            ArrivalError: the end of the path was missed.
        """
        hold = holding.HOLD_FRACTION
        given = checked_path(
            t,
            q,
            self.path_bounds(),
            lambda row: check_holdable(row, self.model, self.payload, hold),
            STREAM_PERIOD,
        )
        times, path_q = given.t, given.q
        rows = [[s.ticks(x) for s, x in zip(self.servos, row)] for row in given.q_sent]
        self.move_joints(path_q[0])
        began = time.monotonic()
        self._send_timed(self.ids[:6], rows, STREAM_PERIOD)
        self.goal = path_q[-1].copy()
        self._arrive(list(range(6)), rows[-1], float(times[-1] - times[0]), True)
        assert self.last_move is not None  # set by _arrive
        took, saturated = time.monotonic() - began, len(self.last_move.saturated)
        return tracking_of([took], path_q[-1], self.q, self.kinematic_model, saturated, "offset")

    def _move(self, index, goals, duration, wait, correct: bool = True, q=None) -> None:
        """Move the servos ``index`` to ``goals`` [ticks]. With ``q`` (the six joints' goal
        [rad]), the poses along the way are checked first (``holding.check_path``), and a move
        without ``duration`` is slowed where a servo lifts a heavy load (``holding``)."""
        if self.stopped:
            raise HardwareError("the emergency stop is engaged; call resume() first.")
        present = self._read_ticks(index)
        travel = [abs(g - p) * self.servos[k].resolution for k, g, p in zip(index, goals, present)]
        if q is not None:
            here = np.array([self.servos[k].angle(t) for k, t in zip(index, present)])
            duration = holding.checked_duration(here, q, travel, duration, self)
        plan = plan_move(travel, self.speed_limit, duration, [SERVOS[k] for k in index])
        ids = [self.ids[k] for k in index]
        if not wait or plan.duration < 2 * STREAM_PERIOD:
            self.bus.sync_write((CT.GOAL_POSITION, CT.MOVING_SPEED), dict(zip(ids, zip(goals, plan.speeds))))
            if not wait:
                return
        else:
            self._stream(ids, self._aims(ids), goals, plan.duration)
        self._arrive(index, goals, plan.duration, correct)

    def _arrive(self, index, goals, duration: float, correct: bool) -> None:
        """Wait for rest, correct the sag, judge the arrival (``settle``); the gripper
        (``correct`` False) stops on what it holds: no correction, no judgement."""
        self.last_move, miss = settle(self, index, goals, duration, correct)
        if correct and miss is not None:
            raise miss

    def _stream(self, ids, start, goals, duration: float) -> None:
        """Send the quintic path from ``start`` to ``goals`` [ticks] as a goal about every
        ``STREAM_PERIOD`` (``streaming.quintic_rows``)."""
        limits = [self.servos[self.ids.index(i)].tick_limits() for i in ids]
        self._send_timed(ids, *quintic_rows(start, goals, duration, limits))

    def _send_timed(self, ids, rows, period: float) -> None:
        """Sync-write the goal rows [ticks] every ``period`` [s] (``streaming.send_timed``);
        after Ctrl-C the arm holds where it is (``hold``)."""
        try:
            send_timed(self.bus, ids, rows, period, speed_to_units(self.speed_limit), lambda: self.stopped)
        except KeyboardInterrupt:
            self.hold()
            raise

    def hold(self) -> None:
        """Stop where the arm is, torque on: every joint's goal to its present position (after
        Ctrl-C in a move; the servos would otherwise finish the last goal sent)."""
        here = self._read_ticks(range(6))
        self.bus.sync_write(CT.GOAL_POSITION, dict(zip(self.ids[:6], here)))
        self.goal = np.array([s.angle(t) for s, t in zip(self.servos[:6], here)])

    # -- torque ----------------------------------------------------------------------------
    def torque_on(self) -> None:
        """Hold the present pose: goals to the present positions, then torque on."""
        hold = holding_goals(self.bus, self.ids, SERVOS, self.servos)
        self.bus.sync_write(CT.GOAL_POSITION, hold)
        self.bus.sync_write(CT.TORQUE_ENABLE, dict.fromkeys(self.ids, 1))
        self.goal = np.array([s.angle(hold[i]) for s, i in zip(self.servos[:6], self.ids)])
        self.stopped = False

    def torque_off(self) -> None:
        """Let every servo go limp."""
        self.bus.sync_write(CT.TORQUE_ENABLE, dict.fromkeys(self.ids, 0))

    def emergency_stop(self) -> None:
        """Torque off on every servo on the bus with one broadcast packet (sent twice), and
        refuse motion until ``resume``. Never raises while the port is open."""
        self.stopped = True
        broadcast_torque_off(self.bus, times=2)

    def resume(self) -> None:
        """Leave the emergency stop: hold the present pose with torque on."""
        self.torque_on()

    def restore_torque(self) -> None:
        """Write each servo's torque limit back to its max torque (after a shutdown)."""
        for servo_id, name in zip(self.ids, SERVOS):
            limit = self._read(servo_id, CT.MAX_TORQUE, tolerate=0x7F)
            self._named(name, lambda: self.bus.write(servo_id, CT.TORQUE_LIMIT, limit))  # noqa: B023 (the function is called at once, in this turn of the loop)

    def park(self, q: ArrayLike | None = None) -> None:
        """Move slowly (a quarter of ``speed``) to the rest pose ``q`` [rad] (default
        ``REST``) so that torque can go off safely."""
        from ...kinematics import check_q

        goal = REST if q is None else check_q(q)
        self.move_joints(goal, park_duration(goal, self.q, self.max_speed))

    def close(self) -> None:
        """Park the arm slowly on its rest pose (``park``), then torque off and close the port.
        Safe to call twice, after an emergency stop (no parking then), and after any failure
        (an unplugged adapter): it never raises (``stopping.close_safely``)."""
        close_safely(self)

    # -- internals -------------------------------------------------------------------------
    def _read(self, servo_id, reg, tolerate=0):
        name = SERVOS[self.ids.index(servo_id)]
        return self._named(name, lambda: self.bus.read(servo_id, reg, tolerate=tolerate))

    def _aims(self, ids) -> list[int]:
        """Where the servos ``ids`` are aimed [ticks] (their goal registers), where a streamed
        path starts: a sag-corrected servo is aimed past where it rests, and a path from its
        present position would drop it by its sag at once, to lift it again from a standstill
        (near its stall torque, that pins it at its limit until it shuts down)."""
        return [self._read(i, CT.GOAL_POSITION) for i in ids]

    def _read_ticks(self, index) -> list[int]:
        return [self._read(self.ids[k], CT.PRESENT_POSITION) for k in index]

    _named = staticmethod(named)
