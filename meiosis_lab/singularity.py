"""Where the arm loses a direction of motion, and how far it is from doing so.

The arm is singular (its Jacobian loses rank) in three ways, each read off the chain:

* shoulder: the wrist centre on the base axis (x_c = y_c = 0), so q1 does not move it;
* elbow: the arm straight or folded, sin q3 = 0, where the wrist centre is at the edge of reach;
* wrist: axes 4 and 6 aligned, sin q5 = 0 (q5 = 0 or +-180 deg).

Because the wrist is spherical, ``det J = det(J_arm) det(J_wrist)`` factors into these three
(proven numerically in the tests). Manipulability is Yoshikawa's ``sqrt(det(J J^T)) = |det J|``.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import ArrayLike

from .kinematics import check_q, kinematics_for
from .model import ArmModel

__all__ = ["Singularity", "singularities", "manipulability"]


@dataclasses.dataclass(frozen=True)
class Singularity:
    """Distances to the three singular sets; each is zero on its set.

    Attributes:
        shoulder: distance of the wrist centre from the base axis [m].
        elbow: |sin q3|, zero with the arm straight or folded.
        wrist: |sin q5|, zero with axes 4 and 6 aligned.
        manipulability: |det J| [m^3] (translation columns in metres).
    """

    shoulder: np.ndarray
    elbow: np.ndarray
    wrist: np.ndarray
    manipulability: np.ndarray

    def near(self, shoulder: float = 0.02, elbow: float = 0.05, wrist: float = 0.05) -> list:
        """Names of the singularities closer than the given thresholds (single configuration)."""
        found = [
            name
            for name, value, limit in (
                ("shoulder", self.shoulder, shoulder),
                ("elbow", self.elbow, elbow),
                ("wrist", self.wrist, wrist),
            )
            if np.any(value < limit)
        ]
        return found


def manipulability(q: ArrayLike, model: ArmModel | None = None) -> np.ndarray:
    """Yoshikawa's measure ``sqrt(det(J J^T)) = |det J|`` at ``q`` [rad], shape (...)."""
    return np.abs(np.linalg.det(kinematics_for(model).fk_jac(q)[2]))


def singularities(q: ArrayLike, model: ArmModel | None = None) -> Singularity:
    """How far configurations ``q`` (..., 6) [rad] are from each singular set."""
    q = check_q(q, angles=False)
    kin = kinematics_for(model)
    p, R, J = kin.fk_jac(q)
    centre = p - kin.lengths["l5"] * R[..., :, 1]
    return Singularity(
        shoulder=np.hypot(centre[..., 0], centre[..., 1]),
        elbow=np.abs(np.sin(q[..., 2])),
        wrist=np.abs(np.sin(q[..., 4])),
        manipulability=np.abs(np.linalg.det(J)),
    )
