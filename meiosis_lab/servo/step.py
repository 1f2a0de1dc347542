"""Step-response analysis of one servo (report 5.13, eq. 8), from measured samples.

For ``theta'' + 2 zeta omega_n theta' + omega_n^2 theta = omega_n^2 theta_d`` and a step of size
``A = theta_ss - theta_0`` at ``t_0``::

    %OS   = 100 (theta_max - theta_ss) / (theta_ss - theta_0)
    zeta  = -ln(%OS/100) / sqrt(pi^2 + ln^2(%OS/100))
    w_n   = pi / (T_p sqrt(1 - zeta^2))

The report divides by ``theta_ss`` alone, which assumes the step starts at 0: here the step's
size is used, so a step from any start works. ``T_p`` is counted from the step, not from 0.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..checks import as_array, as_number
from ..errors import InputError
from .samples import DataError, check_samples

__all__ = ["StepMetrics", "step_metrics", "step_response", "zeta_from_overshoot", "overshoot_from_zeta"]


@dataclasses.dataclass(frozen=True)
class StepMetrics:
    """What a step response shows (eq. 8).

    Attributes:
        overshoot: percent overshoot [%]. peak_time: T_p [s] after the step.
        settling_time: time [s] after the step to stay within 2 % of the step.
        zeta: damping ratio [-]. wn: natural frequency [rad/s].
        start, final, peak: theta_0, theta_ss, theta_max [rad]. t0: step time [s].
    """

    overshoot: float
    peak_time: float
    settling_time: float
    zeta: float
    wn: float
    start: float
    final: float
    peak: float
    t0: float


def zeta_from_overshoot(percent: float) -> float:
    """Damping ratio of a second-order step with ``percent`` overshoot [%], 0 < % < 100."""
    percent = as_number("percent", percent, "a percent overshoot [%]", 0.0, 100.0, above=True)
    if percent == 100.0:
        raise InputError(
            "percent must be below 100 %: 100 % overshoot means zeta = 0, an "
            "undamped oscillation that never settles; got 100."
        )
    x = math.log(percent / 100.0)
    return -x / math.sqrt(math.pi**2 + x * x)


def overshoot_from_zeta(zeta: float) -> float:
    """Percent overshoot [%] of an underdamped (0 <= zeta < 1) second-order step."""
    zeta = as_number("zeta", zeta, "a damping ratio [-] of an underdamped step", 0.0, 1.0)
    if zeta == 1.0:
        raise InputError("zeta must be below 1: a critically damped step (zeta = 1) has no overshoot; got 1.")
    return 100.0 * math.exp(-math.pi * zeta / math.sqrt(1.0 - zeta * zeta))


def step_response(
    t, zeta: float, wn: float, start: float = 0.0, final: float = 1.0, t0: float = 0.0
) -> np.ndarray:
    """The exact step response [rad] of the second-order system at times ``t`` [s].

    ``theta = theta_0 + A (1 - e^{-zeta w t}(cos w_d t + zeta / sqrt(1 - zeta^2) sin w_d t))``
    for ``zeta < 1``, ``w_d = w_n sqrt(1 - zeta^2)``; the critically and over-damped forms
    otherwise. Before ``t0`` it is ``start``.
    """
    t = as_array("t", t, None, "times [s]")
    zeta = as_number("zeta", zeta, "a damping ratio [-]", 0.0, 1e3)
    wn = as_number("wn", wn, "a natural frequency [rad/s]", 0.0, 1e6, above=True)
    start = as_number("start", start, "a start position [rad]")
    final = as_number("final", final, "a final position [rad]")
    t0 = as_number("t0", t0, "the step time [s]")
    s = np.maximum(t - t0, 0.0)
    if zeta < 1 - 1e-9:
        wd = wn * math.sqrt(1 - zeta * zeta)
        shape = np.exp(-zeta * wn * s) * (np.cos(wd * s) + zeta * wn / wd * np.sin(wd * s))
    elif zeta <= 1 + 1e-9:
        shape = np.exp(-wn * s) * (1 + wn * s)
    else:
        r = wn * math.sqrt(zeta * zeta - 1)
        p1, p2 = -zeta * wn + r, -zeta * wn - r
        shape = (p1 * np.exp(p2 * s) - p2 * np.exp(p1 * s)) / (p1 - p2)
    return start + (final - start) * (1.0 - shape)


def _step_time(t, goal):
    if goal is None:
        return 0, t[0]
    jumps = np.flatnonzero(np.abs(np.diff(goal)) > 0)
    if jumps.size == 0:
        return 0, t[0]
    return int(jumps[0]) + 1, t[jumps[0] + 1]


def _peak(t, y, sign):
    """Time of the first maximum of ``sign * y``: the middle of a quantised plateau, or the
    vertex of the parabola through the three samples around an isolated maximum."""
    z = sign * y
    top = int(np.argmax(z))
    last = top
    while last + 1 < len(z) and z[last + 1] == z[top]:
        last += 1
    if last > top or top == 0 or top == len(z) - 1:
        return 0.5 * (t[top] + t[last]), z[top]
    (ta, tb, tc), (za, zb, zc) = t[top - 1 : top + 2], z[top - 1 : top + 2]
    den = (ta - tb) * (ta - tc) * (tb - tc)
    A = (tc * (zb - za) + tb * (za - zc) + ta * (zc - zb)) / den
    B = (tc**2 * (za - zb) + tb**2 * (zc - za) + ta**2 * (zb - zc)) / den
    vertex = -B / (2 * A) if A < 0 else tb
    return vertex, zb


def step_metrics(t, position, goal=None, tail: float = 0.1) -> StepMetrics:
    """Percent overshoot, peak time, settling time, zeta and omega_n of one step (eq. 8).

    Args:
        t: sample times [s], strictly increasing, shape (n,).
        position: measured position [rad], shape (n,).
        goal: commanded position [rad], shape (n,); the step is where it first changes
            (None: the step is at ``t[0]``).
        tail: fraction of the samples at the end averaged for ``theta_ss``.

    Raises:
        DataError: too few samples, NaN, unsorted time, no step, unsettled tail, or no
            overshoot (then zeta >= 1 and eq. 8 cannot be used: fit the response instead).
    """
    tail = as_number("tail", tail, "a fraction of the samples", 0.0, 0.5, above=True)
    if goal is None:
        t, position = check_samples(t, position)
    else:
        t, position, goal = check_samples(t, position, goal)
    k0, t0 = _step_time(t, goal)
    start = float(position[max(k0 - 1, 0)]) if k0 else float(position[0])
    n_tail = max(3, int(tail * len(t)))
    final = float(np.mean(position[-n_tail:]))
    size = final - start
    if abs(size) < 1e-12 or np.ptp(position[-n_tail:]) > 0.1 * abs(size):
        raise DataError(
            f"no settled step: the response moves {size:.3g} rad and its last "
            f"{n_tail} samples still spread {np.ptp(position[-n_tail:]):.3g} rad; "
            f"record until it settles."
        )
    sign = math.copysign(1.0, size)
    tp, zmax = _peak(t[k0:], position[k0:], sign)
    peak = sign * zmax
    overshoot = 100.0 * (peak - final) / size
    if overshoot <= max(0.1, 100.0 * np.ptp(position[-n_tail:]) / abs(size)):
        raise DataError(
            f"the response has no overshoot (peak {peak:.4g} rad, final "
            f"{final:.4g} rad, {overshoot:.2g} % is within the tail's noise): "
            f"zeta >= 1 or too noisy; eq. 8 needs an underdamped step."
        )
    zeta = zeta_from_overshoot(overshoot)
    outside = np.flatnonzero(np.abs(position - final) > 0.02 * abs(size))
    settle = t[min(outside[-1] + 1, len(t) - 1)] - t0 if outside.size else 0.0
    return StepMetrics(
        overshoot=overshoot,
        peak_time=tp - t0,
        settling_time=float(settle),
        zeta=zeta,
        wn=math.pi / ((tp - t0) * math.sqrt(1 - zeta**2)),
        start=start,
        final=final,
        peak=peak,
        t0=float(t0),
    )
