"""Checks of the Jacobian assignment (lab 04, report 5.3): ``jacobian``, ``joint_rates``, ``manipulability``.

The Jacobian is geometric, at the tool point, rows ``[v; w]`` in the base frame: ``[v; w] = J(q) qd``
with v [m/s], w [rad/s], qd [rad/s].
"""

from __future__ import annotations

import numpy as np

from .. import kinematics as reference
from .core import Failure, as_array, check, fmt, judge_array
from .kinematics import configurations, random_q, where_q

__all__ = ["check_jacobian", "check_joint_rates", "check_manipulability"]

TOL = 1e-6  # [m/rad] and [rad/rad]


@check(4, configurations)
def check_jacobian(args, output):
    (q,) = args
    J = as_array(output, (6, 6), f"jacobian at {where_q(q)}")
    expected = reference.jacobian(q)
    wrong = np.argwhere(np.abs(J - expected) > TOL)
    if len(wrong):
        row, column = wrong[0]
        part = "v" if row < 3 else "w"
        raise Failure(
            f"wrong column {column + 1} (joint {column + 1}) at {where_q(q)}: "
            f"got {fmt(J[:, column])}, expected {fmt(expected[:, column])} "
            f"(first wrong entry in the {part} rows)"
        )


def _away_from_singularities(rng, n=6):
    """Configurations with |det J| clearly non-zero, and a random twist [m/s, rad/s]."""
    cases: list[tuple[np.ndarray, np.ndarray]] = []
    while len(cases) < n:
        q = random_q(rng, 1)[0]
        if abs(np.linalg.det(reference.jacobian(q))) > 1e-4:
            cases.append((q, rng.normal(0, [0.05, 0.05, 0.05, 0.3, 0.3, 0.3])))
    return cases


@check(2, _away_from_singularities)
def check_joint_rates(args, output):
    q, twist = args
    expected = np.linalg.solve(reference.jacobian(q), twist)
    where = f"at {where_q(q)} for [v; w] = {fmt(twist)}"
    judge_array(
        output,
        expected,
        f"joint_rates at {where_q(q)}",
        f"wrong joint rates {where}",
        atol=TOL,
        rel=1e-6,
        unit="rad/s",
    )


@check(2, configurations)
def check_manipulability(args, output):
    (q,) = args
    value = float(as_array(output, (), f"manipulability at {where_q(q)}"))
    expected = abs(float(np.linalg.det(reference.jacobian(q))))
    if abs(value - expected) > 1e-9 + 1e-6 * expected:
        raise Failure(f"wrong value at {where_q(q)}: got {value:.6g}, expected {expected:.6g} (m^3)")
