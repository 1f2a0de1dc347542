"""The end of a ``RealArm`` move: wait for the servos to come to rest, correct their sag, judge
the arrival.

``settle`` waits until the moved servos are still (``motion.wait_until_still``: Moving = 0 and
speed ~0 in readings spanning a window), then up to ``corrections`` rounds of sag correction
(``sag.sag_aims``: at rest, bounded, never on a servo near its torque limit), each followed by a
new wait, and judges the result (``arrival.judge_arrival``).
"""

from __future__ import annotations

from .arm_setup import named
from .arrival import judge_arrival
from .control_table import ControlTable as CT
from .motion import Sample, read_motion, wait_until_still
from .sag import sag_aims
from .servo_mounting import SERVOS
from .units import speed_to_units

__all__ = ["settle", "read_samples"]


def read_samples(bus, ids, index) -> list[Sample]:
    """Position, speed, load and Moving of the servos ``index`` (positions in ``ids``)."""
    return [named(SERVOS[k], lambda: read_motion(bus, ids[k])) for k in index]  # noqa: B023 (the function is called at once, in this turn of the loop)


def settle(arm, index, goals, duration: float, correct: bool):
    """Wait for the servos ``index`` of ``arm`` (a ``RealArm``) to rest, aim each one at rest
    still off its goal [ticks] past it (``sag.sag_aims``), up to ``arm.corrections`` rounds, and
    judge the arrival.

    Args:
        arm: the ``RealArm`` (its bus, IDs, servos, speed limit, timeout, corrections).
        index: the servos moved (0..6).
        goals: their goals [ticks].
        duration: the move's planned duration [s]; the first wait lasts ``arm.timeout`` plus
            half of it.
        correct: False for the gripper, which stops on what it holds: no correction.

    Returns:
        ``(record, miss)``: the ``MoveRecord`` and the ``ArrivalError`` (None: it arrived).
    """

    def read():
        return read_samples(arm.bus, arm.ids, index)

    samples, still = wait_until_still(read, arm.timeout + 0.5 * duration)
    servos = [arm.servos[k] for k in index]
    aims, rounds = list(goals), 0
    units = speed_to_units(arm.speed_limit)  # a move's own speed may be a crawl for a short one
    for _ in range(arm.corrections if correct else 0):
        if not still:
            break
        changed = sag_aims(servos, goals, aims, samples)
        if not changed:
            break
        for n, aim in changed.items():
            aims[n] = aim
        arm.bus.sync_write(
            (CT.GOAL_POSITION, CT.MOVING_SPEED),
            {arm.ids[index[n]]: (aim, units) for n, aim in changed.items()},
        )
        rounds += 1
        samples, still = wait_until_still(read, arm.timeout)
    return judge_arrival(servos, [SERVOS[k] for k in index], goals, samples, still, rounds, duration)
