"""The real arm: ``driver/`` (the AX-12A control table, a bus on dynamixel-sdk, ``RealArm``,
bring-up, the servos' mounting) and ``emulator/`` (the emulated servo bus); ``command`` is
``meiosis-lab hw``. dynamixel-sdk is imported only when a ``Bus`` opens.

The public names of both are exported here: ``ml.hardware.RealArm``, ``ml.hardware.EmulatedBus``.
"""

from .driver.bringup import (
    Calibrator,
    ScanHit,
    calibrate_direction,
    calibrate_offset,
    guided_calibration,
    scan,
    set_id,
)
from .driver.bus import Bus
from .driver.bus_errors import (
    AngleLimitError,
    CorruptReplyError,
    InputVoltageError,
    NoReplyError,
    OverheatingError,
    OverloadError,
    PortError,
    ServoError,
)
from .driver.control_table import ControlTable, ErrorBit, Register, describe_errors
from .driver.latency import LatencyWarning
from .driver.real_arm import RealArm
from .driver.servo_mounting import SERVOS, ServoCalibration, ServoMounting, load_calibration, save_calibration
from .driver.status import ServoStatus
from .emulator.emulated_bus import EmulatedBus, emulate
from .emulator.faults import Faults

__all__ = [
    "AngleLimitError",
    "Bus",
    "Calibrator",
    "ControlTable",
    "CorruptReplyError",
    "EmulatedBus",
    "ErrorBit",
    "Faults",
    "InputVoltageError",
    "LatencyWarning",
    "NoReplyError",
    "OverheatingError",
    "OverloadError",
    "PortError",
    "RealArm",
    "Register",
    "SERVOS",
    "ScanHit",
    "ServoCalibration",
    "ServoError",
    "ServoMounting",
    "ServoStatus",
    "calibrate_direction",
    "calibrate_offset",
    "describe_errors",
    "emulate",
    "guided_calibration",
    "load_calibration",
    "save_calibration",
    "scan",
    "set_id",
]


def __getattr__(name: str):
    # The modules that moved to driver/ and emulator/, and Calibration (now ServoMounting).
    from meiosis_lab.deprecated import old_attribute  # absolute: importlib may alias this module

    return old_attribute(__name__, name)
