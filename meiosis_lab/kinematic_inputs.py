"""The input checks of the kinematics: joint angles and tool poses (report 5.2-5.4).

``check_q`` and ``check_pose`` pass their arguments through the one input check
(``checks.as_array``, ``rotations.check_rotation``) and warn on unit slips (joint angles that
look like degrees); ``one_pose`` is the single-pose fast path of ``ik``, a few microseconds
when the pose is already a float array of the right shape.
"""

from __future__ import annotations

import math

import numpy as np

from .checks import LARGEST, as_array, warn_if_degrees
from .errors import InputError

__all__ = ["check_pose", "check_q"]

_TURNS = 4 * math.pi  # [rad] joint angles up to two turns need no degrees check


def check_q(
    q, name: str = "q", what: str = "joint angles [rad]", limits=None, angles: bool = True
) -> np.ndarray:
    """``q`` as a finite float array (..., 6) through the one input check (``checks.as_array``).

    Args:
        q: joint angles [rad] (or, with ``angles=False``, velocities, torques ...), (..., 6).
        name, what: the argument's name and what it is, for the error message.
        limits: joint limits (6, 2) [rad], for the degrees warning.
        angles: warn (``MeiosisWarning``) when the values look like degrees.
    """
    if type(q) is np.ndarray and q.dtype == float and q.shape == (6,):  # one configuration, fast
        bound = _TURNS if angles else LARGEST
        if all(-bound <= x <= bound for x in q.tolist()):  # NaN fails the comparison too
            if (
                not angles
                or limits is None
                or ((limits[:, 0] - 1e-9 <= q) & (q <= limits[:, 1] + 1e-9)).all()
            ):
                return q  # finite, and inside the limits: nothing to warn about
    q = as_array(name, q, (..., 6), what)
    if angles:
        warn_if_degrees(q, limits, name)
    return q


def one_pose(p, R, tol: float = 1e-6) -> list:
    """One pose as 12 floats ``p_x, p_y, p_z, r_11 ... r_33`` after the checks of
    ``check_pose``, in plain Python (a few microseconds, for the single-pose fast path)."""
    if not (
        type(p) is np.ndarray
        and type(R) is np.ndarray
        and p.dtype == R.dtype == float
        and p.shape == (3,)
        and R.shape == (3, 3)
    ):
        p, R = check_pose(p, R)
        if p.shape != (3,) or R.shape != (3, 3):
            raise InputError(
                f"ik takes one pose (p of shape (3,), R of shape (3, 3)); got p of "
                f"shape {p.shape} and R of shape {R.shape}: use ik_batch for many "
                f"poses."
            )
    flat = p.tolist() + R.ravel().tolist()
    if not all(-LARGEST <= x <= LARGEST for x in flat):  # NaN fails the comparison too
        check_pose(p, R)  # raises the detailed error
    _, _, _, a0, b0, c0, a1, b1, c1, a2, b2, c2 = flat  # rows of R; columns (a, b, c)
    if (
        abs(a0 * a0 + a1 * a1 + a2 * a2 - 1.0) > tol
        or abs(b0 * b0 + b1 * b1 + b2 * b2 - 1.0) > tol
        or abs(c0 * c0 + c1 * c1 + c2 * c2 - 1.0) > tol
        or abs(a0 * b0 + a1 * b1 + a2 * b2) > tol
        or abs(a0 * c0 + a1 * c1 + a2 * c2) > tol
        or abs(b0 * c0 + b1 * c1 + b2 * c2) > tol
        or (a1 * b2 - a2 * b1) * c0 + (a2 * b0 - a0 * b2) * c1 + (a0 * b1 - a1 * b0) * c2 < 0
    ):
        check_pose(p, R)  # raises the detailed error
    return flat


def check_pose(p, R) -> tuple[np.ndarray, np.ndarray]:
    """``p`` (..., 3) [m] and rotation ``R`` (..., 3, 3) as float arrays, or ``InputError``."""
    from .rotations import check_rotation

    p = as_array("the tool point p", p, (..., 3), "a point [m]")
    R = check_rotation(R, "R")
    if R.shape[:-2] != p.shape[:-1]:
        try:
            shape = np.broadcast_shapes(p.shape[:-1], R.shape[:-2])
        except ValueError:
            raise InputError(
                f"p (..., 3) and R (..., 3, 3) must have leading shapes that "
                f"broadcast together; got {p.shape} and {R.shape}."
            ) from None
        p, R = np.broadcast_to(p, shape + (3,)), np.broadcast_to(R, shape + (3, 3))
    return p, R
