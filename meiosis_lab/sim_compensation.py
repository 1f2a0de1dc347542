"""The torques ``SimArm``'s compensation aims for, from the simulated model's own dynamics.

``SimArm(model=...)`` compensates with the model it simulates, not the kit's default one:
``G(q)`` with the held payload (``arm.holding_torque``) for the gravity offsets, the whole
inverse dynamics of report 5.5, eq. 1 for ``"feedforward"``, and the servos' natural
frequencies that set a move's shortest duration (``sim_arrival.PERIODS``).

``SimCompensation`` is a mixin of private methods; ``SimArm`` (``sim.py``) supplies the state
they use, declared on the class: ``arm`` (its ``ArmModel``), ``mj_model`` (its ``MjModel``),
``kp`` and ``payload``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .arm import holding_torque

if TYPE_CHECKING:
    import mujoco

    from .model import ArmModel

__all__ = ["SimCompensation"]


class SimCompensation:
    """``SimArm``'s ``_gravity``, ``_inverse`` and ``_natural_frequencies`` (module doc)."""

    arm: ArmModel  # the simulated model
    mj_model: mujoco.MjModel  # its compiled MuJoCo model
    kp: np.ndarray  # [N m/rad] (6,) each joint servo's stiffness
    payload: float  # [kg] held at the tool point

    def _gravity(self, q: ArrayLike) -> np.ndarray:
        """G(q) [N m] of this simulation's own model, with the held payload."""
        return holding_torque(q, self.arm, self.payload)

    def _natural_frequencies(self) -> np.ndarray:
        """Each joint servo's undamped natural frequency [rad/s] (6,) at home, ``sqrt(kp / H_jj)``
        with the arm's inertia about the joint (the slowest it gets there)."""
        from .dynamics import dynamics_for

        inertia = np.diag(dynamics_for(self.arm).H(self.arm.home))
        return np.sqrt(self.kp / inertia)

    def _inverse(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        """Eq. 1's torques [N m] (n, 6) of this simulation's own model (its masses, armature,
        damping and friction), with the payload's weight."""
        from .dynamics import dynamics_for

        dyn, dofs = dynamics_for(self.arm), self.arm.dof_ids
        payload = self._gravity(q) - dyn.G(q) if self.payload else 0.0
        return (
            dyn.inverse(q, qd, qdd, friction=False)
            + payload
            + self.mj_model.dof_damping[dofs] * qd
            + self.mj_model.dof_frictionloss[dofs] * np.sign(qd)
        )
