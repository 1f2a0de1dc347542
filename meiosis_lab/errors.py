"""The kit's exceptions: one base class, so ``except MeiosisError`` catches all of them.

Legal input that is probably a slip (degrees typed as radians, millimetres as metres) gets a
``MeiosisWarning`` instead.

Every message names the offending value, the allowed range and what to do about it.
"""

__all__ = [
    "MeiosisError",
    "InputError",
    "UnreachableError",
    "JointLimitError",
    "ModelError",
    "HardwareError",
    "MeiosisWarning",
    "ArrivalError",
    "TorqueLimitError",
    "SpeedLimitError",
    "MeiosisDeprecationWarning",
]


class MeiosisError(Exception):
    """Base of every error MEIOSIS Lab raises."""


class InputError(MeiosisError, ValueError):
    """An argument has the wrong shape, type, or a NaN / infinite value."""


class UnreachableError(MeiosisError, ValueError):
    """A pose lies outside the arm's reach, whatever the joint limits."""


class JointLimitError(MeiosisError, ValueError):
    """A pose or command needs a joint outside its limits (report 4.3.6.a)."""


class ModelError(MeiosisError):
    """The MuJoCo model does not have the structure the kit's mathematics assumes."""


class HardwareError(MeiosisError):
    """A servo, the bus or the serial port failed."""


class MeiosisWarning(UserWarning):
    """Legal input that is probably a mistake, such as joint angles typed in degrees."""


class ArrivalError(MeiosisError):
    """A move ended with a joint outside the arrival tolerance (the arm holds where it is).

    Attributes:
        joint: the joint's name (``joint1`` .. ``joint6``, ``gripper``).
        error: how far it is from its goal [rad] (the gripper: [m]).
        reason: ``"saturated servo"``, ``"friction band"``, ``"timeout"`` or ``"servo fault"``.
    """

    def __init__(self, message: str, joint: str = "", error: float = 0.0, reason: str = ""):
        super().__init__(message)
        self.joint, self.error, self.reason = joint, error, reason


class TorqueLimitError(JointLimitError):
    """A pose needs more static torque at a joint than its servo gives through its reduction;
    refused before anything moves."""


class SpeedLimitError(JointLimitError, InputError):
    """A duration too short, or a path too fast, for the servos' speed limit; refused before
    anything moves."""


class MeiosisDeprecationWarning(DeprecationWarning):
    """An old import path or name, kept one release as an alias: the message names the new one."""
