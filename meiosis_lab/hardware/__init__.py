"""The real arm: the AX-12A control table, a bus on dynamixel-sdk, ``RealArm``, bring-up, and
the emulated servo bus. dynamixel-sdk is imported only when a ``Bus`` opens."""

from .driver.bringup import (Calibrator, ScanHit, calibrate_direction, calibrate_offset,
                             guided_calibration, scan, set_id)
from .driver.bus import Bus
from .driver.bus_errors import (AngleLimitError, CorruptReplyError, InputVoltageError, NoReplyError,
                                OverheatingError, OverloadError, PortError, ServoError)
from .driver.servo_mounting import (SERVOS, ServoMounting, ServoCalibration, load_calibration,
                                    save_calibration)
from .driver.control_table import ControlTable, ErrorBit, Register, describe_errors
from .emulator.emulated_bus import EmulatedBus, emulate
from .emulator.faults import Faults
from .driver.latency import LatencyWarning
from .driver.real_arm import RealArm
from .driver.status import ServoStatus

__all__ = [
    "AngleLimitError", "Bus", "Calibration", "Calibrator", "ControlTable", "CorruptReplyError",
    "EmulatedBus", "ErrorBit", "Faults", "InputVoltageError", "LatencyWarning", "NoReplyError",
    "OverheatingError", "OverloadError", "PortError", "RealArm", "Register", "SERVOS", "ScanHit",
    "ServoCalibration", "ServoError", "ServoStatus", "calibrate_direction", "calibrate_offset",
    "describe_errors", "emulate", "guided_calibration", "load_calibration", "save_calibration",
    "scan", "set_id",
]
