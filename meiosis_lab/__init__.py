"""MEIOSIS Lab: the course kit for MEIOSIS, a six-joint educational robot arm.

Library functions take and return SI units (metres, radians, kilograms, seconds, newton-metres);
the report's pose vector and the gripper width are millimetres and degrees.
"""

from .arm import Arm
from .errors import InputError, JointLimitError, MeiosisError, ModelError, UnreachableError
from .errors import ArrivalError, SpeedLimitError, TorqueLimitError  # arm.py's contract
from .kinematics import check_joint_limits, fk, fk_frames, ik, ik_batch, ik_nearest, jacobian
from .model import ArmModel, load_model
from .orientation import orientation_words, pointing
from .pose import pose_to_vector, vector_to_pose
from .rotations import eigen_angle, matrix_to_rpy, rotx, roty, rotz, rpy_to_matrix
from .singularity import manipulability, singularities

__version__ = "0.1.0"

# Submodules of the public API that pull in heavier libraries (scipy, meshcat, ...) load on first
# use, so ``import meiosis_lab`` stays fast: ``ml.workspace.dexterous_shell()`` just works.
_LAZY = ("accuracy", "calibration", "grip", "pick_place", "servo", "simulate", "trajectory", "viz",
         "workspace", "writing")
_LAZY_NAMES = {"SimArm": (".sim", "SimArm"), "equations": (".dynamics", "equations"),
               "RealArm": (".hardware", "RealArm")}  # RealArm: the real arm, on dynamixel-sdk


def __getattr__(name):
    import importlib

    if name in _LAZY:
        return importlib.import_module(f".{name}", __name__)
    if name in _LAZY_NAMES:
        module, attribute = _LAZY_NAMES[name]
        return getattr(importlib.import_module(module, __name__), attribute)
    raise AttributeError(f"module 'meiosis_lab' has no attribute {name!r}")

__all__ = [
    "ArrivalError", "SpeedLimitError", "TorqueLimitError",
    "Arm",
    "ArmModel",
    "InputError",
    "JointLimitError",
    "MeiosisError",
    "ModelError",
    "RealArm",
    "SimArm",
    "UnreachableError",
    "check_joint_limits",
    "eigen_angle",
    "equations",
    "fk",
    "fk_frames",
    "ik",
    "ik_batch",
    "ik_nearest",
    "jacobian",
    "load_model",
    "manipulability",
    "matrix_to_rpy",
    "orientation_words",
    "pointing",
    "pose_to_vector",
    "rotx",
    "roty",
    "rotz",
    "rpy_to_matrix",
    "singularities",
    "vector_to_pose",
    "accuracy",
    "calibration",
    "servo",
    "trajectory",
    "viz",
    "workspace",
    "writing",
]
