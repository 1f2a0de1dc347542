"""The AX-12A control table as data: one frozen ``Register`` per entry, and the error bits.

Addresses, sizes, defaults and write ranges are those of the ROBOTIS e-manual (AX-12A, control
table and "data range for writing"). Logic never names a register by a string: it takes a
``Register`` from ``ControlTable`` (``ControlTable.GOAL_POSITION``), so a typo is an
``AttributeError`` at import, not a silent wrong address on the bus.

Units of the registers the kit converts (see ``units.py``): position ticks (0-1023 over the
servo's 300 deg), speed in ``SPEED_UNIT_RPM`` a unit, load in ``LOAD_UNIT`` of the torque limit a
unit, with bit 10 the direction (set: clockwise).
"""

from __future__ import annotations

import dataclasses
import enum

from ...errors import InputError

__all__ = [
    "Access",
    "Memory",
    "Register",
    "ControlTable",
    "REGISTERS",
    "TABLE_SIZE",
    "RESERVED",
    "register_at",
    "ErrorBit",
    "describe_errors",
    "MODEL_NUMBER_AX12A",
    "DIRECTION_BIT",
    "SPEED_UNIT_RPM",
    "LOAD_UNIT",
    "baudrate_of",
    "baud_register_for",
]

MODEL_NUMBER_AX12A = 12
TABLE_SIZE = 50  # bytes, addresses 0..49
RESERVED = frozenset({10, 19, 20, 21, 22, 23, 45})  # addresses that hold nothing on an AX-12A
DIRECTION_BIT = 1 << 10  # present speed / load: set = clockwise
SPEED_UNIT_RPM = 0.111  # [rpm] a unit of moving speed and present speed (e-manual)
LOAD_UNIT = 0.1 / 100  # fraction of the maximum torque a unit of present load (about 0.1 %)


class Access(enum.Enum):
    """Who may write a register."""

    R = "R"
    RW = "RW"


class Memory(enum.Enum):
    """Where a register lives: EEPROM survives power-off, RAM is reset at power-on."""

    EEPROM = "EEPROM"
    RAM = "RAM"


@dataclasses.dataclass(frozen=True)
class Register:
    """One entry of the control table.

    Attributes:
        address: first byte's address.
        size: width in bytes (1 or 2, little-endian).
        name: the e-manual's name, for messages.
        access: ``Access.R`` (read only) or ``Access.RW``.
        memory: ``Memory.EEPROM`` or ``Memory.RAM``.
        default: factory value, or None where the servo measures it.
        low: smallest value a write may carry.
        high: largest value a write may carry (and the largest a read may return).
        unit: what one unit of the value is, for people.
    """

    address: int
    size: int
    name: str
    access: Access
    memory: Memory
    default: int | None
    low: int
    high: int
    unit: str = ""

    @property
    def writable(self) -> bool:
        return self.access is Access.RW

    @property
    def addresses(self) -> range:
        """The byte addresses this register covers."""
        return range(self.address, self.address + self.size)

    def check(self, value) -> int:
        """Return ``value`` as an int, or raise ``InputError`` naming it and the range."""
        try:
            whole = not isinstance(value, bool) and int(value) == value
        except (TypeError, ValueError, OverflowError):  # a text, NaN, infinity, an array
            whole = False
        if not whole:
            raise InputError(
                f"{self.name} (address {self.address}) takes an integer, "
                f"got {value!r}; allowed {self.low}..{self.high}."
            )
        value = int(value)
        if not self.low <= value <= self.high:
            raise InputError(
                f"{self.name} (address {self.address}) = {value} is outside "
                f"its range {self.low}..{self.high} {self.unit}".rstrip()
                + "."
            )
        return value

    def to_bytes(self, value: int) -> bytes:
        """Little-endian bytes of a checked value."""
        return self.check(value).to_bytes(self.size, "little")

    def from_bytes(self, data: bytes) -> int:
        """The value of ``size`` little-endian bytes."""
        if len(data) != self.size:
            raise InputError(f"{self.name} is {self.size} byte(s), got {len(data)}.")
        return int.from_bytes(bytes(data), "little")


def _reg(address, size, name, access, memory, default, low, high, unit=""):
    return Register(address, size, name, Access[access], Memory[memory], default, low, high, unit)


class ControlTable:
    """Every register of the AX-12A, by name. ``REGISTERS`` lists them by address."""

    MODEL_NUMBER = _reg(0, 2, "model number", "R", "EEPROM", MODEL_NUMBER_AX12A, 0, 0xFFFF)
    FIRMWARE_VERSION = _reg(2, 1, "firmware version", "R", "EEPROM", None, 0, 0xFF)
    ID = _reg(3, 1, "ID", "RW", "EEPROM", 1, 0, 253)
    BAUD_RATE = _reg(4, 1, "baud rate", "RW", "EEPROM", 1, 0, 254, "(2 Mbps / (value + 1))")
    RETURN_DELAY_TIME = _reg(5, 1, "return delay time", "RW", "EEPROM", 250, 0, 254, "x 2 us")
    CW_ANGLE_LIMIT = _reg(6, 2, "CW angle limit", "RW", "EEPROM", 0, 0, 1023, "ticks")
    CCW_ANGLE_LIMIT = _reg(8, 2, "CCW angle limit", "RW", "EEPROM", 1023, 0, 1023, "ticks")
    TEMPERATURE_LIMIT = _reg(11, 1, "temperature limit", "RW", "EEPROM", 70, 0, 150, "deg C")
    MIN_VOLTAGE_LIMIT = _reg(12, 1, "min voltage limit", "RW", "EEPROM", 60, 50, 250, "x 0.1 V")
    MAX_VOLTAGE_LIMIT = _reg(13, 1, "max voltage limit", "RW", "EEPROM", 140, 50, 250, "x 0.1 V")
    MAX_TORQUE = _reg(14, 2, "max torque", "RW", "EEPROM", 1023, 0, 1023, "x 0.1 %")
    STATUS_RETURN_LEVEL = _reg(16, 1, "status return level", "RW", "EEPROM", 2, 0, 2)
    ALARM_LED = _reg(17, 1, "alarm LED", "RW", "EEPROM", 36, 0, 127, "error bits")
    SHUTDOWN = _reg(18, 1, "shutdown", "RW", "EEPROM", 36, 0, 127, "error bits")
    TORQUE_ENABLE = _reg(24, 1, "torque enable", "RW", "RAM", 0, 0, 1)
    LED = _reg(25, 1, "LED", "RW", "RAM", 0, 0, 1)
    CW_COMPLIANCE_MARGIN = _reg(26, 1, "CW compliance margin", "RW", "RAM", 1, 0, 254, "ticks")
    CCW_COMPLIANCE_MARGIN = _reg(27, 1, "CCW compliance margin", "RW", "RAM", 1, 0, 254, "ticks")
    CW_COMPLIANCE_SLOPE = _reg(28, 1, "CW compliance slope", "RW", "RAM", 32, 1, 254)
    CCW_COMPLIANCE_SLOPE = _reg(29, 1, "CCW compliance slope", "RW", "RAM", 32, 1, 254)
    GOAL_POSITION = _reg(30, 2, "goal position", "RW", "RAM", None, 0, 1023, "ticks")
    MOVING_SPEED = _reg(32, 2, "moving speed", "RW", "RAM", 0, 0, 1023, "x 0.111 rpm, 0 = max")
    TORQUE_LIMIT = _reg(34, 2, "torque limit", "RW", "RAM", None, 0, 1023, "x 0.1 %")
    PRESENT_POSITION = _reg(36, 2, "present position", "R", "RAM", None, 0, 1023, "ticks")
    PRESENT_SPEED = _reg(38, 2, "present speed", "R", "RAM", None, 0, 2047, "x 0.111 rpm")
    PRESENT_LOAD = _reg(40, 2, "present load", "R", "RAM", None, 0, 2047, "x 0.1 %")
    PRESENT_VOLTAGE = _reg(42, 1, "present voltage", "R", "RAM", None, 0, 0xFF, "x 0.1 V")
    PRESENT_TEMPERATURE = _reg(43, 1, "present temperature", "R", "RAM", None, 0, 0xFF, "deg C")
    REGISTERED = _reg(44, 1, "registered", "R", "RAM", 0, 0, 1)
    MOVING = _reg(46, 1, "moving", "R", "RAM", 0, 0, 1)
    LOCK = _reg(47, 1, "lock", "RW", "RAM", 0, 0, 1, "(1 locks the EEPROM until power-off)")
    PUNCH = _reg(48, 2, "punch", "RW", "RAM", 32, 0, 1023)


REGISTERS: tuple[Register, ...] = tuple(
    sorted((v for v in vars(ControlTable).values() if isinstance(v, Register)), key=lambda r: r.address)
)
_BY_ADDRESS = {a: r for r in REGISTERS for a in r.addresses}


def register_at(address: int) -> Register | None:
    """The register that covers byte ``address``, or None (reserved or past the table)."""
    return _BY_ADDRESS.get(address)


class ErrorBit(enum.IntFlag):
    """Bits of a status packet's error byte (Protocol 1.0)."""

    INPUT_VOLTAGE = 0x01
    ANGLE_LIMIT = 0x02
    OVERHEATING = 0x04
    RANGE = 0x08
    CHECKSUM = 0x10
    OVERLOAD = 0x20
    INSTRUCTION = 0x40


_WORDS = {
    ErrorBit.INPUT_VOLTAGE: "input voltage out of the limits",
    ErrorBit.ANGLE_LIMIT: "goal outside the angle limits",
    ErrorBit.OVERHEATING: "overheating",
    ErrorBit.RANGE: "value out of range",
    ErrorBit.CHECKSUM: "checksum error in the instruction",
    ErrorBit.OVERLOAD: "overload",
    ErrorBit.INSTRUCTION: "undefined instruction or ACTION without REG_WRITE",
}


def describe_errors(bits: int) -> str:
    """The error byte in words, e.g. ``"overload, overheating"``; ``"no error"`` for 0.

    Raises:
        InputError: ``bits`` is not a byte, 0..255.
    """
    from ...checks import as_integer

    bits = as_integer("bits", bits, "a status packet's error byte", 0, 0xFF)
    words = [_WORDS[b] for b in ErrorBit if bits & b]
    if bits & 0x80:
        words.append("bit 7 (not defined on the AX-12A)")
    return ", ".join(words) if words else "no error"


def baudrate_of(register_value: int) -> float:
    """Bus speed [bit/s] of a baud-rate register value: 2 000 000 / (value + 1)."""
    return 2_000_000 / (ControlTable.BAUD_RATE.check(register_value) + 1)


def baud_register_for(bps: float, tolerance: float = 0.03) -> int:
    """The baud-rate register value whose speed is within ``tolerance`` of ``bps`` [bit/s].

    Raises:
        InputError: no register value gives that speed closely enough.
    """
    value = max(0, min(254, round(2_000_000 / bps - 1)))
    if abs(baudrate_of(value) - bps) > tolerance * bps:
        raise InputError(
            f"an AX-12A cannot run at {bps:g} bit/s: the nearest speed is "
            f"{baudrate_of(value):.0f} bit/s (register {value}); choose a speed "
            f"2 000 000 / (n + 1) for n in 0..254."
        )
    return value
