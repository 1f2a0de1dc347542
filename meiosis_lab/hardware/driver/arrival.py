"""Judging a ``RealArm`` move once its servos are still: the move's record, and whether it
missed (the ``Arm`` contract's ``arrival_error``), with the reason in words."""

from __future__ import annotations

import numpy as np

from ...arm import MoveRecord, arrival_error
from .control_table import LOAD_UNIT
from .sag import NEAR_LIMIT

__all__ = ["judge_arrival", "SATURATED_LOAD"]

SATURATED_LOAD = NEAR_LIMIT  # fraction of the torque limit a servo at its limit reads (it is
# not sag-corrected either: the correction would pin it there, and the servo would shut down)


def judge_arrival(servos, names, goals, samples, still: bool, rounds: int, duration: float):
    """The ``MoveRecord`` of a move and its ``ArrivalError`` (None: it arrived).

    Args:
        servos: the moved servos' ``ServoJoint`` conversions.
        names: their names (``calibration.SERVOS``).
        goals: their goals [ticks].
        samples: their last ``motion.Sample``.
        still: whether they came to rest (False: the wait timed out).
        rounds: sag-correction rounds made.
        duration: the move's planned duration [s].

    Returns:
        ``(record, error)``: error per joint is ``direction x (ticks - goal) x tick`` [rad at
        the joint; the gripper's in servo rad]; a joint past ``ARRIVAL_TICKS`` is blamed on a
        saturated servo (load >= ``SATURATED_LOAD``), the friction band (at rest) or the
        timeout.
    """
    ticks = np.array([s.position for s in samples])
    tick = np.array([s.resolution / s.reduction for s in servos])
    sign = np.array([s.direction for s in servos])
    error = sign * (ticks - np.asarray(goals)) * tick
    loads = [abs(s.load) * LOAD_UNIT for s in samples]
    record = MoveRecord(
        goal=np.array([s.angle(g) for s, g in zip(servos, goals)]),
        q=np.array([s.angle(x.position) for s, x in zip(servos, samples)]),
        error=error,
        still=still,
        corrections=rounds,
        duration=duration,
        saturated=tuple(n for n, x in zip(names, loads) if x >= SATURATED_LOAD),
    )
    reasons = [
        "saturated servo" if x >= SATURATED_LOAD else "friction band" if still else "timeout" for x in loads
    ]
    return record, arrival_error(names, error, tick, reasons)
