"""The motion profile every move of the kit follows: the quintic, its peak ratio, its timing.

A move from ``q0`` to ``q1`` in ``T`` seconds follows ``q = q0 + s(t / T) (q1 - q0)`` with a
time scaling ``s`` that starts and ends at rest (report 5.7)::

    cubic    s = 3 tau^2 - 2 tau^3                  peak s' = 3/2,  peak |s''| = 6
    quintic  s = 10 tau^3 - 15 tau^4 + 6 tau^5      peak s' = 15/8, peak |s''| = 10 / sqrt(3)

The quintic also starts and ends with zero acceleration, so a lightly damped joint is not set
swinging by a sudden start or stop: ``SimArm``, ``RealArm``, the trajectories and the teach
pendant's waypoints all move along it. Its speed peaks at ``PEAK = 15/8`` times the mean
(``s'(1/2) = 30/16``), so a travel ``d`` [rad] in ``T`` [s] needs ``PEAK d / T`` at its
fastest, and the shortest duration within a speed limit ``v`` is ``PEAK d / v``
(``shortest_duration``); ``check_duration`` refuses a shorter one with the kit's one message.

This module is the one home of these formulas (``tests/test_one_source.py`` fails on a copy).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from .errors import SpeedLimitError

__all__ = [
    "PEAK",
    "PEAK_ACCEL",
    "quintic",
    "quintic_speed",
    "quintic_accel",
    "Scaling",
    "SCALINGS",
    "shortest_duration",
    "check_duration",
]

PEAK = 15 / 8  # peak / mean speed of the quintic: s'(1/2)
PEAK_ACCEL = 10 / math.sqrt(3)  # peak |s''| of the quintic, at tau = 1/2 -+ sqrt(3)/6


def quintic(tau):
    """Fraction of the way ``s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5`` at time fraction ``tau``
    (a number or an array, clipped to [0, 1]); a float for a float, an array for an array."""
    if isinstance(tau, (int, float)):  # one sample (the real arm's stream): plain Python
        u = min(max(float(tau), 0.0), 1.0)
        return u * u * u * (10 - 15 * u + 6 * u * u)
    u = np.clip(np.asarray(tau, dtype=float), 0.0, 1.0)
    return u**3 * (10 - 15 * u + 6 * u * u)


def quintic_speed(tau):
    """``s'(tau) = 30 tau^2 (1 - tau)^2`` [1 per unit tau], peak ``PEAK`` at 1/2."""
    u = np.asarray(tau, dtype=float)
    return 30 * u**2 * (1 - u) ** 2


def quintic_accel(tau):
    """``s''(tau) = 60 tau (1 - tau) (1 - 2 tau)``, peak magnitude ``PEAK_ACCEL``."""
    u = np.asarray(tau, dtype=float)
    return 60 * u * (1 - u) * (1 - 2 * u)


class Scaling(NamedTuple):
    """A time scaling: ``s``, ``s'``, ``s''`` on tau in [0, 1] and the peaks of ``|s'|``,
    ``|s''|``."""

    s: Callable
    speed: Callable
    accel: Callable
    peak_speed: float
    peak_accel: float


SCALINGS = {
    "cubic": Scaling(
        lambda u: 3 * u**2 - 2 * u**3, lambda u: 6 * u - 6 * u**2, lambda u: 6 - 12 * u, 1.5, 6.0
    ),
    "quintic": Scaling(quintic, quintic_speed, quintic_accel, PEAK, PEAK_ACCEL),
}


def shortest_duration(travel, speed) -> float:
    """The shortest quintic [s] in which no joint outruns its limit: ``max_j PEAK |d_j| / v_j``
    for travels ``d`` [rad] and speed limits ``v`` [rad/s] (one number or one each)."""
    need = PEAK * np.abs(np.asarray(travel, dtype=float)) / np.asarray(speed, dtype=float)
    return float(np.max(need, initial=0.0))


def check_duration(duration, travel, speed, names, what: str = "") -> float:
    """``duration`` [s] as a float if a quintic of the travels ``travel`` [rad] in it keeps
    every joint within ``speed`` [rad/s]; else ``SpeedLimitError``, the kit's one message,
    naming the joint (``names``), the speed it would need and the shortest duration.

    Args:
        duration: the wanted duration [s] (>= 0, finite).
        travel: each joint's travel [rad] (n,). speed: the limits [rad/s] (n,) or one number.
        names: the joints' names for the message (n,).
        what: where the speeds are measured, for the message (e.g. ``" at its servo"``).
    """
    if not (isinstance(duration, (int, float, np.number)) and math.isfinite(duration) and duration >= 0):
        raise SpeedLimitError(f"duration = {duration!r} s must be a number of seconds >= 0.")
    travel = np.abs(np.asarray(travel, dtype=float))
    speed = np.broadcast_to(np.asarray(speed, dtype=float), travel.shape)
    fastest = shortest_duration(travel, speed)
    if duration < fastest * (1 - 1e-9):
        j = int(np.argmax(travel / speed))
        raise SpeedLimitError(
            f"duration {duration:.3f} s is too short: {names[j]} would need "
            f"{PEAK * travel[j] / duration if duration else math.inf:.2f} rad/s{what}, over its "
            f"speed limit {speed[j]:.2f} rad/s; use duration >= {fastest:.3f} s or None; "
            f"nothing moved."
        )
    return float(duration)
