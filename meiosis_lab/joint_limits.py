"""The one joint-limit check and its one message (report 4.3.6.a).

Every place that refuses a joint angle outside its limits, a configuration (``check_joint_limits``,
``SimArm.move_joints``), a sample of a timed path (``arm.check_path``, the trajectories) or a
servo goal (``RealArm``), refuses it here, before anything moves, with one message::

    joint 3: -10.00 deg at t = 0.400 s is outside its limits -150.6 to -19.3 deg by 9.30 deg;
    nothing moved (sample 40, report 4.3.6.a).

An angle within ``TOLERANCE`` outside a limit counts as inside: the closed-form IK puts a
solution found just past a limit on it, and a float's rounding must not refuse it.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from .errors import JointLimitError

__all__ = ["TOLERANCE", "limit_excess", "limit_message", "check_within"]

TOLERANCE = 1e-9  # [rad] how far past a limit an angle still counts as inside it


def limit_excess(q, limits) -> np.ndarray:
    """How far each joint of ``q`` [rad] (..., n) is outside its ``limits`` [rad] (n, 2) [rad]
    (0 inside)."""
    q, limits = np.asarray(q, dtype=float), np.asarray(limits, dtype=float)
    return np.maximum(limits[:, 0] - q, 0.0) + np.maximum(q - limits[:, 1], 0.0)


def limit_message(joint: str, value: float, lo: float, hi: float, at: str = "", where: str = "") -> str:
    """The kit's one message for ``joint`` at ``value`` [rad] outside ``lo..hi`` [rad].

    Args:
        joint: the joint as people read it (``"joint 3"``).
        at: when, for a path (``" at t = 0.400 s"``). where: which sample or configuration
            (``"sample 40"``), put before the report's section.
    """
    over = max(lo - value, value - hi, 0.0)
    return (
        f"{joint}: {math.degrees(value):.2f} deg{at} is outside its limits "
        f"{math.degrees(lo):.1f} to {math.degrees(hi):.1f} deg by {math.degrees(over):.2f} "
        f"deg; nothing moved ({where + ', ' if where else ''}report 4.3.6.a)."
    )


def check_within(q, limits, describe=None, hint: str | Callable[[], str] = "") -> np.ndarray:
    """``q`` [rad] (..., 6) if every joint is inside ``limits`` [rad] (6, 2), else
    ``JointLimitError`` (``limit_message``) naming, in the configuration (or path sample)
    farthest outside, the first joint outside.

    Args:
        describe: ``index -> (at, where)`` texts for the offending element's index (a tuple
            of the leading axes); default: the configuration's index for a batch.
        hint: a closing sentence (a unit slip's hint, ``checks.degrees_hint``), or a callable
            that makes it (called only to refuse).
    """
    q = np.asarray(q, dtype=float)
    over = limit_excess(q, limits)
    if np.any(over > TOLERANCE):
        worst = over.max(axis=-1)  # the configuration farthest outside, its first joint outside
        lead = tuple(int(i) for i in np.unravel_index(int(np.argmax(worst)), worst.shape))
        j = int(np.argmax(over[lead] > TOLERANCE))
        index = lead + (j,)
        if describe is not None:
            at, where = describe(lead)
        else:
            at, where = "", (f"configuration {lead}" if lead else "")
        lo, hi = np.asarray(limits, dtype=float)[j]
        hint = hint() if callable(hint) else hint
        raise JointLimitError(
            limit_message(f"joint {j + 1}", float(q[index]), lo, hi, at, where) + (f" {hint}" if hint else "")
        )
    return q
