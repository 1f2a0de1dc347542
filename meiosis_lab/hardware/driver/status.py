"""A servo's health at a glance: error bits in words, temperature, voltage, load, torque limit."""

from __future__ import annotations

import dataclasses

from .control_table import ControlTable as CT
from .control_table import describe_errors
from .units import load_fraction

__all__ = ["ServoStatus", "read_status"]

_ALL_BITS = 0x7F


@dataclasses.dataclass(frozen=True)
class ServoStatus:
    """One servo's state, read without raising on its alarms.

    Attributes:
        name: the servo's role (``joint1`` .. ``gripper``).
        id: bus ID.
        errors: the status packet's error bits in words (``"no error"``).
        error_bits: the error byte.
        position: present position [ticks].
        temperature: [deg C].
        voltage: [V].
        load: signed fraction of the maximum torque (+ counter-clockwise).
        torque_limit: torque-limit register [0.1 % a unit]; 0 after a shutdown.
        torque_enabled: whether torque is on.
    """

    name: str
    id: int
    errors: str
    error_bits: int
    position: int
    temperature: int
    voltage: float
    load: float
    torque_limit: int
    torque_enabled: bool

    @property
    def shut_down(self) -> bool:
        """Torque limit zeroed by an alarm: the servo holds nothing until restored."""
        return self.torque_limit == 0


def read_status(bus, servo_id: int, name: str) -> ServoStatus:
    """Read one servo's ``ServoStatus`` (its alarms do not raise)."""

    def read(reg):
        return bus.read(servo_id, reg, tolerate=_ALL_BITS)

    bits = bus.ping(servo_id, tolerate=_ALL_BITS)
    return ServoStatus(
        name=name,
        id=servo_id,
        errors=describe_errors(bits),
        error_bits=bits,
        position=read(CT.PRESENT_POSITION),
        temperature=read(CT.PRESENT_TEMPERATURE),
        voltage=read(CT.PRESENT_VOLTAGE) / 10,
        load=load_fraction(read(CT.PRESENT_LOAD)),
        torque_limit=read(CT.TORQUE_LIMIT),
        torque_enabled=bool(read(CT.TORQUE_ENABLE)),
    )
