"""Jogging: one small step of a joint, or of the tool along or about an axis (issue 14, item 4).

A joint jog adds ``step`` [rad] to one joint. A Cartesian jog moves the tool point by ``step``
[m] along an axis, or turns the tool by ``step`` [rad] about an axis through the tool point, in
the **base** frame (x, y, z of the table) or in the **tool** frame (x the jaws' axis, y the
approach axis), then solves the IK for the solution nearest the present joints, the same IK
``move_to`` uses (``ik_nearest``, report 5.4):

    base frame:  p' = p + step e,      R' = Rot(e, step) R
    tool frame:  p' = p + step R e,    R' = R Rot(e, step)
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError, JointLimitError
from ..kinematics import fk, ik_nearest
from ..rotations import rotx, roty, rotz

__all__ = ["AXES", "FRAMES", "jog_cartesian", "jog_joint"]

AXES = ("x", "y", "z", "rx", "ry", "rz")  # translations, then rotations about x, y, z
FRAMES = ("base", "tool")
_ROT = {"rx": rotx, "ry": roty, "rz": rotz}
_UNIT = {"x": 0, "y": 1, "z": 2}


def jog_joint(q, joint: int, step: float, limits) -> np.ndarray:
    """``q`` [rad] (6,) with joint ``joint`` (0..5) turned by ``step`` [rad].

    Raises:
        JointLimitError: the step would leave the joint's limits ``limits`` [rad] (6, 2).
    """
    if joint not in range(6):
        raise InputError(f"joint must be 0..5 (q1..q6), got {joint!r}.")
    out = np.array(q, dtype=float)
    out[joint] += float(step)
    lo, hi = np.asarray(limits, dtype=float)[joint]
    if not lo - 1e-9 <= out[joint] <= hi + 1e-9:
        raise JointLimitError(
            f"q{joint + 1} would go to {np.degrees(out[joint]):.1f}°, outside its limits "
            f"[{np.degrees(lo):.1f}, {np.degrees(hi):.1f}]° (report 4.3.6.a); jog the other way."
        )
    return out


def jog_cartesian(q, axis: str, step: float, frame: str = "base", model=None) -> np.ndarray:
    """The joints [rad] (6,) that move the tool one step from where ``q`` [rad] puts it.

    Args:
        q: present joint angles [rad], shape (6,).
        axis: ``"x"``, ``"y"``, ``"z"`` (move by ``step`` [m]) or ``"rx"``, ``"ry"``, ``"rz"``
            (turn by ``step`` [rad] about that axis through the tool point).
        frame: ``"base"`` or ``"tool"``: whose axes.

    Raises:
        UnreachableError, JointLimitError: the stepped pose cannot be reached (``ik_nearest``).
    """
    if axis not in AXES:
        raise InputError(f"axis must be one of {', '.join(AXES)}; got {axis!r}.")
    if frame not in FRAMES:
        raise InputError(f"frame must be 'base' or 'tool'; got {frame!r}.")
    step = float(step)
    if not np.isfinite(step):
        raise InputError(f"step must be a finite number (m or rad), got {step!r}.")
    p, R = fk(np.asarray(q, dtype=float), model=model)
    if axis in _UNIT:
        e = np.eye(3)[_UNIT[axis]]
        p = p + step * (e if frame == "base" else R @ e)
    else:
        turn = np.asarray(_ROT[axis](step), dtype=float)
        R = turn @ R if frame == "base" else R @ turn
    return ik_nearest(p, R, q, model=model)
