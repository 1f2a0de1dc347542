"""The one ``Arm`` interface that ``SimArm`` and ``RealArm`` implement, and its contract.

A lab written for the simulator runs unchanged on the real arm: notebooks swap one line,
``arm = SimArm()`` for ``arm = RealArm("/dev/ttyUSB0")``. Both behave alike (``tests/
test_arm_contract.py`` runs the same cases on both):

- **Refusals, before anything moves.** A joint outside its limits, a gripper width outside its
  range: ``JointLimitError``. A ``duration`` too short for the speed limit, a path too fast:
  ``SpeedLimitError`` (a ``JointLimitError`` and an ``InputError``). A pose out of reach:
  ``UnreachableError`` (or ``JointLimitError`` when only the limits forbid it). A pose whose
  static torque one servo cannot give, ``G(q)`` with the held ``payload`` against the servo's
  limit through its reduction (``check_holdable``): ``TorqueLimitError`` (a
  ``JointLimitError``), naming the joint, the torque needed and the torque available.
- **Speed** is one unit on both: ``speed``, a fraction (0, 1] of the AX-12A's no-load speed;
  ``max_speed`` is what it allows at each joint [rad/s] (6,).
- **IK seed.** ``move_to`` solves IK nearest the last commanded goal ``goal`` [rad], not the
  measured ``q``: the goal is exact and the same on both arms, while the measured angles carry
  sag, a tick of quantisation and friction, so seeding from them could pick another branch
  near a branch boundary and make the same plan move differently on the two arms.
- **Arrival.** A move returns when every joint is still (``SimArm``: every joint slower than
  ``still_speed`` over ``STILL_WINDOW``; ``RealArm``: Moving = 0 and present speed ~0 in at
  least three readings spanning the window), or when a timeout passes. Then each joint still
  more than ``CORRECT_TICKS`` off its goal, at rest and under sustained load, is aimed past its
  goal by its remaining error (the sag), never further than its load explains (load / stiffness,
  plus a tick); up to ``corrections`` rounds. A joint still more than ``ARRIVAL_TICKS`` off
  raises ``ArrivalError`` naming the joint, its error and the reason (saturated servo,
  friction band, timeout, servo fault); the arm holds where it is. ``last_move`` keeps the
  ``MoveRecord`` of the last move (with the joints that saturated on the way).
- **Following a path.** ``follow(t, q)`` returns a ``Tracking`` record: the tool's error along
  the path where the arm can measure it (``SimArm`` at every step, ``RealArm`` at every read-back).

A timed joint path (a writing plan, any sampled trajectory) is followed with ``follow(t, q)``.
Before anything moves, every sample is checked (``check_path``): inside the joint limits
(report 4.3.6.a) and, between samples, no joint faster than the arm's speed limit,
``|q[k+1] - q[k]| / (t[k+1] - t[k]) <= v_max``. Between samples the path is linear in time,
and implementations resample it at their own period (``resample_path``): linear interpolation
of points inside the box of joint limits stays inside it, and its speed never exceeds the
largest speed between the original samples.
"""

from __future__ import annotations

import abc
import dataclasses
import math
from collections.abc import Callable
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from .checks import as_array, as_number
from .errors import ArrivalError, InputError, SpeedLimitError, TorqueLimitError
from .joint_limits import check_within
from .motion_profile import PEAK

__all__ = [
    "Arm",
    "check_path",
    "resample_path",
    "checked_path",
    "ArmPath",
    "Tracking",
    "MoveRecord",
    "holding_torque",
    "available_torque",
    "check_holdable",
    "arrival_error",
    "ARRIVAL_TICKS",
    "CORRECT_TICKS",
    "HOLD_FRACTION",
    "JOINT_NAMES",
    "STILL_SPEED",
    "STILL_WINDOW",
    "MIN_READINGS",
    "tracking_of",
    "check_seconds",
    "LONGEST",
]

JOINT_NAMES = ("joint1", "joint2", "joint3", "joint4", "joint5", "joint6")
ARRIVAL_TICKS = 2.0  # [servo ticks] a joint farther than this from its goal at rest has missed
CORRECT_TICKS = 0.1  # [servo ticks] a joint at rest farther than this is aimed past its goal
# (or the least error the arm can see: RealArm reads whole ticks)
HOLD_FRACTION = 0.9  # of a servo's stall torque a pose may need to hold: the rest moves it
_G0 = 9.81  # [m/s^2] used only when the model has no gravity vector
STILL_SPEED = 2 * 0.111 * 2 * math.pi / 60  # [rad/s at the horn] "not turning": 2 units of the
# AX-12A's present speed (0.111 rpm a unit); at joint k it is STILL_SPEED / N_k
STILL_WINDOW = 0.1  # [s] the still readings must span ...
MIN_READINGS = 3  # ... with at least this many of them (RealArm)
LONGEST = 600.0  # [s] the longest a move, a settle, a lead-in or a hold may last: ten minutes


def check_seconds(name: str, value, allow_none: bool = False, longest: float = LONGEST):
    """``value`` [s] as a float in [0, ``longest``] (or None with ``allow_none``), else an
    ``InputError`` naming ``name`` (a text, NaN, a negative time, a time of years)."""
    if allow_none and value is None:
        return None
    return as_number(name, value, "a time [s]" + (" or None" if allow_none else ""), 0.0, longest)


@dataclasses.dataclass(frozen=True)
class Tracking:
    """How well the tool followed a trajectory (report 4.3.3: +-1 mm, +-5 deg).

    Attributes:
        t: [s] (n,). q_desired, q: [rad] (n, 6).
        position_error: tool-point distance [mm] (n,). angle_error: eigen angle [deg] (n,).
        saturated: steps at which an actuator was at its force range, or an offset goal
            was clipped to the joint range. compensation: the mode used.
    """

    t: np.ndarray
    q_desired: np.ndarray
    q: np.ndarray
    position_error: np.ndarray
    angle_error: np.ndarray
    saturated: int
    compensation: str | None

    max_mm = property(lambda self: float(self.position_error.max()), doc="Largest error [mm].")
    max_deg = property(lambda self: float(self.angle_error.max()), doc="Largest error [deg].")
    rms_mm = property(
        lambda self: float(np.sqrt(np.mean(self.position_error**2))),
        doc="Root-mean-square tool-point error [mm].",
    )

    def meets(self, mm: float = 1.0, deg: float = 5.0) -> bool:
        """True if every sample is within ``mm`` [mm] and ``deg`` [deg] (4.3.3)."""
        return self.max_mm <= mm and self.max_deg <= deg


def tracking_of(t, q_desired, q, model, saturated: int = 0, compensation=None) -> Tracking:
    """A ``Tracking`` from desired and measured joint angles [rad] (n, 6) at times ``t`` [s]."""
    from .kinematics import fk
    from .rotations import eigen_angle

    q_desired, q = np.asarray(q_desired, float).reshape(-1, 6), np.asarray(q, float).reshape(-1, 6)
    p_d, R_d = fk(q_desired, model=model)
    p, R = fk(q, model=model)
    return Tracking(
        t=np.asarray(t, float),
        q_desired=q_desired,
        q=q,
        position_error=1e3 * np.linalg.norm(p - p_d, axis=-1),
        angle_error=np.degrees(eigen_angle(R_d, R)),
        saturated=int(saturated),
        compensation=compensation,
    )


@dataclasses.dataclass(frozen=True)
class MoveRecord:
    """What the last move did.

    Attributes:
        goal: the commanded joint angles [rad] (n,).
        q: the measured angles when the move returned [rad] (n,).
        error: ``q - goal`` [rad] (n,).
        still: the joints were still at the end (False: the timeout ended the wait).
        saturated: names of the joints whose servo was at its torque limit during the move.
        corrections: rounds of sag correction sent.
        duration: the planned travel time [s].
    """

    goal: np.ndarray
    q: np.ndarray
    error: np.ndarray
    still: bool
    saturated: tuple
    corrections: int
    duration: float


def holding_torque(q, model, payload: float = 0.0) -> np.ndarray:
    """Static joint torques [N m] (..., 6) that hold the arm at ``q`` [rad] (..., 6):
    ``G(q) + m g J_v,z(q)`` (report 5.5's gravity vector, plus a held object of ``payload``
    [kg] at the tool point: its potential ``m g z`` differentiated through the Jacobian)."""
    from .dynamics import dynamics_for

    tau = dynamics_for(model).G(q)
    if payload:
        from .kinematics import jacobian

        g = -float(model.mj_model.opt.gravity[2]) or _G0
        tau = tau + payload * g * jacobian(q, model=model)[..., 2, :]
    return tau


def available_torque(model) -> np.ndarray:
    """The torque each joint's servo gives at stall through its reduction [N m] (6,): the
    model's actuator force range (``stall torque x reduction``, models/meiosis/README.md)."""
    mj = model.mj_model
    ids = [mj.actuator(name).id for name in JOINT_NAMES]
    return np.abs(mj.actuator_forcerange[ids]).max(axis=1)


def check_holdable(q, model, payload: float = 0.0, fraction: float = HOLD_FRACTION):
    """``q`` [rad] (6,) if every servo can hold the arm there, else ``TorqueLimitError``.

    A position servo holds a pose only if the static torque ``|G(q)|`` (with the payload) is
    below its stall torque through the reduction, with ``1 - fraction`` left to start moving.
    """
    need = np.abs(holding_torque(np.asarray(q, float), model, payload))
    have = fraction * available_torque(model)
    if np.any(need > have):
        j = int(np.argmax(need / have))
        raise TorqueLimitError(
            f"{JOINT_NAMES[j]} would need {need[j]:.2f} N m to hold this pose"
            + (f" with {payload * 1e3:.0f} g held" if payload else "")
            + f", over the {have[j]:.2f} N m its servo gives ({fraction:.0%} of the "
            f"{have[j] / fraction:.2f} N m stall torque through its reduction); bring the pose "
            f"closer to the base or lower; nothing moved."
        )
    return q


def arrival_error(names, error, tick, reasons) -> ArrivalError | None:
    """The ``ArrivalError`` of the joint farthest past ``ARRIVAL_TICKS``, or None.

    Args:
        names: joint names (n,). error: measured - goal [rad] (n,).
        tick: one servo tick at each joint [rad] (n,). reasons: why each joint may be off (n,).
    """
    ticks = np.abs(np.asarray(error, float)) / np.asarray(tick, float)
    if not np.any(ticks > ARRIVAL_TICKS):
        return None
    j = int(np.argmax(ticks))
    return ArrivalError(
        f"{names[j]} stopped {math.degrees(error[j]):+.2f} deg ({ticks[j]:.1f} ticks) from its "
        f"goal, over the {ARRIVAL_TICKS:g}-tick arrival tolerance: {reasons[j]}. The arm holds "
        f"where it is; " + _ADVICE.get(reasons[j], "check the servo."),
        names[j],
        float(error[j]),
        reasons[j],
    )


_ADVICE = {
    "saturated servo": "its servo was at its torque limit: lighten the load or choose a pose "
    "closer to the base.",
    "friction band": "friction holds it short; move again, or accept the error.",
    "timeout": "it had not stopped moving when the wait ended; something is swinging it or pushing it.",
    "servo fault": "read arm.status() for the servo's alarms.",
}


def check_path(t, q, limits, speed):
    """Return ``(t, q)`` as float arrays if the timed joint path is one the arm can follow.

    Args:
        t: sample times [s], shape (n,), strictly increasing, n >= 1.
        q: joint angles [rad], shape (n, 6).
        limits: joint limits [rad], shape (6, 2).
        speed: the fastest each joint may turn [rad/s], shape (6,).

    Raises:
        InputError: wrong shapes, NaN or infinite values, or times that do not increase.
        JointLimitError: a sample outside the limits, or a joint too fast between two samples;
            the message names the joint, the time, the value and the allowed range.
    """
    t, q = as_array("t", t, None, "sample times [s]"), as_array("q", q, None, "joint angles [rad]")
    if t.ndim != 1 or q.shape != (len(t), 6) or len(t) == 0:
        raise InputError(
            f"a timed joint path is t (n,) [s] and q (n, 6) [rad]; got t {t.shape} and q {q.shape}."
        )
    if not (np.isfinite(t).all() and np.isfinite(q).all()):
        raise InputError("the path has NaN or infinite times or angles; give finite values.")
    dt = np.diff(t)
    if np.any(dt <= 0):
        k = int(np.argmax(dt <= 0))
        raise InputError(
            f"the path's times must increase: t[{k + 1}] = {t[k + 1]:.4f} s follows "
            f"t[{k}] = {t[k]:.4f} s; sort the samples and remove repeats."
        )
    check_within(q, limits, lambda k: (f" at t = {t[k[0]]:.3f} s", f"sample {k[0]}"))
    speed = np.broadcast_to(np.asarray(speed, dtype=float), (6,))
    if len(t) > 1:
        ratio = np.abs(np.diff(q, axis=0)) / dt[:, None] / speed
        if ratio.max() > 1 + 1e-6:
            k, j = map(int, np.unravel_index(int(np.argmax(ratio)), ratio.shape))
            raise SpeedLimitError(
                f"joint {j + 1} would turn at {ratio[k, j] * speed[j]:.3f} rad/s between "
                f"t = {t[k]:.3f} and {t[k + 1]:.3f} s, over its limit {speed[j]:.3f} rad/s; "
                f"slow the path down by {ratio.max():.2f} times or more; nothing moved."
            )
    return t, q


def resample_path(t, q, period: float):
    """The path sampled every ``period`` [s] from ``t[0]``, linear between the samples
    ``(t [s] (n,), q [rad] (n, 6))``; the last sample is ``q[-1]`` exactly.

    Returns:
        ``(times [s] (m,), q [rad] (m, 6))``, times from 0, ``m = ceil(T / period) + 1``.
    """
    duration = float(t[-1] - t[0])
    m = int(math.ceil(duration / period - 1e-9)) + 1
    times = np.arange(m) * period
    out = np.column_stack([np.interp(times, t - t[0], q[:, j]) for j in range(6)])
    out[-1] = q[-1]
    return times, out


class ArmPath(NamedTuple):
    """A path an arm has checked (``Arm.checked_path``): as given and resampled for its servos."""

    t: np.ndarray  # the path's times [s] (n,), as given
    q: np.ndarray  # its samples [rad] (n, 6)
    t_sent: np.ndarray  # times [s] (m,) from 0, one every period of the arm
    q_sent: np.ndarray  # the path at those times [rad] (m, 6), linear between the samples


def checked_path(t, q, bounds, holds: Callable[[list], None], period: float) -> ArmPath:
    """The timed path ``t`` [s] (n,), ``q`` [rad] (n, 6), checked before anything moves, then
    resampled every ``period`` [s] (``resample_path``).

    Every sample is checked against ``bounds`` (the joint limits [rad] (6, 2) and speeds
    [rad/s] (6,), ``check_path``), and 50 poses spread along it and its last against the
    servos' torque (``holds(q_row)``, ``check_holdable`` with the arm's model and payload).
    """
    times, path = check_path(t, q, *bounds)
    for row in path[:: max(1, len(path) // 50)].tolist() + [path[-1]]:
        holds(row)
    return ArmPath(times, path, *resample_path(times, path, period))


class Arm(abc.ABC):
    """A six-joint MEIOSIS arm with its parallel gripper.

    Angles are radians and lengths metres, except the report's pose vector (4.4.2.a) and
    the gripper width, which are for people: millimetres and degrees.
    """

    @property
    @abc.abstractmethod
    def q(self) -> np.ndarray:
        """Measured joint angles [rad], shape (6,)."""

    @abc.abstractmethod
    def move_joints(self, q: ArrayLike, duration: float | None = None) -> None:
        """Move to joint angles ``q`` [rad], shape (6,), in ``duration`` seconds (None: as fast
        as the servos' speed limits allow). Raises ``JointLimitError`` before anything moves if
        a joint is outside its limits."""

    @abc.abstractmethod
    def move_to(self, pose_vector: ArrayLike, duration: float | None = None) -> None:
        """Move the tool to the report's pose vector ``[x, y, z, roll, pitch, yaw]``
        (mm and degrees, base frame), through the IK solution nearest the present ``q``."""

    @abc.abstractmethod
    def grip(self, width_mm: float) -> None:
        """Open or close the parallel gripper to a finger gap of ``width_mm`` millimetres."""

    @abc.abstractmethod
    def home(self) -> None:
        """Move to the model's ``home`` keyframe."""

    @abc.abstractmethod
    def close(self) -> None:
        """Leave the arm safe (torque off on the real arm) and release its resources."""

    def path_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """The joint limits [rad] (6, 2) and speed limits [rad/s] (6,) that ``follow`` checks
        a path against. Default: the kit's model and its servos' no-load speed."""
        from .model import default_model

        model = default_model()
        return model.limits, model.joint_speed_limit

    def follow(self, t: ArrayLike, q: ArrayLike) -> Tracking | None:
        """Track the timed joint path ``t`` [s] (n,), ``q`` [rad] (n, 6): every sample checked
        against the limits and the servos' speed before anything moves (``check_path``).

        The arm first moves to ``q[0]`` (as fast as allowed), then along the path. This
        default moves sample to sample with ``move_joints``, each move taking its interval
        times ``motion_profile.PEAK`` (a ``move_joints`` quintic peaks at 15/8 of its mean
        speed, so no joint outruns its limit): correct on any ``Arm``, but slow, and it stops at
        every sample.
        ``SimArm`` and ``RealArm`` override it and stream the path at its own times.

        Returns:
            None here; ``SimArm`` and ``RealArm`` return the ``Tracking`` of the tool's error.
        """
        times, path = check_path(t, q, *self.path_bounds())
        self.move_joints(path[0])
        for k in range(1, len(times)):
            self.move_joints(path[k], PEAK * float(times[k] - times[k - 1]))
        return None

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()
