"""Compliance sag: where to aim a servo at rest that stopped short of its goal.

An AX-12A has no integral action: under a steady load it rests ``|load| x slope`` ticks short of
its goal past the compliance margin (the torque grows over ``slope`` ticks of error; e-manual,
compliance). ``RealArm`` corrects this after a move by aiming the servo past its goal by the
error that remains, round after round; ``sag_aims`` is one round.

A servo engineer's three rules bound it:

- only at rest, and past the goal only on the side its sustained load pushes to (the sag's own
  cause), never further than that load explains through the compliance curve; a servo resting
  off its goal with no load behind it sits in its friction band, and gets two ticks at most;
- never on a servo near its torque limit, and never aimed so far past its goal that, once there,
  it would hold with more than ``DEMAND_CEILING`` of its torque (the error at which the
  compliance curve reaches that share, ``demand_ticks``): a servo held at its limit for a
  second shuts down with an overload alarm. A joint near its limit is left where it rests; the
  move's record names it and the arrival check reports it (``arrival.judge_arrival``), and
  ``RealArm`` refuses the poses it could not hold with a margin before anything moves
  (``holding``). (On its way back up a sagged servo may drive its full torque for a moment,
  as in any step; the path of the next move starts from its aim, not where it rests, so it is
  never dropped by its sag to lift the load again from a standstill: ``RealArm._aims``.)
"""

from __future__ import annotations

from .control_table import LOAD_UNIT
from .control_table import ControlTable as CT

__all__ = ["sag_aims", "demand_ticks", "COMPLIANCE_SLOPE", "NEAR_LIMIT", "DEMAND_CEILING"]

COMPLIANCE_SLOPE = 32  # [ticks] CW/CCW compliance slope RealArm leaves at its default
COMPLIANCE_MARGIN = 1  # [ticks] CW/CCW compliance margin RealArm leaves at its default
PUNCH = CT.PUNCH.default  # [1/1023 of the limit] the punch RealArm leaves at its default
NEAR_LIMIT = 0.93  # [fraction of the torque limit] a servo resting at this load is not corrected
DEMAND_CEILING = 0.95  # [fraction of the torque limit] the most a correction may ask of a servo
_SUSTAINED = 0.02  # [fraction of the torque limit] less load than this explains no sag


def demand_ticks(
    share: float, slope: float = COMPLIANCE_SLOPE, margin: float = COMPLIANCE_MARGIN, punch: float = PUNCH
) -> float:
    """The position error [ticks] at which the compliance curve drives ``share`` of the torque
    limit: the inverse of ``share = p + (1 - p)(|e| - margin) / slope``, ``p = punch / 1023``."""
    p = punch / 1023.0
    return margin + slope * max(0.0, share - p) / (1.0 - p)


def sag_aims(servos, goals, aims, samples, slope: float = COMPLIANCE_SLOPE) -> dict:
    """One round of sag correction: the new aims [ticks] of the servos that need one.

    A servo at rest that reads a tick or more off its goal is aimed past the goal by its
    remaining error, added to its present aim (integrating the error over the rounds). The
    over-aim never passes what the servo's load explains through its compliance,
    ``|load| x slope + margin + 1`` ticks on the side the load pushes to (``margin + 1`` on the
    other side, and on both without a load), nor ``demand_ticks(DEMAND_CEILING)``, nor the
    joint's limits; and a servo loaded to ``NEAR_LIMIT`` or more keeps its aim.

    Args:
        servos: each servo's ``ServoJoint`` (its tick limits).
        goals: the goals [ticks].
        aims: the goal registers as they are now [ticks] (the goals, or an earlier round's aims).
        samples: each servo's ``motion.Sample`` at rest.
        slope: the compliance slope [ticks].

    Returns:
        {position in the lists: new aim [ticks]} for the aims that change.
    """
    changed = {}
    reach = demand_ticks(DEMAND_CEILING, slope)  # [ticks] past the goal
    for n, (servo, g, s) in enumerate(zip(servos, goals, samples)):
        off = g - s.position  # [ticks] + when the goal lies CCW (ticks grow CCW)
        load = s.load * LOAD_UNIT  # [fraction of the limit] + when the servo pushes CCW
        if abs(off) < 1 or abs(load) >= NEAR_LIMIT:
            continue
        # past the goal on the side the load pushes: by what the load explains; else two ticks
        least = COMPLIANCE_MARGIN + 1  # [ticks]
        explained = abs(load) * slope + least if abs(load) >= _SUSTAINED else least
        below, above = (least, min(explained, reach)) if load > 0 else (min(explained, reach), least)
        lo, hi = servo.tick_limits()
        aim = min(max(aims[n] + off, g - below), g + above)
        aim = int(round(min(max(aim, lo), hi)))
        if aim != aims[n]:
            changed[n] = aim
    return changed
