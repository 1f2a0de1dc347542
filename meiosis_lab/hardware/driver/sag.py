"""Compliance sag: where to aim a servo at rest that stopped short of its goal.

An AX-12A has no integral action: under a steady load it rests ``|load| x slope`` ticks short of
its goal past the compliance margin (the torque grows over ``slope`` ticks of error; e-manual,
compliance). ``RealArm`` corrects this after a move by aiming the servo past its goal by the
error that remains, round after round; ``sag_aims`` is one round.
"""

from __future__ import annotations

from .control_table import LOAD_UNIT

__all__ = ["sag_aims", "COMPLIANCE_SLOPE"]

COMPLIANCE_SLOPE = 32  # [ticks] CW/CCW compliance slope RealArm leaves at its default


def sag_aims(servos, goals, aims, samples, slope: float = COMPLIANCE_SLOPE) -> dict:
    """One round of sag correction: the new aims [ticks] of the servos that need one.

    A servo at rest that reads a tick or more off its goal is aimed past the goal by its
    remaining error, added to its present aim (integrating the error over the rounds). The
    over-aim never passes what the servo's load explains through its compliance,
    ``|load| x slope + margin + 1`` ticks (margin 1, the default), nor the joint's limits.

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
    for n, (servo, g, s) in enumerate(zip(servos, goals, samples)):
        if abs(g - s.position) >= 1:
            cap = abs(s.load) * LOAD_UNIT * slope + 1 + 1  # [ticks]
            lo, hi = servo.tick_limits()
            aim = min(max(aims[n] + g - s.position, g - cap), g + cap)
            aim = int(round(min(max(aim, lo), hi)))
            if aim != aims[n]:
                changed[n] = aim
    return changed
