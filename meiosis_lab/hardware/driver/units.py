"""Conversions between register units and SI: position ticks, speed units, load units.

A joint's servo turns ``reduction`` times as far as the joint (model: ``reduction_jointN``), so

    ticks = offset + direction * reduction * q / resolution

with ``q`` the joint angle [rad], ``resolution`` the servo's angle a tick [rad] (model:
``ax12a_resolution``), ``offset`` the tick reading at ``q = 0`` and ``direction`` +1 or -1
(how the servo is mounted; both from the calibration). Speeds convert through the same
reduction and ``SPEED_UNIT_RPM``; loads are a fraction of the servo's maximum torque.

Out-of-range values raise ``JointLimitError`` / ``InputError`` naming the value and the range.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ...errors import InputError, JointLimitError
from ...joint_limits import TOLERANCE, limit_message
from .control_table import DIRECTION_BIT, LOAD_UNIT, SPEED_UNIT_RPM, ControlTable

__all__ = [
    "ServoJoint",
    "rpm_to_rad_s",
    "rad_s_to_rpm",
    "speed_to_units",
    "units_to_speed",
    "signed_from_register",
    "load_fraction",
]

_TICK_MAX = ControlTable.GOAL_POSITION.high  # 1023
_SPEED_MAX = ControlTable.MOVING_SPEED.high  # 1023


def rpm_to_rad_s(rpm: float) -> float:
    """Revolutions a minute to radians a second."""
    return rpm * 2.0 * math.pi / 60.0


def rad_s_to_rpm(omega: float) -> float:
    """Radians a second to revolutions a minute."""
    return omega * 60.0 / (2.0 * math.pi)


def speed_to_units(servo_speed: float) -> int:
    """Moving-speed register value for a servo-horn speed [rad/s] (rounded up, at least 1).

    Raises:
        InputError: the speed is not positive or needs more than 1023 units.
    """
    if not math.isfinite(servo_speed) or servo_speed <= 0:
        raise InputError(f"servo speed {servo_speed!r} rad/s must be positive and finite.")
    units = max(1, math.ceil(rad_s_to_rpm(servo_speed) / SPEED_UNIT_RPM - 1e-9))
    if units > _SPEED_MAX:
        raise InputError(
            f"servo speed {servo_speed:.3f} rad/s needs {units} speed units; the "
            f"register allows 1..{_SPEED_MAX} "
            f"({rpm_to_rad_s(_SPEED_MAX * SPEED_UNIT_RPM):.2f} rad/s)."
        )
    return units


def units_to_speed(units: int) -> float:
    """Servo-horn speed [rad/s] of a moving-speed value (0 means 'as fast as it can': inf)."""
    return math.inf if units == 0 else rpm_to_rad_s(units * SPEED_UNIT_RPM)


def signed_from_register(raw: int) -> int:
    """Present speed / load: bits 0-9 the magnitude, bit 10 set for clockwise (negative)."""
    magnitude = raw & (DIRECTION_BIT - 1)
    return -magnitude if raw & DIRECTION_BIT else magnitude


def load_fraction(raw: int) -> float:
    """Present load as a signed fraction of the maximum torque (+ counter-clockwise)."""
    return signed_from_register(raw) * LOAD_UNIT


@dataclasses.dataclass(frozen=True)
class ServoJoint:
    """How one joint's angle maps onto its servo's ticks.

    Attributes:
        name: joint name, for messages.
        reduction: servo angle change / joint angle change.
        resolution: servo angle a tick [rad].
        offset: tick reading at joint angle 0 (may lie outside 0..1023).
        direction: +1 if ticks grow with the joint angle, -1 if they fall.
        lower: joint's lower limit [rad].
        upper: joint's upper limit [rad].
    """

    name: str
    reduction: float
    resolution: float
    offset: float
    direction: int
    lower: float
    upper: float

    def __post_init__(self):
        if self.direction not in (1, -1):
            raise InputError(f"{self.name}: direction {self.direction!r} must be +1 or -1.")

    def ticks_float(self, q):
        """Ticks [unrounded] of joint angle(s) ``q`` [rad], no checks."""
        return self.offset + self.direction * self.reduction * np.asarray(q) / self.resolution

    def angle(self, ticks):
        """Joint angle [rad] of tick reading(s) ``ticks``."""
        return (
            (np.asarray(ticks, dtype=float) - self.offset)
            * self.resolution
            / (self.direction * self.reduction)
        )

    def check(self, q: float) -> float:
        """Return ``q`` [rad] if finite and within the joint's limits, else raise."""
        if not math.isfinite(q):
            raise InputError(f"{self.name} = {float(q)}: a joint angle must be a finite number of radians.")
        if not self.lower - TOLERANCE <= q <= self.upper + TOLERANCE:  # the kit's one message
            raise JointLimitError(limit_message(self.name, q, self.lower, self.upper))
        return float(q)

    def ticks(self, q: float) -> int:
        """Goal ticks of joint angle ``q`` [rad], checked against the limits and the servo.

        Rounds to the nearest tick, except within half a tick of a limit, where it takes the
        tick inside: a goal's angle is never outside the joint's limits.
        """
        t = round(float(self.ticks_float(self.check(q))))
        lo, hi = self.tick_limits()
        if not 0 <= t <= _TICK_MAX or lo > hi:
            raise JointLimitError(
                f"{self.name} = {math.degrees(q):.2f} deg maps to servo tick {t}, outside the "
                f"servo's 0..{_TICK_MAX}; the calibration (offset {self.offset:g}, direction "
                f"{self.direction:+d}) does not fit this joint's range: recalibrate."
            )
        return min(max(t, lo), hi)

    def tick_limits(self) -> tuple[int, int]:
        """The ticks (CW, CCW) of the joint's limits, rounded inward: the servo's angle limits."""
        a, b = sorted(float(self.ticks_float(x)) for x in (self.lower, self.upper))
        return max(0, math.ceil(a - 1e-9)), min(_TICK_MAX, math.floor(b + 1e-9))

    def speed_units(self, joint_speed: float) -> int:
        """Moving-speed units for a joint speed [rad/s]."""
        return speed_to_units(abs(joint_speed) * self.reduction)

    def joint_speed(self, raw: int) -> float:
        """Joint speed [rad/s] of a present-speed register value."""
        servo = rpm_to_rad_s(signed_from_register(raw) * SPEED_UNIT_RPM)
        return servo / (self.direction * self.reduction)
