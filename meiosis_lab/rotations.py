"""Rotation matrices, roll-pitch-yaw angles and the eigen angle.

The same ``rotx``, ``roty`` and ``rotz`` serve the symbolic derivation and the numeric core:
given a sympy expression they return a ``sympy.Matrix``, given floats or arrays they return a
numpy array of shape ``(..., 3, 3)`` that broadcasts over the angles' shape.

The report (5.2) prints ``roty`` with the matrix of ``rotx`` and garbles ``rotz``; these are the
right-handed elementary rotations, each proven orthonormal with determinant +1 in the tests.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, TypeAlias

import numpy as np
from numpy.typing import ArrayLike

from .checks import as_array, as_number
from .errors import InputError

if TYPE_CHECKING:
    import sympy

# an angle [rad]: a number, an array of them, or a sympy expression (the derivations)
Angle: TypeAlias = "ArrayLike | sympy.Expr"
# a rotation: a numpy array (..., 3, 3), or a sympy.Matrix for symbolic angles
Rotation: TypeAlias = "np.ndarray | sympy.Matrix"

__all__ = [
    "rotx",
    "roty",
    "rotz",
    "rpy_to_matrix",
    "matrix_to_rpy",
    "eigen_angle",
    "axis_angle",
    "check_rotation",
    "rotation_cs",
]


def _is_symbolic(angle) -> bool:
    return hasattr(angle, "free_symbols")


def _elementary(angle, axis: int):
    """R about coordinate ``axis`` (0 = x, 1 = y, 2 = z) by ``angle`` [rad]."""
    if _is_symbolic(angle):
        import sympy

        return rotation_cs(axis, sympy.cos(angle), sympy.sin(angle))
    angle = as_array("the angle", angle, None, "angles [rad]")
    return rotation_cs(axis, np.cos(angle), np.sin(angle))


def rotation_cs(axis: int, c, s):
    """The elementary rotation about ``axis`` (0 = x, 1 = y, 2 = z) from its cosine ``c`` and sine ``s``.

    The one place the three elementary matrices are written: sympy entries give a
    ``sympy.Matrix`` (the derivations pass shared symbols ``c1``, ``s1``), numbers or arrays give
    a numpy array of shape ``(..., 3, 3)``.
    """
    if _is_symbolic(c) or _is_symbolic(s):
        import sympy

        return sympy.Matrix(_entries(c, s, 1, 0, axis))
    c, s = np.asarray(c, dtype=float), np.asarray(s, dtype=float)
    c, s = np.broadcast_arrays(c, s)
    one, zero = np.ones_like(c), np.zeros_like(c)
    rows = _entries(c, s, one, zero, axis)
    return np.stack([np.stack(row, axis=-1) for row in rows], axis=-2)


def _entries(c, s, one, zero, axis):
    if axis == 0:
        return [[one, zero, zero], [zero, c, -s], [zero, s, c]]
    if axis == 1:
        return [[c, zero, s], [zero, one, zero], [-s, zero, c]]
    return [[c, -s, zero], [s, c, zero], [zero, zero, one]]


def rotx(angle: Angle) -> Rotation:
    """Rotation about x by ``angle`` [rad]: ``[[1,0,0],[0,c,-s],[0,s,c]]``."""
    return _elementary(angle, 0)


def roty(angle: Angle) -> Rotation:
    """Rotation about y by ``angle`` [rad]: ``[[c,0,s],[0,1,0],[-s,0,c]]``."""
    return _elementary(angle, 1)


def rotz(angle: Angle) -> Rotation:
    """Rotation about z by ``angle`` [rad]: ``[[c,-s,0],[s,c,0],[0,0,1]]``."""
    return _elementary(angle, 2)


def rpy_to_matrix(roll: Angle, pitch: Angle, yaw: Angle) -> Rotation:
    """Fixed-axis roll-pitch-yaw [rad] to ``R = Rz(yaw) @ Ry(pitch) @ Rx(roll)`` (report 4.4.2.a)."""
    if any(_is_symbolic(a) for a in (roll, pitch, yaw)):
        return rotz(yaw) * roty(pitch) * rotx(roll)
    roll, pitch, yaw = (
        as_array(name, a, None, "angles [rad]")
        for name, a in (("roll", roll), ("pitch", pitch), ("yaw", yaw))
    )
    try:
        shape = np.broadcast_shapes(roll.shape, pitch.shape, yaw.shape)
    except ValueError:
        raise InputError(
            f"roll, pitch and yaw must have shapes that broadcast together; got "
            f"{roll.shape}, {pitch.shape} and {yaw.shape}."
        ) from None
    roll, pitch, yaw = (np.broadcast_to(a, shape) for a in (roll, pitch, yaw))
    return rotz(yaw) @ roty(pitch) @ rotx(roll)


def matrix_to_rpy(R: ArrayLike, gimbal_tol: float = 1e-9) -> np.ndarray:
    """Roll, pitch, yaw [rad] of rotation matrices ``R`` (..., 3, 3), shape (..., 3).

    ``R = Rz(yaw) Ry(pitch) Rx(roll)`` gives ``R[2,0] = -sin(pitch)``. Pitch lies in
    [-pi/2, pi/2]. At gimbal lock (``|cos(pitch)| < gimbal_tol``) roll and yaw turn about the
    same axis; the convention then sets roll = 0 and puts the whole turn into yaw.
    """
    R = check_rotation(R)
    gimbal_tol = as_number("gimbal_tol", gimbal_tol, "a tolerance on cos(pitch)", 0.0, 1e-3)
    sp = np.clip(-R[..., 2, 0], -1.0, 1.0)
    cp = np.hypot(R[..., 0, 0], R[..., 1, 0])
    pitch = np.arctan2(sp, cp)
    locked = cp < gimbal_tol
    roll = np.where(locked, 0.0, np.arctan2(R[..., 2, 1], R[..., 2, 2]))
    # At lock, R[0,1] = sp sr cy - sy cr -> with roll = 0: -sin(yaw); R[1,1] = cos(yaw).
    yaw = np.where(locked, np.arctan2(-R[..., 0, 1], R[..., 1, 1]), np.arctan2(R[..., 1, 0], R[..., 0, 0]))
    return np.stack([roll, pitch, yaw], axis=-1)


def axis_angle(R) -> tuple[np.ndarray, np.ndarray]:
    """Unit axis (..., 3) and angle (...) [rad] in [0, pi] of rotation matrices ``R``.

    The angle from the trace is ill-conditioned near 0 and pi; ``atan2(|v|, (tr - 1) / 2)``
    with ``v`` the skew part is accurate across the whole range. Near pi the axis is read
    from the symmetric part ``(R + R^T) / 2 = cos(a) I + (1 - cos(a)) u u^T``.
    """
    R = check_rotation(R)
    v = 0.5 * np.stack(
        [R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1]], axis=-1
    )
    sin_a = np.linalg.norm(v, axis=-1)
    cos_a = 0.5 * (np.trace(R, axis1=-2, axis2=-1) - 1.0)
    angle = np.arctan2(sin_a, cos_a)
    with np.errstate(invalid="ignore", divide="ignore"):
        return _axis(R, v, sin_a, cos_a), angle


def _axis(R, v, sin_a, cos_a):
    axis = v / sin_a[..., None]
    # Near pi: (R + R^T) / 2 = cos(a) I + (1 - cos(a)) u u^T; take u u^T's largest column,
    # its sign fixed by v.
    S = (0.5 * (R + np.swapaxes(R, -1, -2)) - cos_a[..., None, None] * np.eye(3)) / (
        1.0 - cos_a[..., None, None]
    )
    k = np.argmax(np.diagonal(S, axis1=-2, axis2=-1), axis=-1)
    col = np.take_along_axis(S, k[..., None, None], axis=-1)[..., 0]
    col = col / np.linalg.norm(col, axis=-1, keepdims=True)
    sign = np.where(np.sum(col * v, axis=-1) < 0, -1.0, 1.0)
    near_pi = cos_a < -0.99
    axis = np.where(near_pi[..., None], col * sign[..., None], axis)
    return np.where((sin_a < 1e-15)[..., None] & ~near_pi[..., None], [1.0, 0.0, 0.0], axis)


def eigen_angle(R_a: ArrayLike, R_b: ArrayLike) -> np.ndarray:
    """Angle [rad] of the rotation that takes orientation ``R_a`` to ``R_b``, in [0, pi].

    The "eigen angle" of the report's accuracy requirements (4.3.3, 4.3.4): the angle of the
    axis-angle form of ``R_a^T R_b``. Shapes (..., 3, 3) broadcast.
    """
    R_a, R_b = check_rotation(R_a, "R_a"), check_rotation(R_b, "R_b")
    try:
        np.broadcast_shapes(R_a.shape, R_b.shape)
    except ValueError:
        raise InputError(
            f"R_a and R_b must have shapes that broadcast together; got {R_a.shape} and {R_b.shape}."
        ) from None
    return axis_angle(np.swapaxes(R_a, -1, -2) @ R_b)[1]


def check_rotation(R, name: str = "R", tol: float = 1e-6) -> np.ndarray:
    """Return ``R`` as a float array (..., 3, 3) or raise ``InputError`` if it is not a rotation.

    A rotation has orthonormal columns (``R^T R = I``) and ``det R = (c0 x c1) . c2 = +1``, both
    to ``tol``; finite entries only.
    """
    R = as_array(name, R, (..., 3, 3), "a rotation matrix")
    c = [R[..., :, k] for k in range(3)]
    error = np.zeros(R.shape[:-2])
    for i in range(3):
        for j in range(i, 3):
            dot = c[i][..., 0] * c[j][..., 0] + c[i][..., 1] * c[j][..., 1] + c[i][..., 2] * c[j][..., 2]
            error = np.maximum(error, np.abs(dot - (i == j)))
    det = np.sum(np.cross(c[0], c[1]) * c[2], axis=-1)
    if (error > tol).any() or (det < 0).any():
        raise InputError(
            f"{name} is not a rotation matrix: |R^T R - I| = {float(np.max(error)):.3g} "
            f"(allowed {tol:g}) and det R = {float(np.min(det)):.6g} (must be +1). Build it with "
            f"rpy_to_matrix or vector_to_pose."
        )
    return R
