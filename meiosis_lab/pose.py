"""The report's six-element pose vector (4.4.2.a): ``[x, y, z, roll, pitch, yaw]``.

Position of the tool point in the base frame in millimetres, orientation as fixed-axis
roll-pitch-yaw in degrees, ``R = Rz(yaw) Ry(pitch) Rx(roll)``. This is the one boundary where
the kit converts to the units people type; everything behind it is metres and radians.

``pose_to_vector`` gives a ``PoseVector``: a plain numpy array in every calculation, whose printed
form also says where the gripper points (``describe_pose``), because three angles alone do not.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .checks import as_array
from .kinematic_inputs import check_pose
from .orientation import orientation_words
from .rotations import matrix_to_rpy, rpy_to_matrix

__all__ = ["pose_to_vector", "vector_to_pose", "describe_pose", "PoseVector"]


class PoseVector(np.ndarray):
    """Pose vectors (..., 6) [mm, deg] that print where the gripper points.

    Indexing and numpy's functions work as on any array; the result of arithmetic (``v + 1``,
    ``np.round(v)``) is a plain ``numpy.ndarray``, since it need not be a pose any more.
    ``print(v)`` shows 0.1 mm and 0.1 deg; ``repr(v)`` every digit.
    """

    def __array_wrap__(self, array, context=None, return_scalar=False):
        array = np.asarray(array).view(np.ndarray)
        return array[()] if return_scalar else array

    def _words(self) -> str:
        return describe_pose(self.view(np.ndarray)) if self.shape == (6,) else ""

    def __repr__(self) -> str:
        plain = repr(self.view(np.ndarray))
        return f"{plain}  # {self._words()}" if self.shape == (6,) else plain

    def __str__(self) -> str:
        with np.printoptions(precision=1, suppress=True):  # 0.1 mm and 0.1 deg, for people
            plain = str(self.view(np.ndarray) + 0.0)  # + 0.0: no "-0."
        return f"{plain} ({self._words()})" if self.shape == (6,) else plain


def describe_pose(v: ArrayLike) -> str:
    """Where a pose vector ``[x, y, z (mm), roll, pitch, yaw (deg)]`` puts the tool, in words.

    For example ``describe_pose([0, 300, 100, -90, 0, 0])`` is ``"tool point at (0, 300, 100) mm,
    pointing straight down at the table, jaws along x"``.
    """
    v = as_array("the pose vector", v, (6,), "[x, y, z (mm), roll, pitch, yaw (deg)]")
    _p, R = vector_to_pose(v)
    x, y, z = (f"{c:.0f}" if abs(c) >= 0.5 else "0" for c in v[:3])
    return f"tool point at ({x}, {y}, {z}) mm, {orientation_words(R, at=v[:3])}"


def pose_to_vector(p: ArrayLike, R: ArrayLike) -> PoseVector:
    """Tool point ``p`` (..., 3) [m] and rotation ``R`` (..., 3, 3) to pose vectors (..., 6)
    ``[x, y, z] mm, [roll, pitch, yaw] deg``. At gimbal lock (pitch = +-90 deg) roll is 0.

    The result prints where the gripper points (``describe_pose``) and computes as an array.
    """
    p, R = check_pose(p, R)  # broadcast to one leading shape
    v = np.concatenate([p * 1e3, np.degrees(matrix_to_rpy(R))], axis=-1)
    return v.view(PoseVector)


def vector_to_pose(v: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Pose vectors (..., 6) ``[x, y, z] mm, [roll, pitch, yaw] deg`` to ``(p [m], R)``."""
    v = as_array(
        "the pose vector", v, (..., 6), "six elements [x, y, z (mm), roll, pitch, yaw (deg)] (report 4.4.2.a)"
    )
    roll, pitch, yaw = np.radians(np.moveaxis(v[..., 3:], -1, 0))
    return v[..., :3] * 1e-3, rpy_to_matrix(roll, pitch, yaw)
