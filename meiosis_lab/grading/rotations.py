"""Checks of the rotations assignment (lab 01): ``rotx``, ``roty``, ``rotz``, roll-pitch-yaw, eigen angle.

Every angle is in radians. A matrix is judged first as a rotation (R^T R = I, det R = +1), then
against the kit's reference ``meiosis_lab.rotations``.
"""

from __future__ import annotations

import numpy as np

from .. import rotations as reference
from .core import Failure, as_array, check, fmt

__all__ = [
    "check_rotx",
    "check_roty",
    "check_rotz",
    "check_rpy_to_matrix",
    "check_matrix_to_rpy",
    "check_eigen_angle",
    "judge_rotation",
]

TOL = 1e-6  # entries of a rotation matrix, and angles [rad]


def judge_rotation(name: str, where: str, got, expected) -> None:
    """``Failure`` unless ``got`` is a rotation equal to ``expected`` (3, 3)."""
    R = as_array(got, (3, 3), f"{name} at {where}")
    det = float(np.linalg.det(R))
    if not np.allclose(R.T @ R, np.eye(3), atol=1e-5) or abs(det - 1) > 1e-5:
        raise Failure(f"not a rotation at {where} (R^T R != I or det = {det:.4f}, should be +1)")
    if not np.allclose(R, expected, atol=TOL):
        raise Failure(f"wrong matrix at {where}: got {fmt(R)}, expected {fmt(expected)}")


def _angles(rng, n=6):
    """Special angles first (0, 90 deg), then random ones in [-pi, pi] [rad]."""
    return [(0.0,), (np.pi / 2,)] + [(a,) for a in rng.uniform(-np.pi, np.pi, n)]


def _elementary(name):
    function = getattr(reference, name)

    def judge(args, output):
        judge_rotation(name, f"angle = {args[0]:.4f} rad", output, function(args[0]))

    return check(1, _angles, name=name)(judge)


check_rotx = _elementary("rotx")
check_roty = _elementary("roty")
check_rotz = _elementary("rotz")


def _rpy(rng, n=6):
    """Roll, yaw in [-pi, pi], pitch in [-80, 80] deg (away from gimbal lock) [rad]."""
    angles = rng.uniform([-np.pi, -1.4, -np.pi], [np.pi, 1.4, np.pi], size=(n, 3))
    return [tuple(float(a) for a in row) for row in angles]


@check(2, _rpy)
def check_rpy_to_matrix(args, output):
    where = "(roll, pitch, yaw) = " + fmt(args) + " rad"
    judge_rotation("rpy_to_matrix", where, output, reference.rpy_to_matrix(*args))


def _matrices(rng, n=6):
    return [(reference.rpy_to_matrix(*angles),) for angles in _rpy(rng, n)]


@check(2, _matrices)
def check_matrix_to_rpy(args, output):
    (R,) = args
    where = "R = rpy_to_matrix" + fmt(reference.matrix_to_rpy(R))
    angles = as_array(output, (3,), f"matrix_to_rpy at {where}")
    back = reference.rpy_to_matrix(*angles)
    if not np.allclose(back, R, atol=TOL):
        raise Failure(
            f"wrong angles at {where}: got {fmt(angles)} rad, which is a different "
            f"orientation (eigen angle {np.degrees(reference.eigen_angle(back, R)):.2f} deg)"
        )


def _pairs(rng, n=6):
    """Pairs of orientations: equal, half a turn apart, then random ones."""
    R = reference.rpy_to_matrix(*rng.uniform(-np.pi, np.pi, 3))
    pairs = [(R, R.copy()), (R, R @ reference.rotx(np.pi))]
    for _ in range(n):
        a, b = (reference.rpy_to_matrix(*rng.uniform(-np.pi, np.pi, 3)) for _ in range(2))
        pairs.append((a, b))
    return pairs


@check(2, _pairs)
def check_eigen_angle(args, output):
    expected = float(reference.eigen_angle(*args))
    angle = float(as_array(output, (), "eigen_angle"))
    if abs(angle - expected) > TOL:
        raise Failure(
            f"wrong angle between R_a = {fmt(args[0])} and R_b = {fmt(args[1])}: "
            f"got {angle:.6f} rad, expected {expected:.6f} rad"
        )
