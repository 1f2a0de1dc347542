"""Checks of the forward- and inverse-kinematics assignments (labs 02 and 03, report 5.2 and 5.4).

Joint angles are drawn uniformly inside the joint limits (report 4.3.6.a) [rad]; positions are
metres in the functions and millimetres in the verdicts, as people read them.
"""

from __future__ import annotations

import numpy as np

from .. import kinematics as reference
from ..model import default_model
from ..rotations import eigen_angle
from .core import Failure, as_array, check, fmt, judge_points
from .rotations import judge_rotation

__all__ = [
    "check_tool_orientation",
    "check_wrist_centre",
    "check_fk",
    "check_wrist_centre_of",
    "check_ik",
    "check_ik_nearest",
    "random_q",
    "configurations",
    "where_q",
]

POSITION_TOL = 1e-6  # [m]
ANGLE_TOL = 1e-6  # [rad]


def random_q(rng, n: int) -> np.ndarray:
    """``n`` configurations (n, 6) [rad] uniformly inside the joint limits."""
    limits = default_model().limits
    return rng.uniform(limits[:, 0], limits[:, 1], size=(n, 6))


def configurations(rng, n=6):
    """The zero pose, then ``n`` random configurations inside the limits, as argument tuples [rad]."""
    return [(np.zeros(6),)] + [(q,) for q in random_q(rng, n)]


def where_q(q) -> str:
    """``q`` for a verdict, in degrees."""
    return f"q = {fmt(q, 180 / np.pi)} deg"


@check(2, configurations)
def check_tool_orientation(args, output):
    (q,) = args
    judge_rotation("tool_orientation", where_q(q), output, reference.fk(q)[1])


@check(2, configurations)
def check_wrist_centre(args, output):
    (q,) = args
    expected = reference.fk_frames(q)[0][4]
    judge_points(
        output, expected, f"wrist_centre at {where_q(q)}", f"wrong point at {where_q(q)}", POSITION_TOL
    )


@check(3, configurations)
def check_fk(args, output):
    (q,) = args
    if not isinstance(output, (tuple, list)) or len(output) != 2:
        raise Failure("fk should return two things, (p, R)")
    p, R = reference.fk(q)
    judge_points(
        output[0], p, f"fk: tool point at {where_q(q)}", f"wrong point at {where_q(q)}", POSITION_TOL
    )
    judge_rotation("fk: R", where_q(q), output[1], R)


def _poses(rng, n=6):
    """Target poses (p [m], R) made by the reference FK from random configurations."""
    return [reference.fk(q) for q in random_q(rng, n)]


def _pose_text(p, R) -> str:
    from ..pose import pose_to_vector

    return f"pose {fmt(pose_to_vector(p, R))} (mm, deg)"


@check(2, _poses)
def check_wrist_centre_of(args, output):
    p, R = args
    expected = p - default_model().lengths["l5"] * R[:, 1]
    where = _pose_text(p, R)
    judge_points(
        output, expected, f"wrist_centre_of at {where}", f"wrong wrist centre for {where}", POSITION_TOL
    )


def _judge_solution(name, q, p, R):
    """``Failure`` unless ``q`` (6,) [rad] is inside the limits and reaches (p, R)."""
    limits = default_model().limits
    outside = [
        f"q{j + 1}" for j in range(6) if not limits[j, 0] - ANGLE_TOL <= q[j] <= limits[j, 1] + ANGLE_TOL
    ]
    if outside:
        raise Failure(
            f"solution {fmt(q, 180 / np.pi)} deg for {_pose_text(p, R)} is outside "
            f"the limits at {', '.join(outside)}"
        )
    p_q, R_q = reference.fk(q)
    miss, turn = np.linalg.norm(p_q - p), float(eigen_angle(R_q, R))
    if miss > POSITION_TOL or turn > ANGLE_TOL:
        raise Failure(
            f"solution {fmt(q, 180 / np.pi)} deg misses {_pose_text(p, R)} by "
            f"{miss * 1000:.3f} mm and {np.degrees(turn):.3f} deg"
        )


@check(4, _poses)
def check_ik(args, output):
    p, R = args
    expected = reference.ik(p, R)
    try:
        solutions = np.asarray(output, dtype=float).reshape(-1, 6)
    except (TypeError, ValueError):
        raise Failure(f"ik should return an array (k, 6) of solutions, got {type(output).__name__}") from None
    for q in solutions:
        _judge_solution("ik", q, p, R)
    distinct = {tuple(row) for row in np.round(solutions, 6).tolist()}
    if len(distinct) != len(expected):
        raise Failure(
            f"found {len(distinct)} distinct solution(s) for {_pose_text(p, R)}, "
            f"there are {len(expected)} inside the limits"
        )


def _targets_and_references(rng, n=6):
    """(p, R, q_ref): poses and a reference configuration near one of their solutions [m, rad]."""
    cases = []
    for q in random_q(rng, n):
        p, R = reference.fk(q)
        cases.append((p, R, q + rng.normal(0, 0.05, 6)))
    return cases


@check(2, _targets_and_references)
def check_ik_nearest(args, output):
    p, R, q_ref = args
    q = as_array(output, (6,), f"ik_nearest for {_pose_text(p, R)}")
    _judge_solution("ik_nearest", q, p, R)
    best = reference.ik_nearest(p, R, q_ref)
    if np.linalg.norm(q - q_ref) > np.linalg.norm(best - q_ref) + ANGLE_TOL:
        raise Failure(
            f"solution {fmt(q, 180 / np.pi)} deg is not the one nearest q_ref = "
            f"{fmt(q_ref, 180 / np.pi)} deg; {fmt(best, 180 / np.pi)} deg is nearer"
        )
