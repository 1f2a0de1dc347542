"""What the servos can hold along a move, and how fast they may lift it.

Two limits of a position servo without integral action, checked before ``RealArm`` sends a byte:

- **Holding.** At rest a servo under a static load ``L`` (a share of its stall torque) rests
  ``L x slope`` ticks short of its aim, and the sag correction (``sag``) must ask up to
  ``sag.DEMAND_CEILING`` of its torque to bring it back. A pose that needs more than
  ``HOLD_FRACTION`` of a servo's stall torque cannot be reached that way: it is refused, with
  the joint, the torque needed and the torque available (``arm.check_holdable``). The check runs
  at samples along the move's joint path (a straight line in joint space, the quintic's shape),
  not only at its end, since a joint may pass through a heavier pose on its way.
- **Lifting.** A DC motor's torque falls with its speed, from the stall torque at rest to zero at
  the no-load speed. A servo that lifts a load ``L`` has ``1 - L`` of its no-load speed left, so a
  move without a duration is planned slow enough that each servo's peak stays on that line, with
  ``LIFT_MARGIN`` of its torque to accelerate (``lift_speeds``). A servo pinned at its limit for a
  second shuts down with an overload alarm (e-manual, alarm LED).
"""

from __future__ import annotations

import numpy as np

from ...arm import available_torque, check_holdable, holding_torque
from ...motion_profile import shortest_duration

__all__ = [
    "HOLD_FRACTION",
    "LIFT_MARGIN",
    "path_samples",
    "path_loads",
    "check_path",
    "lift_speeds",
    "checked_duration",
]

HOLD_FRACTION = 0.85  # of the stall torque a pose may need: the sag correction needs the rest
LIFT_MARGIN = 0.1  # of the stall torque kept free to accelerate while lifting
_SLOWEST = 0.1  # a lifting servo keeps at least this share of the speed limit
_SAMPLES = 9  # poses checked along a move's joint path, its ends included


def path_samples(q0, q1, n: int = _SAMPLES) -> np.ndarray:
    """``n`` poses [rad] (n, 6) evenly along the joint-space line from ``q0`` to ``q1`` [rad]."""
    s = np.linspace(0.0, 1.0, n)[:, None]
    return (1.0 - s) * np.asarray(q0, float) + s * np.asarray(q1, float)


def path_loads(q0, q1, model, payload: float = 0.0) -> np.ndarray:
    """The largest static torque each joint needs along the move from ``q0`` to ``q1`` [rad], as
    a share of its servo's stall torque through its reduction (6,)."""
    need = np.abs(holding_torque(path_samples(q0, q1), model, payload))
    return need.max(axis=0) / available_torque(model)


def check_path(q0, q1, model, payload: float = 0.0) -> None:
    """``TorqueLimitError`` (naming the joint, the torque needed and available) if a pose along
    the move from ``q0`` to ``q1`` [rad] needs more than ``HOLD_FRACTION`` of a stall torque."""
    for q in path_samples(q0, q1)[::-1]:  # the goal first: its message is the one that helps
        check_holdable(q, model, payload, HOLD_FRACTION)


def lift_speeds(limit: float, no_load: float, loads) -> np.ndarray:
    """Each servo's speed limit [rad/s at the horn] (n,): ``limit`` [rad/s], or less where the
    torque-speed line leaves less, ``no_load x (1 - load - LIFT_MARGIN)`` (``no_load`` the
    AX-12A's no-load speed [rad/s]; ``loads`` shares of the stall torque (n,)), and at least
    ``_SLOWEST x limit``."""
    line = no_load * (1.0 - np.asarray(loads, float) - LIFT_MARGIN)
    return np.clip(line, _SLOWEST * limit, limit)


def checked_duration(here, q, travel, duration: float | None, arm) -> float | None:
    """The duration [s] of ``arm``'s move from ``here`` to ``q`` [rad] (6,), after checking the
    poses along it (``check_path``, with ``arm.payload``): ``duration`` if given, else the
    shortest in which each servo's travel ``travel`` [rad at the horn] keeps to its
    ``lift_speeds`` (under ``arm.speed_limit`` [rad/s])."""
    model = arm.model
    check_path(here, q, model, arm.payload)
    if duration is not None:
        return duration
    loads = path_loads(here, q, model, arm.payload)
    return shortest_duration(travel, lift_speeds(arm.speed_limit, float(model.ax12a["no_load_speed"]), loads))
