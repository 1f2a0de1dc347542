"""Grading: the checks that assignments call, and the grader behind ``meiosis-lab grade``.

An assignment's check cell calls one ``check_<name>(function)``; it tries the student's function
at random inputs against the kit's reference, with a time limit, and prints one verdict line.
``meiosis-lab grade`` runs each submission in a box of its own (``box``, ``sandbox``); what it
protects against is in ``docs/grading.md``.
"""

from .core import CHECKS, PRACTICE_SEED, RESULTS_ENV, SEED_ENV, Check, Failure, Partial, verdict_pass
from .drawing import check_circle, check_square
from .dynamics import (
    check_gravity_torque,
    check_holding_torque,
    check_kinetic_energy,
    check_potential_energy,
    check_wrist_inertia,
)
from .kinematics import (
    check_fk,
    check_ik,
    check_ik_nearest,
    check_tool_orientation,
    check_wrist_centre,
    check_wrist_centre_of,
)
from .pose_vectors import check_pose_down_at, check_pose_of, check_split_pose
from .rotations import (
    check_eigen_angle,
    check_matrix_to_rpy,
    check_rotx,
    check_roty,
    check_rotz,
    check_rpy_to_matrix,
)
from .servo_id import (
    check_alpha_beta,
    check_identify_servo,
    check_natural_frequency,
    check_percent_overshoot,
    check_zeta_from_overshoot,
)
from .two_link import (
    check_can_reach,
    check_elbow_point,
    check_hand_point,
    check_reach_ring,
    check_shoulder_elbow,
    check_two_link_ik,
    check_wrist_in_plane,
)
from .velocity import check_jacobian, check_joint_rates, check_manipulability
from .writing import (
    check_azimuth,
    check_marker_orientation,
    check_place_on_sheet,
    check_stroke_time,
    check_tool_point,
)

__all__ = [
    "CHECKS",
    "PRACTICE_SEED",
    "RESULTS_ENV",
    "SEED_ENV",
    "Check",
    "Failure",
    "Partial",
    "check_alpha_beta",
    "check_azimuth",
    "check_can_reach",
    "check_circle",
    "check_eigen_angle",
    "check_elbow_point",
    "check_fk",
    "check_gravity_torque",
    "check_hand_point",
    "check_holding_torque",
    "check_identify_servo",
    "check_ik",
    "check_ik_nearest",
    "check_jacobian",
    "check_joint_rates",
    "check_kinetic_energy",
    "check_manipulability",
    "check_marker_orientation",
    "check_matrix_to_rpy",
    "check_natural_frequency",
    "check_percent_overshoot",
    "check_place_on_sheet",
    "check_pose_down_at",
    "check_pose_of",
    "check_potential_energy",
    "check_reach_ring",
    "check_rotx",
    "check_roty",
    "check_rotz",
    "check_rpy_to_matrix",
    "check_shoulder_elbow",
    "check_split_pose",
    "check_square",
    "check_stroke_time",
    "check_tool_orientation",
    "check_tool_point",
    "check_two_link_ik",
    "check_wrist_centre",
    "check_wrist_centre_of",
    "check_wrist_in_plane",
    "check_wrist_inertia",
    "check_zeta_from_overshoot",
    "verdict_pass",
]
