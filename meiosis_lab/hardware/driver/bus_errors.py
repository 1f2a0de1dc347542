"""The bus's exceptions: every failure names the servo, the register and the error bits in words.

All are ``HardwareError`` (so ``MeiosisError``). ``ServoError.from_status`` picks the subclass
from the error byte of a status packet, the most urgent condition first.
"""

from __future__ import annotations

from ...errors import HardwareError
from .control_table import ControlTable, ErrorBit, Register, describe_errors

__all__ = [
    "PortError",
    "NoReplyError",
    "CorruptReplyError",
    "ServoError",
    "OverloadError",
    "OverheatingError",
    "InputVoltageError",
    "AngleLimitError",
    "BusTimeoutHint",
]

BusTimeoutHint = (
    "check that the servo is powered (9-12 V), that its ID and the bus speed "
    "are right (an AX-12A ships as ID 1 at 1 Mbps; try `meiosis-lab hw scan`), "
    "and that the cable is seated"
)


def _where(servo_id: int | None, action: str, register: Register | None) -> str:
    who = "the bus" if servo_id is None else ("broadcast" if servo_id == 254 else f"servo {servo_id}")
    what = f" {register.name} (address {register.address})" if register is not None else ""
    return f"{who}, {action}{what}"


class PortError(HardwareError):
    """The serial port cannot be opened or was lost."""


class _ServoFailure(HardwareError):
    def __init__(self, message: str, servo_id: int | None, register: Register | None, action: str) -> None:
        super().__init__(message)
        self.servo_id = servo_id
        self.register = register
        self.action = action


class NoReplyError(_ServoFailure):
    """No status packet came back, after every retry."""

    def __init__(self, servo_id, register, action, attempts: int) -> None:
        super().__init__(
            f"{_where(servo_id, action, register)}: no status packet after "
            f"{attempts} attempt(s); {BusTimeoutHint}.",
            servo_id,
            register,
            action,
        )
        self.attempts = attempts


class CorruptReplyError(_ServoFailure):
    """Status packets came back broken (bad checksum or cut short), after every retry."""

    def __init__(self, servo_id, register, action, attempts: int) -> None:
        super().__init__(
            f"{_where(servo_id, action, register)}: the status packet was "
            f"corrupt {attempts} time(s) running; check the cable, shorten the "
            f"bus, or lower the bus speed.",
            servo_id,
            register,
            action,
        )
        self.attempts = attempts


class ServoError(_ServoFailure):
    """A status packet carried error bits.

    Attributes:
        bits: the error byte (``ErrorBit`` flags).
        words: the bits in words.
        value: what the instruction read, if the packet carried data besides the error (else None).
    """

    hint = "see the AX-12A e-manual, status packet error bits"
    value: int | list[int] | None = None

    def __init__(self, servo_id, register, action, bits: int) -> None:
        self.bits = ErrorBit(bits & 0x7F)
        self.words = describe_errors(bits)
        super().__init__(
            f"{_where(servo_id, action, register)}: {self.words} (error byte 0x{bits:02X}); {self.hint}.",
            servo_id,
            register,
            action,
        )

    @staticmethod
    def from_status(servo_id, register, action, bits: int) -> ServoError:
        """The ``ServoError`` subclass for an error byte, the most urgent condition first."""
        for flag, cls in (
            (ErrorBit.OVERLOAD, OverloadError),
            (ErrorBit.OVERHEATING, OverheatingError),
            (ErrorBit.INPUT_VOLTAGE, InputVoltageError),
            (ErrorBit.ANGLE_LIMIT, AngleLimitError),
        ):
            if bits & flag:
                return cls(servo_id, register, action, bits)
        return ServoError(servo_id, register, action, bits)


class OverloadError(ServoError):
    """The servo could not hold its load; with the default shutdown mask it zeroed its torque
    limit and holds no torque until the limit is written again."""

    hint = (
        f"the servo shut its torque off ({ControlTable.TORQUE_LIMIT.name} = 0): remove the "
        f"load, then call RealArm.restore_torque() (or write the torque limit again)"
    )


class OverheatingError(ServoError):
    """The servo is hotter than its temperature limit; it shut its torque off."""

    hint = (
        "let the servo cool below its temperature limit, lighten the load, then call RealArm.restore_torque()"
    )


class InputVoltageError(ServoError):
    """The supply voltage is outside the servo's voltage limits."""

    hint = "check the supply: the AX-12A wants 9-12 V"


class AngleLimitError(ServoError):
    """A goal was written outside the servo's CW..CCW angle limits; the servo ignored it."""

    hint = "the goal was refused; command a joint angle inside the model's limits"
