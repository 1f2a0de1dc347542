"""What ``RealArm`` does to its servos when it opens: the tick conversions it speaks through
(the kinematic zero offsets folded in), the check that every servo is an AX-12A, the EEPROM
settings it writes where they differ (angle limits, return delay), and the goals that hold the
present pose before torque comes on."""

from __future__ import annotations

import dataclasses

from ...errors import HardwareError, JointLimitError
from .bus_errors import CorruptReplyError, NoReplyError, ServoError
from .control_table import MODEL_NUMBER_AX12A
from .control_table import ControlTable as CT

__all__ = ["with_zero_offsets", "check_models", "configure", "named", "holding_goals"]

HOLD_SLACK = 10  # [ticks] a present reading may lie past a limit (soft stop) when holding it


def with_zero_offsets(servos, offsets):
    """The joints' tick conversions with the kinematic zero offsets ``offsets`` [rad] (6,)
    folded in: the goal of true angle ``q`` is that of reported angle ``q - dq``,
    ``offset_t - direction * reduction * dq / resolution``; the gripper is unchanged."""
    return tuple(
        dataclasses.replace(s, offset=s.offset - s.direction * s.reduction * float(dq) / s.resolution)
        for s, dq in zip(servos[:6], offsets)
    ) + tuple(servos[6:])


def named(name: str, call):
    """``call()``, its bus failure's message prefixed with the servo's ``name``."""
    try:
        return call()
    except (ServoError, NoReplyError, CorruptReplyError) as exc:
        exc.args = (f"{name}: {exc.args[0]}",)
        raise


def check_models(bus, ids, names) -> None:
    """Raise ``HardwareError`` unless every servo ``ids`` answers with the AX-12A's model
    number (a wrong ID finds another device, or nothing).

    The model number is read together with the ID register, addresses 0 to 3 in one READ: a
    four-byte reply that carries its servo's ID, which no late reply to another request can
    pass for (a late two-byte position read once came back as "model 512")."""
    for servo_id, name in zip(ids, names):
        number, echoed = named(name, lambda: bus.read_span(servo_id, (CT.MODEL_NUMBER, CT.ID), tolerate=0x7F))  # noqa: B023 (the function is called at once, in this turn of the loop)
        if echoed != servo_id:
            raise HardwareError(
                f"{name} (servo {servo_id}) answered with ID {echoed}; two servos may share an ID, "
                f"or the line is noisy (`hw scan`)."
            )
        if number != MODEL_NUMBER_AX12A:
            raise HardwareError(
                f"{name} (servo {servo_id}) is model {number}, not an AX-12A "
                f"({MODEL_NUMBER_AX12A}); check the IDs (`hw scan`)."
            )


def configure(bus, ids, names, servos, return_delay: int) -> None:
    """Write each servo's angle limits (its joint's, in ticks) and ``return_delay`` [2 us
    units] to its EEPROM, only where they differ (EEPROM wears)."""
    for servo_id, name, servo in zip(ids, names, servos):
        cw, ccw = servo.tick_limits()
        for reg, value in (
            (CT.CW_ANGLE_LIMIT, cw),
            (CT.CCW_ANGLE_LIMIT, ccw),
            (CT.RETURN_DELAY_TIME, return_delay),
        ):
            if named(name, lambda: bus.read(servo_id, reg)) != value:  # noqa: B023 (the function is called at once, in this turn of the loop)
                named(name, lambda: bus.write(servo_id, reg, value))  # noqa: B023 (the function is called at once, in this turn of the loop)


def holding_goals(bus, ids, names, servos) -> dict:
    """{servo ID: goal [ticks]} that holds every servo where it is, before torque comes on.

    Raises:
        HardwareError: a servo's torque limit is 0 (it shut down: overload or overheating).
        JointLimitError: a servo reads more than ``HOLD_SLACK`` ticks outside its range.
    """
    for servo_id, name in zip(ids, names):
        if named(name, lambda: bus.read(servo_id, CT.TORQUE_LIMIT, tolerate=0x7F)) == 0:  # noqa: B023 (the function is called at once, in this turn of the loop)
            raise HardwareError(
                f"{name} (servo {servo_id}) has torque limit 0 after a shutdown (overload or "
                f"overheating): remove the cause, then call restore_torque()."
            )
    hold = {}
    for servo_id, name, servo in zip(ids, names, servos):
        t = named(name, lambda: bus.read(servo_id, CT.PRESENT_POSITION))  # noqa: B023 (the function is called at once, in this turn of the loop)
        lo, hi = servo.tick_limits()
        if not lo - HOLD_SLACK <= t <= hi + HOLD_SLACK:
            raise JointLimitError(
                f"{name} reads tick {t}, outside its range {lo}..{hi}; move it inside by hand, "
                f"or recalibrate."
            )
        hold[servo_id] = min(max(t, lo), hi)
    return hold
