"""Planning one servo move: a common duration, a smooth profile, and waiting for arrival.

For goals ``g`` and present ticks ``p``, servo ``k`` travels ``|g_k - p_k| * resolution`` [rad at
the horn]. The move follows the quintic ``s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5`` (zero speed
and acceleration at both ends, as ``SimArm`` moves), streamed to the servos as intermediate
goals, so that a lightly damped joint is not set swinging by a sudden stop (the profile and
its peak ratio live in ``meiosis_lab.motion_profile``). Its peak speed is ``PEAK = 15/8`` times
the mean, so a duration ``T`` needs ``PEAK * travel_k / T`` at most from each servo; without a
duration, ``T`` is the shortest that keeps every servo within its limit.
A plain constant-speed goal (``speeds``, ``travel_k / T`` each) serves moves too short to stream.

Arrival is judged from the servos' own state (``wait_until_still``): the Moving flag and the
present speed, not the spread of positions, which a busy host's stall can fake.
"""

from __future__ import annotations

import dataclasses
import time

from ...arm import MIN_READINGS, STILL_WINDOW
from ...motion_profile import PEAK, check_duration, quintic, shortest_duration
from .control_table import ControlTable as CT
from .units import signed_from_register, speed_to_units

__all__ = [
    "MovePlan",
    "plan_move",
    "quintic",
    "PEAK",
    "shortest_duration",
    "Sample",
    "read_motion",
    "still",
    "wait_until_still",
]

_POLL = 0.01  # [s] between readings while waiting
STILL_SPEED = 2  # [units of 0.111 rpm at the horn] "not turning" (arm.STILL_SPEED)


@dataclasses.dataclass(frozen=True)
class MovePlan:
    """Constant moving-speed register values and the move's duration [s]."""

    speeds: tuple[int, ...]
    duration: float


def plan_move(travel, limit: float, duration: float | None, names) -> MovePlan:
    """Speeds for a coordinated move.

    Args:
        travel: each servo's travel [rad at the horn], non-negative.
        limit: the speed limit at the horn [rad/s].
        duration: the wanted duration [s], or None for the fastest within ``limit``.
        names: servo names, for messages.

    Raises:
        SpeedLimitError: the duration is not a number >= 0, or too short for ``limit`` (an
            ``InputError`` too; ``motion_profile.check_duration``, the kit's one message).
    """
    travel = [float(t) for t in travel]
    if duration is None:
        duration = shortest_duration(travel, limit)
    else:
        duration = check_duration(duration, travel, limit, names, " at its servo")
    # a servo with nothing to travel gets the limit, not a crawl: its goal register may still
    # hold a sag correction's aim, a few ticks away, that it must leave promptly
    if duration <= 0:  # nothing to travel
        return MovePlan(tuple(speed_to_units(limit) for _ in travel), 0.0)
    return MovePlan(tuple(speed_to_units(t / duration if t > 0 else limit) for t in travel), duration)


@dataclasses.dataclass(frozen=True)
class Sample:
    """One servo's motion registers, read at ``time`` [s, monotonic; taken after the read]."""

    position: int  # [ticks]
    speed: int  # signed present speed [units of SPEED_UNIT_RPM]
    load: int  # signed present load [units of LOAD_UNIT]
    moving: bool  # the Moving register (46)


def read_motion(bus, servo_id: int) -> Sample:
    """One servo's present position, speed, load and Moving, in one READ (addresses 36-46)."""
    position, speed, load, moving = bus.read_span(
        servo_id, (CT.PRESENT_POSITION, CT.PRESENT_SPEED, CT.PRESENT_LOAD, CT.MOVING)
    )
    return Sample(position, signed_from_register(speed), signed_from_register(load), bool(moving))


def still(samples) -> bool:
    """True if every servo of one reading is still: Moving = 0 and ``|speed| <= STILL_SPEED``."""
    return all(not s.moving and abs(s.speed) <= STILL_SPEED for s in samples)


def wait_until_still(read, timeout: float, window: float = STILL_WINDOW):
    """Poll ``read()`` until every servo is still, or ``timeout`` [s] passes.

    Still, as a servo engineer means it: the last ``MIN_READINGS`` (or more) readings in a row
    say Moving = 0 and present speed ~0 on every servo, and the same position [ticks] on each,
    and they span at least ``window`` [s], each reading timestamped after it returned. A host
    that stalls between two polls leaves too few readings in the window, so it cannot pass for
    a stop; and a joint creeping below the speed register's resolution (2 units are about 4.6
    ticks a second at the horn: a gravity-loaded joint settling into its compliance) shows as a
    position that changes, which starts the run again.

    Args:
        read: a callable returning one ``Sample`` per servo.
        timeout: give up after this long [s].
        window: the span [s] the still readings must cover.

    Returns:
        ``(samples, is_still)``: the last reading, and False if the timeout ended the wait.
    """
    start = time.monotonic()
    run: list[float] = []  # times of the readings in the present run of still ones
    first = None  # the positions [ticks] at the run's first reading
    while True:
        samples = read()
        now = time.monotonic()
        here = [s.position for s in samples]
        if not still(samples):
            run, first = [], None
        elif not run or here != first:  # a new run: the first still reading, or a creep
            run, first = [now], here
        else:
            run.append(now)
        if len(run) >= MIN_READINGS and run[-1] - run[0] >= window:
            return samples, True
        if now - start >= timeout:
            return samples, False
        time.sleep(_POLL)
