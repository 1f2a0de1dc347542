"""Planning one servo move: a common duration, a smooth profile, and waiting for arrival.

For goals ``g`` and present ticks ``p``, servo ``k`` travels ``|g_k - p_k| * resolution`` [rad at
the horn]. The move follows the quintic ``s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5`` (zero speed
and acceleration at both ends, as ``SimArm`` moves), streamed to the servos as intermediate
goals, so that a lightly damped joint is not set swinging by a sudden stop. Its peak speed is
``PEAK = 15/8`` times the mean, so a duration ``T`` needs ``PEAK * travel_k / T`` at most from
each servo; without a duration, ``T`` is the shortest that keeps every servo within its limit.
A plain constant-speed goal (``speeds``, ``travel_k / T`` each) serves moves too short to stream.

Arrival is judged from the servos' own state (``wait_until_still``): the Moving flag and the
present speed, not the spread of positions, which a busy host's stall can fake.
"""

from __future__ import annotations

import dataclasses
import math
import time

from ...arm import MIN_READINGS, STILL_WINDOW
from ...errors import SpeedLimitError
from .units import speed_to_units

__all__ = ["MovePlan", "plan_move", "quintic", "PEAK", "Sample", "still", "wait_until_still"]

PEAK = 15 / 8  # peak / mean speed of the quintic profile

_POLL = 0.01  # [s] between readings while waiting
STILL_SPEED = 2  # [units of 0.111 rpm at the horn] "not turning" (arm.STILL_SPEED)


@dataclasses.dataclass(frozen=True)
class MovePlan:
    """Constant moving-speed register values and the move's duration [s]."""

    speeds: tuple[int, ...]
    duration: float


def quintic(tau: float) -> float:
    """Fraction of the way ``s(tau)`` at time fraction ``tau`` in [0, 1] (clipped outside)."""
    tau = min(max(tau, 0.0), 1.0)
    return tau ** 3 * (10 - 15 * tau + 6 * tau * tau)


def plan_move(travel, limit: float, duration: float | None, names) -> MovePlan:
    """Speeds for a coordinated move.

    Args:
        travel: each servo's travel [rad at the horn], non-negative.
        limit: the speed limit at the horn [rad/s].
        duration: the wanted duration [s], or None for the fastest within ``limit``.
        names: servo names, for messages.

    Raises:
        SpeedLimitError: the duration is not positive, or too short for ``limit`` (an
            ``InputError`` too).
    """
    travel = [float(t) for t in travel]
    fastest = PEAK * max(travel) / limit
    if duration is None:
        duration = fastest
    elif not (math.isfinite(duration) and duration > 0):
        raise SpeedLimitError(f"duration = {duration!r} s must be a positive number of seconds.")
    elif duration < fastest * (1 - 1e-9):
        k = max(range(len(travel)), key=travel.__getitem__)
        raise SpeedLimitError(f"duration {duration:.3f} s is too short: {names[k]} would need "
                         f"{PEAK * travel[k] / duration:.2f} rad/s at its servo, over the speed "
                         f"limit "
                         f"{limit:.2f} rad/s; use duration >= {fastest:.3f} s or None.")
    # a servo with nothing to travel gets the limit, not a crawl: its goal register may still
    # hold a sag correction's aim, a few ticks away, that it must leave promptly
    if duration <= 0:  # nothing to travel
        return MovePlan(tuple(speed_to_units(limit) for _ in travel), 0.0)
    return MovePlan(tuple(speed_to_units(t / duration if t > 0 else limit) for t in travel),
                    duration)


@dataclasses.dataclass(frozen=True)
class Sample:
    """One servo's motion registers, read at ``time`` [s, monotonic; taken after the read]."""

    position: int   # [ticks]
    speed: int      # signed present speed [units of SPEED_UNIT_RPM]
    load: int       # signed present load [units of LOAD_UNIT]
    moving: bool    # the Moving register (46)


def still(samples) -> bool:
    """True if every servo of one reading is still: Moving = 0 and ``|speed| <= STILL_SPEED``."""
    return all(not s.moving and abs(s.speed) <= STILL_SPEED for s in samples)


def wait_until_still(read, timeout: float, window: float = STILL_WINDOW):
    """Poll ``read()`` until every servo is still, or ``timeout`` [s] passes.

    Still, as a servo engineer means it: the last ``MIN_READINGS`` (or more) readings in a row
    say Moving = 0 and present speed ~0 on every servo, and they span at least ``window`` [s],
    each reading timestamped after it returned. A host that stalls between two polls leaves
    too few readings in the window, so it cannot pass for a stop.

    Args:
        read: a callable returning one ``Sample`` per servo.
        timeout: give up after this long [s].
        window: the span [s] the still readings must cover.

    Returns:
        ``(samples, is_still)``: the last reading, and False if the timeout ended the wait.
    """
    start = time.monotonic()
    run: list[float] = []  # times of the readings in the present run of still ones
    while True:
        samples = read()
        now = time.monotonic()
        run = run + [now] if still(samples) else []
        if len(run) >= MIN_READINGS and run[-1] - run[0] >= window:
            return samples, True
        if now - start >= timeout:
            return samples, False
        time.sleep(_POLL)
