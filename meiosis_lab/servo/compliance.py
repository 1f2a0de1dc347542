"""The AX-12A's own position controller: compliance margin, slope and punch (no PID).

The servo drives its motor with a torque (PWM duty) that depends on the position error
``e = goal - present`` in ticks (control table 26-29 and 48; ROBOTIS e-manual, "compliance")::

    |e| <= margin:   tau = 0                                   (dead band)
    |e| >  margin:   tau = sign(e) tau_max min(1, p + (1 - p) (|e| - margin) / slope)

with ``p = punch / 1023`` the least torque it applies outside the margin and ``slope`` the
ticks over which the torque ramps up to ``tau_max`` (the torque limit, 1023 = stall torque).
This is the piecewise-linear reading of the e-manual's chart. Near the goal it is, on
average, the proportional gain ``kp = tau_max / (slope * resolution)`` [N m/rad] that the
model uses (README "kp"), with a dead band of ``margin`` ticks and a kick of ``punch``.
"""

from __future__ import annotations

import numpy as np

from ..checks import as_array, as_number
from ..errors import InputError

__all__ = ["compliance_torque", "compliance_kp", "compliance_ramp"]


def _check(margin, slope, punch):
    """margin, slope, punch as numbers, or ``InputError`` naming the control table's range."""
    values = [
        as_number(n, v, f"a compliance {n}")
        for n, v in (("margin", margin), ("slope", slope), ("punch", punch))
    ]
    margin, slope, punch = values
    if not (0 <= margin <= 254 and 1 <= slope <= 254 and 0 <= punch <= 1023):
        raise InputError(
            f"compliance margin {margin} (0-254 ticks), slope {slope} (1-254 "
            f"ticks) and punch {punch} (0-1023) are outside the control table's "
            f"ranges (addresses 26-29, 48)."
        )
    return values


def _positive(name, value, expects):
    return as_number(name, value, expects, 0.0, above=True)


def compliance_torque(
    error_ticks,
    stall_torque: float,
    margin: float = 1,
    slope: float = 32,
    punch: float = 32,
    torque_limit: float = 1023,
):
    """Torque [N m] at the horn for a position error ``goal - present`` [ticks] (array or float).

    Args:
        error_ticks: position error [ticks], any shape.
        stall_torque: the servo's stall torque [N m] (model ``ax12a_stall_torque``).
        margin: compliance margin [ticks] (address 26/27, default 1).
        slope: compliance slope [ticks] (address 28/29, default 32).
        punch: least drive outside the margin, of 1023 (address 48, default 32).
        torque_limit: torque limit, of 1023 (address 34).

    Returns:
        Torque [N m], the sign of the error, ``|tau| <= stall_torque * torque_limit / 1023``.
    """
    margin, slope, punch = _check(margin, slope, punch)
    e = as_array("error_ticks", error_ticks, None, "position errors [ticks]")
    stall_torque = _positive("stall_torque", stall_torque, "a stall torque [N m]")
    torque_limit = as_number("torque_limit", torque_limit, "a torque limit of 1023", 0, 1023)
    tau_max = stall_torque * torque_limit / 1023.0
    return np.sign(e) * tau_max * compliance_ramp(np.abs(e), margin, slope, punch)


def compliance_ramp(error, margin, slope, punch):
    """Share of ``tau_max`` the servo drives at a position error's size ``|e|`` [ticks].

    The unchecked core of ``compliance_torque`` for callers that checked their registers once
    (the emulator, every physics step); every argument may be an array of the same shape.
    Returns 0 inside the margin, else ``min(1, p + (1 - p) (|e| - margin) / slope)``.
    """
    p = np.asarray(punch) / 1023.0
    ramp = np.minimum(1.0, p + (1.0 - p) * (error - margin) / slope)
    return np.where(error > margin, ramp, 0.0)


def compliance_kp(stall_torque: float, resolution: float, slope: float = 32) -> float:
    """Proportional gain [N m/rad] at the horn equivalent to a compliance slope [ticks].

    ``kp = tau_stall / (slope * resolution)``; ``resolution`` [rad/tick].
    """
    slope = _check(0, slope, 0)[1]
    stall_torque = _positive("stall_torque", stall_torque, "a stall torque [N m]")
    resolution = as_number("resolution", resolution, "an encoder resolution [rad/tick]", 1e-9, 1.0)
    return stall_torque / (slope * resolution)
