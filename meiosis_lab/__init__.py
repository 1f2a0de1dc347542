"""MEIOSIS Lab: the course kit for MEIOSIS, a six-joint educational robot arm.

Library functions take and return SI units (metres, radians, kilograms, seconds, newton-metres);
the report's pose vector and the gripper width are millimetres and degrees.

The public API is the table ``API`` below: each name and the module it lives in. It alone drives
``__all__``, ``dir(meiosis_lab)`` and the lazy loading: a name's module is imported on first use,
so ``import meiosis_lab`` stays fast and ``ml.workspace.dexterous_shell()`` just works. Adding a
capability to the public API is one line here.
"""

import importlib

from . import deprecated

__version__ = "0.1.0"

# name -> (module, attribute); attribute None: the name is the module (a subpackage a lab uses).
API = {
    # the arm, its model and its kinematics (report 5.2-5.4)
    "Arm": (".arm", "Arm"),
    "SimArm": (".sim", "SimArm"),
    "RealArm": (".hardware", "RealArm"),  # the real arm, on dynamixel-sdk
    "ArmModel": (".model", "ArmModel"),
    "load_model": (".model", "load_model"),
    "fk": (".kinematics", "fk"),
    "fk_frames": (".kinematics", "fk_frames"),
    "jacobian": (".kinematics", "jacobian"),
    "ik": (".kinematics", "ik"),
    "ik_nearest": (".kinematics", "ik_nearest"),
    "ik_batch": (".kinematics", "ik_batch"),
    "check_joint_limits": (".kinematics", "check_joint_limits"),
    "manipulability": (".singularity", "manipulability"),
    "singularities": (".singularity", "singularities"),
    "equations": (".dynamics", "equations"),
    # rotations, the pose vector and orientation in words (report 4.4.2.a)
    "rotx": (".rotations", "rotx"),
    "roty": (".rotations", "roty"),
    "rotz": (".rotations", "rotz"),
    "rpy_to_matrix": (".rotations", "rpy_to_matrix"),
    "matrix_to_rpy": (".rotations", "matrix_to_rpy"),
    "eigen_angle": (".rotations", "eigen_angle"),
    "pose_to_vector": (".pose", "pose_to_vector"),
    "vector_to_pose": (".pose", "vector_to_pose"),
    "describe_pose": (".pose", "describe_pose"),
    "PoseVector": (".pose", "PoseVector"),
    "orientation_words": (".orientation", "orientation_words"),
    "pointing": (".orientation", "pointing"),
    # errors and warnings
    "MeiosisError": (".errors", "MeiosisError"),
    "InputError": (".errors", "InputError"),
    "UnreachableError": (".errors", "UnreachableError"),
    "JointLimitError": (".errors", "JointLimitError"),
    "ModelError": (".errors", "ModelError"),
    "HardwareError": (".errors", "HardwareError"),
    "MeiosisWarning": (".errors", "MeiosisWarning"),
    "ArrivalError": (".errors", "ArrivalError"),
    "SpeedLimitError": (".errors", "SpeedLimitError"),
    "TorqueLimitError": (".errors", "TorqueLimitError"),
    "MeiosisDeprecationWarning": (".errors", "MeiosisDeprecationWarning"),
    # subpackages and modules the labs use
    "accuracy": (".accuracy", None),
    "calibration": (".calibration", None),
    "dynamics": (".dynamics", None),
    "grading": (".grading", None),
    "hardware": (".hardware", None),  # driver/ and emulator/
    "marker": (".marker", None),  # writing, write_sim, ink, grip, pick_place
    "open_loop": (".open_loop", None),
    "servo": (".servo", None),
    "symbolic": (".symbolic", None),
    "trajectory": (".trajectory", None),
    "viz": (".viz", None),
    "workspace": (".workspace", None),
}

__all__ = sorted(API)


deprecated.install()  # the old module paths of deprecated.MODULES: aliases that warn


def __getattr__(name):
    if name not in API and f"{__name__}.{name}" in deprecated.MODULES:
        return deprecated.old_attribute(__name__, name)  # a moved module: warns, names the new path
    if name not in API:
        raise AttributeError(
            f"module 'meiosis_lab' has no attribute {name!r}; the public names are in meiosis_lab.API"
        )
    module, attribute = API[name]
    value = importlib.import_module(module, __name__)
    if attribute is not None:
        value = getattr(value, attribute)
    globals()[name] = value  # the next look-up does not come here
    return value


def __dir__():
    return sorted(set(globals()) | set(API))
