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
from .core import Failure, as_array, check, fmt, judge_number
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


def _scalar(name, q, output, expected, tol, unit, what, extra=""):
    """Judge one number at ``q`` [rad] within ``tol * max(1, |expected|)`` (in ``unit``)."""
    judge_number(
        output,
        expected,
        f"{name} at {where_q(q)}{extra}",
        f"wrong {what} at {where_q(q)}{extra}",
        rel=tol,
        atol=tol,
        unit=f" {unit}",
        digits=8,
    )


@check(3, configurations)
def check_potential_energy(args, output):
    (q,) = args
    _scalar(
        "potential_energy", q, output, float(dynamics_for().potential(q)), ENERGY_TOL, "J", "potential energy"
    )


def _judge_torques(name, q, output, expected, extra=""):
    tau = as_array(output, (6,), f"{name} at {where_q(q)}{extra}")
    wrong = np.flatnonzero(np.abs(tau - expected) > TORQUE_TOL)
    if len(wrong):
        j = wrong[0]
        raise Failure(
            f"wrong torque at joint {j + 1} at {where_q(q)}{extra}: got {fmt(tau)}, "
            f"expected {fmt(expected)} (N m)"
        )


@check(2, configurations)
def check_gravity_torque(args, output):
    (q,) = args
    _judge_torques("gravity_torque", q, output, dynamics_for().G(q))


@check(2, configurations)
def check_wrist_inertia(args, output):
    (q,) = args
    _scalar(
        "wrist_inertia",
        q,
        output,
        float(dynamics_for().H(q)[4, 4]),
        INERTIA_TOL,
        "kg m^2",
        "H[4, 4] (joint 5)",
    )


def _states(rng, n=6):
    """(q, qd): configurations inside the limits [rad] and joint rates [rad/s]."""
    return [(q, rng.normal(0.0, 1.5, 6)) for q in random_q(rng, n)]


@check(1, _states)
def check_kinetic_energy(args, output):
    q, qd = args
    _scalar(
        "kinetic_energy",
        q,
        output,
        float(dynamics_for().kinetic(q, qd)),
        ENERGY_TOL,
        "J",
        "kinetic energy",
        extra=f", qd = {fmt(qd)} rad/s",
    )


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


@check(2, _payloads)
def check_holding_torque(args, output):
    q, mass = args
    _judge_torques(
        "holding_torque",
        q,
        output,
        holding_reference(q, mass),
        f" with {mass * 1000:.1f} g at the tool point",
    )
