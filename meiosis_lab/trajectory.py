"""Joint and Cartesian trajectories the servos can follow (report 5.7).

Every trajectory is a time scaling ``s(tau)``, ``tau = t / T``, of a path (the scalings live in
``motion_profile``, the kit's one home of the quintic)::

    cubic    s = 3 tau^2 - 2 tau^3                  max s' = 1.5,   max |s''| = 6
    quintic  s = 10 tau^3 - 15 tau^4 + 6 tau^5      max s' = 1.875, max |s''| = 10 / sqrt(3)

(both start and end at rest; the quintic also with zero acceleration). A joint path is
``q = q0 + s (q1 - q0)``; a Cartesian path is a straight line ``p = p0 + s (p1 - p0)`` or a
circular arc about an axis, with the orientation slerped, ``R = R0 exp(s log(R0^T R1))``, and
turned into joint angles by IK, each sample's nearest solution to the one before (a change
of branch is an error, not a jump). The duration is the shortest that keeps every joint
within its servo's speed, ``v_max = no-load speed / reduction`` (AX-12A, through the belt),
and a given acceleration limit. Every sample is checked against the joint limits and the
speeds: a clear ``JointLimitError`` names the joint, the value and by how much it is over.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from numpy.typing import ArrayLike
from scipy.spatial.transform import Rotation

from .arm import check_path
from .checks import as_array, as_choice, as_instance, as_number, check_samples
from .errors import InputError, JointLimitError
from .keyword_options import keyword_options
from .kinematics import check_q, ik_nearest
from .model import ArmModel, default_model
from .motion_profile import SCALINGS
from .rotations import check_rotation

__all__ = ["Trajectory", "PathOptions", "servo_speed", "joint_trajectory", "line", "arc", "check_trajectory"]

_SCALINGS = SCALINGS  # s, s', s'' on tau in [0, 1]; peak s', peak |s''| (motion_profile)


@dataclasses.dataclass(frozen=True)
class Trajectory:
    """Samples of a joint trajectory, every ``dt``.

    Attributes:
        t: times [s], shape (n,), from 0. q: joint angles [rad], shape (n, 6).
        qd: joint speeds [rad/s], shape (n, 6). qdd: accelerations [rad/s^2], shape (n, 6).
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray

    @property
    def duration(self) -> float:
        """Length [s]."""
        return float(self.t[-1])


@dataclasses.dataclass(frozen=True)
class PathOptions:
    """How a trajectory is timed and sampled (``joint_trajectory``, ``line``, ``arc``).

    Attributes:
        duration: time [s] from start to end; None: the shortest that keeps every joint
            within ``vmax`` (``max|qd| <= vmax``).
        kind: the time scaling, "cubic" or "quintic" (``motion_profile``).
        vmax: joint speed limits [rad/s], one number or six (default the servos',
            ``servo_speed``).
        dt: sample time [s] (the simulator's step).
        model: the arm (default the kit's model).
    """

    duration: float | None = None
    kind: str = "quintic"
    vmax: ArrayLike | None = None
    dt: float = 0.002
    model: ArmModel | None = None

    def checked(self) -> tuple[ArmModel, np.ndarray, float | None, float]:
        """The model, ``vmax`` (6,) [rad/s], ``duration`` [s] and ``dt`` [s], each checked."""
        model = _model(self.model)
        dt = as_number("dt", self.dt, "a time step [s]", 0.0, 1.0, above=True)
        return model, _vmax(self.vmax, model), _duration(self.duration), dt


def servo_speed(model: ArmModel | None = None, fraction: float = 1.0) -> np.ndarray:
    """Fastest joint speeds [rad/s], shape (6,): ``fraction`` x no-load speed / reduction."""
    model = _model(model)
    fraction = as_number("fraction", fraction, "a fraction of the no-load speed", 0.0, 1.0, above=True)
    return fraction * model.joint_speed_limit


def _model(model):
    return (
        as_instance("model", model, ArmModel, "an ArmModel (ml.load_model())", allow_none=True)
        or default_model()
    )


def _vmax(vmax, model, name="vmax", what="joint speed limits [rad/s]"):
    """Joint limits (6,) of speed (None: the servos') or acceleration, each > 0."""
    if vmax is None:
        return servo_speed(model)
    v = as_array(name, vmax, None, what + ", one number or six")
    if v.shape not in ((), (1,), (6,)):
        raise InputError(f"{name} must be {what}, one number or six; got shape {v.shape}.")
    if not np.all(v > 0):
        raise InputError(f"{name} must be positive {what}; got {v.tolist()}.")
    return np.broadcast_to(v, (6,))


def _duration(duration):
    if duration is None:
        return None
    return as_number("duration", duration, "a duration [s]", 0.0, 1e4, above=True)


def _scaling(kind):
    return _SCALINGS[as_choice("the time scaling kind", kind, _SCALINGS)]


def _times(duration, dt):
    dt = as_number("dt", dt, "a time step [s]", 0.0, 1.0, above=True)
    check_samples(duration / dt, f"duration {duration:g} s at dt = {dt:g} s would", "take a larger dt")
    n = max(2, int(math.ceil(duration / dt)) + 1)
    return np.linspace(0.0, (n - 1) * dt, n), (n - 1) * dt


def check_trajectory(
    traj: Trajectory, vmax=None, model: ArmModel | None = None, rtol: float = 1e-6
) -> Trajectory:
    """Return ``traj`` if every sample is inside the joint limits and no faster than ``vmax``.

    Raises:
        JointLimitError: naming the joint, the value and by how much it is over.
    """
    traj = as_instance("traj", traj, Trajectory, "a Trajectory (from joint_trajectory, line or arc)")
    model = _model(model)
    vmax = _vmax(vmax, model)
    rtol = as_number("rtol", rtol, "a relative tolerance", 0.0, 1.0)
    check_path(traj.t, traj.q, model.limits, np.inf)  # the limits, with the kit's one message
    ratio = np.abs(traj.qd) / vmax
    if np.any(ratio > 1 + rtol):
        k, j = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
        raise JointLimitError(
            f"joint {j + 1} would move at {abs(traj.qd[k, j]):.3f} rad/s at t = {traj.t[k]:.3f} "
            f"s, {abs(traj.qd[k, j]) - vmax[j]:.3f} rad/s ({100 * (ratio[k, j] - 1):.1f} %) "
            f"faster than its servo allows ({vmax[j]:.3f} rad/s); take at least "
            f"{traj.duration * ratio.max():.3f} s."
        )
    return traj


@keyword_options(PathOptions, "path")
def joint_trajectory(q0, q1, amax=None, *, path: PathOptions) -> Trajectory:
    """A cubic or quintic from ``q0`` to ``q1`` [rad] (6,), at rest at both ends.

    Args:
        q0, q1: the two ends [rad], (6,) each.
        amax: joint acceleration limits [rad/s^2] (default none): with ``duration=None`` the
            shortest duration keeps ``max|qdd| <= amax`` too,
            ``T = max_j(max(s'_max |dq_j| / vmax_j, sqrt(s''_max |dq_j| / amax_j)))``.

    Raises:
        JointLimitError: an end outside the limits, or a duration too short for vmax or amax.
    """
    model, vmax, duration, dt = path.checked()
    s, sd, sdd, peak_v, peak_a = _scaling(path.kind)
    q0 = check_q(q0, "q0", limits=model.limits).reshape(-1)
    q1 = check_q(q1, "q1", limits=model.limits).reshape(-1)
    if q0.shape != (6,) or q1.shape != (6,):
        raise InputError(
            f"q0 and q1 must be one configuration each, shape (6,); got "
            f"{q0.size // 6} and {q1.size // 6} configurations."
        )
    delta = q1 - q0
    need = peak_v * np.abs(delta) / vmax
    if amax is not None:
        amax = _vmax(amax, model, "amax", "joint acceleration limits [rad/s^2]")
        need = np.maximum(need, np.sqrt(peak_a * np.abs(delta) / amax))
    if duration is None:
        duration = max(float(need.max()), dt)
    elif amax is not None and duration < float(need.max()) * (1 - 1e-9):
        j = int(np.argmax(need))
        raise JointLimitError(
            f"joint {j + 1} needs {need[j]:.3f} s for its speed and "
            f"acceleration limits; {duration:.3f} s is "
            f"{need[j] - duration:.3f} s too short."
        )
    t, T = _times(duration, dt)
    u = t / T
    traj = Trajectory(
        t, q0 + np.outer(s(u), delta), np.outer(sd(u), delta) / T, np.outer(sdd(u), delta) / T**2
    )
    return check_trajectory(traj, vmax, model)


def _slerp(R0, R1):
    w = Rotation.from_matrix(R0.T @ R1).as_rotvec()
    return lambda s: R0 @ Rotation.from_rotvec(np.outer(s, w)).as_matrix()


def _cartesian(point, R0, R1, q_ref, path: PathOptions) -> Trajectory:
    """The tool path ``point(s)`` [m] (s in [0, 1]) with the orientation slerped, by IK."""
    model, vmax, duration, dt = path.checked()
    s_of, _sd_of, _sdd_of, _, _ = _scaling(path.kind)
    R0, R1 = check_rotation(R0, "R0"), check_rotation(R1, "R1")
    if R0.shape != (3, 3) or R1.shape != (3, 3):
        raise InputError(
            f"R0 and R1 must be one rotation matrix each, shape (3, 3); got {R0.shape} and {R1.shape}."
        )
    q_ref = check_q(q_ref, "q_ref", limits=model.limits)
    if q_ref.shape != (6,):
        raise InputError(f"q_ref must be one configuration, shape (6,); got {q_ref.shape}.")
    orient = _slerp(R0, R1)

    def solve(s):
        q, out = q_ref, []
        for p, R in zip(point(s), orient(s)):
            q_new = ik_nearest(p, R, q, model=model)
            out.append(q_new)
            q = q_new
        return np.array(out)

    if duration is None:  # shortest T: max over the path of |dq/ds| s'(tau(s)) / vmax
        u = np.linspace(0, 1, 201)
        q = solve(s_of(u))
        dq_du = np.gradient(q, u, axis=0)
        duration = max(float(np.max(np.abs(dq_du) / vmax)) * 1.02, dt)
    t, T = _times(duration, dt)
    u = t / T
    q = solve(s_of(u))
    jumps = np.abs(np.diff(q, axis=0)).max(axis=1)
    allowed = 3 * vmax.max() * (t[1] - t[0]) + 1e-3
    if np.any(jumps > allowed):
        k = int(np.argmax(jumps))
        j = int(np.argmax(np.abs(q[k + 1] - q[k])))
        raise JointLimitError(
            f"the path changes IK branch at t = {t[k + 1]:.3f} s: joint {j + 1} would jump "
            f"{math.degrees(abs(q[k + 1, j] - q[k, j])):.1f} deg in one step (at most "
            f"{math.degrees(allowed):.2f} deg); the path passes a singularity or a limit."
        )
    qd = np.gradient(q, t, axis=0)
    return check_trajectory(Trajectory(t, q, qd, np.gradient(qd, t, axis=0)), vmax, model)


@keyword_options(PathOptions, "path")
def line(p0, R0, p1, R1, q_ref, *, path: PathOptions) -> Trajectory:
    """A straight line of the tool point from ``p0`` to ``p1`` [m], orientation slerped
    ``R0 -> R1``, solved by IK from ``q_ref`` [rad] (6,) (the nearest branch, kept).

    Raises:
        UnreachableError, JointLimitError: a pose on the way, a branch change, the limits,
            or a ``duration`` [s] too short for the servos' speed.
    """
    p0 = as_array("p0", p0, (3,), "a tool point [m]")
    p1 = as_array("p1", p1, (3,), "a tool point [m]")
    return _cartesian(lambda s: p0 + np.outer(s, p1 - p0), R0, R1, q_ref, path)


@keyword_options(PathOptions, "path")
def arc(center, axis, p0, angle: float, R0, R1, q_ref, *, path: PathOptions) -> Trajectory:
    """A circular arc of the tool point: ``p0`` [m] turned by ``s angle`` [rad] about the
    line through ``center`` [m] along ``axis``; orientation slerped ``R0 -> R1``.

    ``p(s) = c + Rot(axis, s angle) (p0 - c)``. Other arguments as ``line``.
    """
    c = as_array("center", center, (3,), "a point on the arc's axis [m]")
    p0 = as_array("p0", p0, (3,), "a tool point [m]")
    axis = as_array("axis", axis, (3,), "the arc's axis direction")
    angle = as_number("angle", angle, "the arc's angle [rad]", -4 * math.pi, 4 * math.pi)
    if not np.linalg.norm(axis) > 1e-12:
        raise InputError(f"axis must be a non-zero direction; got {axis.tolist()}.")
    axis = axis / np.linalg.norm(axis)
    turn = Rotation.from_rotvec
    return _cartesian(lambda s: c + turn(np.outer(s * angle, axis)).apply(p0 - c), R0, R1, q_ref, path)
