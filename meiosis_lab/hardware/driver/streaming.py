"""A move streamed to the servos: the quintic path as goal rows, sent on time.

The AX-12A moves to each goal at its moving speed, so a path is given to it as a stream of
goals, one row (a goal per servo) every period, sync-written in one packet each. Rows that fall
late (a busy host) go out at once, in order; the servos just follow.
"""

from __future__ import annotations

import math
import time

from ...errors import HardwareError
from .control_table import ControlTable as CT
from .motion import quintic

__all__ = ["quintic_rows", "send_timed", "STREAM_PERIOD"]

STREAM_PERIOD = 0.02  # [s] between the goals of a streamed move


def quintic_rows(start, goals, duration: float, limits, period: float = STREAM_PERIOD):
    """The quintic path from ``start`` to ``goals`` [ticks] as rows about every ``period`` [s].

    Each row lies between start and end, so inside the limits; a start past a limit (a servo
    sagged past its soft stop) is first brought inside ``limits`` [(lo, hi) ticks each].

    Returns:
        ``(rows, period)``: the rows (the last is ``goals``) and their exact spacing [s].
    """
    n = max(1, math.ceil(duration / period))
    start = [min(max(a, lo), hi) for a, (lo, hi) in zip(start, limits)]
    rows = [[round(a + (b - a) * quintic(k / n)) for a, b in zip(start, goals)] for k in range(n + 1)]
    return rows, duration / n


def send_timed(bus, ids, rows, period: float, speed_units: int, stopped) -> None:
    """Sync-write goal ``rows[k]`` [ticks] (one per servo of ``ids``) at ``k * period`` [s]
    from now, with moving speed ``speed_units`` (the speed limit: the path is slower).

    Args:
        bus: the ``Bus``.
        ids: servo IDs, one per column.
        rows: the goal rows [ticks].
        period: between rows [s].
        speed_units: the moving-speed register value sent with each goal.
        stopped: a callable; True stops the stream (the emergency stop was engaged).

    Raises:
        HardwareError: the emergency stop was engaged during the stream.
    """
    t0 = time.monotonic()
    for k, row in enumerate(rows):
        if stopped():
            raise HardwareError("the emergency stop was engaged during the move; call resume() first.")
        time.sleep(max(0.0, t0 + k * period - time.monotonic()))
        bus.sync_write((CT.GOAL_POSITION, CT.MOVING_SPEED), {i: (g, speed_units) for i, g in zip(ids, row)})
