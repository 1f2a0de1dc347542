"""Checks of the equations-of-motion assignment (lab 05, report 5.5): ``potential_energy``,
``gravity_torque``, ``wrist_inertia``, ``kinetic_energy``, ``holding_torque``.

The reference is the kit's generated dynamics, ``meiosis_lab.dynamics.dynamics_for(model)``:
``U(q)`` [J], ``G(q)`` [N m], ``H(q)`` [kg m^2] and ``T(q, qd)`` [J], with the model's masses,
centres of mass and inertias (the gripper composited with link 6). Joint angles are drawn inside
the joint limits [rad], joint rates around 1.5 rad/s.
"""

from __future__ import annotations

import numpy as np

from .. import kinematics
from ..dynamics import dynamics_for
from .core import check, fmt, judge_array, judge_number
from .kinematics import configurations, random_q, where_q

__all__ = [
    "check_potential_energy",
    "check_gravity_torque",
    "check_wrist_inertia",
    "check_kinetic_energy",
    "check_holding_torque",
    "holding_reference",
]

ENERGY_TOL = 1e-8  # [J]
TORQUE_TOL = 1e-6  # [N m]: room for a central difference of U with h ~ 1e-6 rad
INERTIA_TOL = 1e-9  # [kg m^2]


def _number(tol, unit, what):
    """A judge of one number within ``tol * max(1, |expected|)`` (in ``unit``) that calls it ``what``."""

    def judge(name, where, output, expected):
        judge_number(
            output,
            expected,
            f"{name} {where}",
            f"wrong {what} {where}",
            rel=tol,
            atol=tol,
            unit=f" {unit}",
            digits=8,
        )

    return judge


def _torques(name, where, output, expected):
    """Judge six joint torques [N m] within ``TORQUE_TOL``, naming the first wrong joint."""
    judge_array(
        output,
        expected,
        f"{name} {where}",
        lambda j: f"wrong torque at joint {j + 1} {where}",
        atol=TORQUE_TOL,
        unit="N m",
    )


def _dynamics_check(name, points, draw, reference, judge, more=lambda *rest: ""):
    """Register the check of ``name``: ``judge`` holds the output at ``args = (q, *rest)`` against
    ``reference(*args)``; the verdict says ``at q = ... deg`` and then ``more(*rest)``."""

    def check_dynamics(args, output):
        judge(name, f"at {where_q(args[0])}{more(*args[1:])}", output, reference(*args))

    return check(points, draw, name=name)(check_dynamics)


def _states(rng, n=6):
    """(q, qd): configurations inside the limits [rad] and joint rates [rad/s]."""
    return [(q, rng.normal(0.0, 1.5, 6)) for q in random_q(rng, n)]


def _payloads(rng, n=6):
    """(q, mass): configurations inside the limits [rad] and a payload at the tool point [kg]."""
    cases = [(np.zeros(6), 0.0), (np.zeros(6), 0.015)]
    return cases + [(q, float(m)) for q, m in zip(random_q(rng, n), rng.uniform(0.005, 0.2, n))]


def holding_reference(q, mass):
    """Static torque [N m] that holds the arm at ``q`` with ``mass`` [kg] at the tool point:
    ``G(q) + J_v(q)^T [0, 0, m g]`` (eq. 1 at rest, the payload's weight through the Jacobian)."""
    dyn = dynamics_for()
    weight = np.array([0.0, 0.0, mass * dyn.numbers["g"]])
    return dyn.G(q) + kinematics.jacobian(q)[:3].T @ weight


# The five checks, in the assignment's order: name, points, inputs, reference, judge (and what the
# verdict says of the inputs after q).
check_potential_energy = _dynamics_check(
    "potential_energy",
    3,
    configurations,
    lambda q: float(dynamics_for().potential(q)),
    _number(ENERGY_TOL, "J", "potential energy"),
)
check_gravity_torque = _dynamics_check(
    "gravity_torque", 2, configurations, lambda q: dynamics_for().G(q), _torques
)
check_wrist_inertia = _dynamics_check(
    "wrist_inertia",
    2,
    configurations,
    lambda q: float(dynamics_for().H(q)[4, 4]),
    _number(INERTIA_TOL, "kg m^2", "H[4, 4] (joint 5)"),
)
check_kinetic_energy = _dynamics_check(
    "kinetic_energy",
    1,
    _states,
    lambda q, qd: float(dynamics_for().kinetic(q, qd)),
    _number(ENERGY_TOL, "J", "kinetic energy"),
    lambda qd: f", qd = {fmt(qd)} rad/s",
)
check_holding_torque = _dynamics_check(
    "holding_torque",
    2,
    _payloads,
    holding_reference,
    _torques,
    lambda mass: f" with {mass * 1000:.1f} g at the tool point",
)
