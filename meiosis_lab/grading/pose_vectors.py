"""Checks of the high-school pose-vector assignment: reading and writing the report's pose vector
``[x, y, z, roll, pitch, yaw]`` (mm and degrees, report 4.4.2.a, ``R = Rz(yaw) Ry(pitch) Rx(roll)``).

``split_pose`` reads a pose vector into SI units, ``pose_down_at`` writes the pose that holds the
marker straight down at a point (turned with the arm, as the writing does), ``pose_of`` writes the
pose of the arm at given joint angles. Orientations are compared as rotations (the eigen angle),
so two angle triples that mean the same rotation are both right. A half-right answer (position
right, orientation wrong, or the other way round) earns part of the points, with a hint.
"""

from __future__ import annotations

import numpy as np

from .. import kinematics
from .. import pose as reference
from ..marker.writing import marker_orientation
from ..model import default_model
from ..rotations import eigen_angle, rpy_to_matrix
from .core import Failure, Partial, as_array, check, fmt

__all__ = ["check_split_pose", "check_pose_down_at", "check_pose_of"]

POSITION_TOL = 1e-6  # [mm]
ANGLE_TOL = 1e-6  # [deg]


def _vectors(rng, n=5):
    """Pose vectors [mm, deg], pitch away from +-90 deg."""
    cases = [np.array([0.0, 300.0, 100.0, -90.0, 0.0, 0.0])]
    for _ in range(n):
        cases.append(
            np.concatenate(
                [
                    rng.uniform([-400, -400, 0], [400, 400, 500]),
                    rng.uniform([-180, -80, -180], [180, 80, 180]),
                ]
            )
        )
    return [(v,) for v in cases]


@check(2, _vectors)
def check_split_pose(args, output):
    (v,) = args
    where = f"the pose vector {fmt(v)}"
    if not isinstance(output, (tuple, list)) or len(output) != 2:
        raise Failure("split_pose should return two things, (p, angles)")
    p = as_array(output[0], (3,), f"split_pose: p for {where}")
    angles = as_array(output[1], (3,), f"split_pose: angles for {where}")
    p_ok = np.allclose(p, v[:3] * 1e-3, atol=POSITION_TOL * 1e-3)
    a_ok = np.allclose(angles, np.radians(v[3:]), atol=np.radians(ANGLE_TOL))
    if p_ok and a_ok:
        return
    hints = []
    if not p_ok:
        hints.append(
            f"p should be {fmt(v[:3] * 1e-3)} m, got {fmt(p)} (hint: the pose vector's first "
            f"three numbers are millimetres; divide them by 1000)"
        )
    if not a_ok:
        hints.append(
            f"the angles should be {fmt(np.radians(v[3:]))} rad, got {fmt(angles)} (hint: the "
            f"last three are degrees; convert them with np.radians)"
        )
    message = f"for {where}: " + "; ".join(hints)
    if p_ok or a_ok:
        raise Partial(
            (
                "the position is right but not the angles "
                if p_ok
                else "the angles are right but not the position "
            )
            + message,
            1,
        )
    raise Failure(message)


def _points(rng, n=5):
    """Points [mm] on and above the table in front of the arm."""
    cases = [np.array([0.0, 300.0, 100.0])]
    for _ in range(n):
        cases.append(rng.uniform([-300, 100, 30], [300, 400, 250]))
    return [(float(x), float(y), float(z)) for x, y, z in cases]


def _judge_orientation(name, where, v, p_expected, R_expected, points, axis_credit=False):
    """Position 1 point, the orientation the rest; with ``axis_credit`` the approach axis alone
    (the gripper pointing the right way, its jaws turned wrong) earns 1 of them."""
    p, R = reference.vector_to_pose(v)
    p_ok = np.linalg.norm(p - p_expected) * 1e3 <= POSITION_TOL
    angle = np.degrees(float(eigen_angle(R, R_expected)))
    R_ok = angle <= ANGLE_TOL
    axis_ok = np.degrees(np.arccos(np.clip(R[:, 1] @ R_expected[:, 1], -1, 1))) <= 1e-4
    if p_ok and R_ok:
        return
    earned = int(p_ok) + (points - 1 if R_ok else int(axis_ok and axis_credit))
    said = [
        f"position {'right' if p_ok else f'wrong: got {fmt(v[:3])}, expected {fmt(p_expected * 1e3)} mm'}"
    ]
    if R_ok:
        said.append("orientation right")
    elif axis_ok:
        said.append(
            f"the gripper points the right way but is turned {angle:.1f} deg about it; hint: the "
            f"yaw turns the jaws with the arm, yaw = atan2(-x, y) in degrees"
        )
    else:
        said.append(
            f"orientation {angle:.1f} deg away from the right one; hint: the tool's y axis is "
            f"the approach axis, and roll = -90 deg turns it from straight ahead to straight down"
        )
    message = f"{name} for {where}: " + "; ".join(said)
    if earned:
        raise Partial(message, earned)
    raise Failure(message)


@check(3, _points)
def check_pose_down_at(args, output):
    x, y, z = args
    v = as_array(output, (6,), f"pose_down_at for ({x:.1f}, {y:.1f}, {z:.1f}) mm")
    p = np.array([x, y, z]) * 1e-3
    _judge_orientation(
        "pose_down_at",
        f"the point ({x:.1f}, {y:.1f}, {z:.1f}) mm",
        v,
        p,
        marker_orientation(p),
        3,
        axis_credit=True,
    )


def _configurations(rng, n=5):
    """Joint angles [deg] inside the limits, the zero pose first."""
    limits = np.degrees(default_model().limits)
    return [(np.zeros(6),)] + [(rng.uniform(limits[:, 0], limits[:, 1]),) for _ in range(n)]


@check(2, _configurations)
def check_pose_of(args, output):
    (q,) = args
    where = f"q = {fmt(q)} deg"
    v = as_array(output, (6,), f"pose_of at {where}")
    p, R = kinematics.fk(np.radians(q))
    if np.allclose(v[:3], p, atol=1e-9):
        message = (
            f"the position at {where} is in metres: the pose vector holds millimetres (multiply by 1000)"
        )
        if _angles_right(v, R):
            raise Partial(f"the orientation is right but {message}", 1)
        raise Failure(f"{message}, and the orientation is wrong too")
    if np.allclose(v[:3], p * 1e3, atol=POSITION_TOL) and not _angles_right(v, R):
        radians = np.allclose(rpy_to_matrix(*v[3:]), R, atol=1e-9)
        raise Partial(
            f"the position is right at {where} but not the angles"
            + (
                "; they are in radians: the pose vector holds degrees (np.degrees)"
                if radians
                else "; hint: ml.matrix_to_rpy(R) gives roll, pitch, yaw in radians"
            ),
            1,
        )
    _judge_orientation("pose_of", where, v, p, R, 2)


def _angles_right(v, R) -> bool:
    return np.degrees(float(eigen_angle(rpy_to_matrix(*np.radians(v[3:])), R))) <= ANGLE_TOL
