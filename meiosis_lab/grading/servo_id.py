"""Checks of the servo-identification assignment (lab 07, report 5.13, eqs 8-10):
``percent_overshoot``, ``zeta_from_overshoot``, ``natural_frequency``, ``alpha_beta``,
``identify_servo``.

The references are the kit's ``meiosis_lab.servo``: ``step_metrics`` (eq. 8 from samples),
``zeta_from_overshoot`` and ``identify`` (the least squares of eq. 10 over several loads). Step
responses are the exact second-order ones of ``step_response``, sampled until they settle.
"""

from __future__ import annotations

import math

import numpy as np

from .core import Failure, as_array, check, fmt, judge_number

__all__ = [
    "check_percent_overshoot",
    "check_zeta_from_overshoot",
    "check_natural_frequency",
    "check_alpha_beta",
    "check_identify_servo",
]

REL_TOL = 1e-6
ATOL = 1e-9  # in the output's unit: room for round-off near zero
OVERSHOOT_TOL = 1e-4  # relative: the last sample instead of the tail's mean is close enough


def _servo():
    """``meiosis_lab.servo``, imported when a check runs (it pulls in SciPy's optimiser)."""
    from .. import servo

    return servo


def _close(value, expected, rel: float = REL_TOL) -> bool:
    return abs(value - expected) <= max(ATOL, rel * abs(expected))


def _steps(rng, n=5):
    """(t [s], position [rad]): underdamped steps sampled for 12 time constants."""
    cases = []
    for _ in range(n):
        zeta, wn = rng.uniform(0.15, 0.7), rng.uniform(8.0, 40.0)
        start, size = rng.uniform(-1.0, 1.0), rng.uniform(0.2, 1.5)
        t = np.linspace(0.0, 12.0 / (zeta * wn), int(rng.integers(150, 400)))
        cases.append((t, _servo().step_response(t, zeta, wn, start, start + size)))
    return cases


@check(2, _steps)
def check_percent_overshoot(args, output):
    t, position = args
    m = _servo().step_metrics(t, position)
    judge_number(
        output,
        m.overshoot,
        "percent_overshoot",
        f"wrong overshoot for a step from {m.start:.4f} to {m.final:.4f} rad peaking at "
        f"{m.peak:.4f} rad ({len(t)} samples)",
        rel=OVERSHOOT_TOL,
        atol=ATOL,
        unit=" %",
    )


def _percents(rng, n=6):
    return [(float(p),) for p in [50.0, 5.0, *rng.uniform(1.0, 80.0, n)]]


@check(1, _percents)
def check_zeta_from_overshoot(args, output):
    (percent,) = args
    judge_number(
        output,
        _servo().zeta_from_overshoot(percent),
        f"zeta_from_overshoot({percent:.4g})",
        f"wrong damping ratio for {percent:.4g} % overshoot",
        rel=REL_TOL,
        atol=ATOL,
    )


def _peaks(rng, n=6):
    return [(float(tp), float(z)) for tp, z in zip(rng.uniform(0.05, 0.5, n), rng.uniform(0.1, 0.9, n))]


def natural_frequency_reference(peak_time, zeta):
    """omega_n [rad/s] of eq. 8, as ``step_metrics`` computes it from T_p [s] and zeta."""
    return math.pi / (peak_time * math.sqrt(1 - zeta**2))


@check(1, _peaks)
def check_natural_frequency(args, output):
    tp, zeta = args
    judge_number(
        output,
        natural_frequency_reference(tp, zeta),
        f"natural_frequency({tp:.4g}, {zeta:.4g})",
        f"wrong natural frequency for T_p = {tp:.4g} s, zeta = {zeta:.4g}",
        rel=REL_TOL,
        atol=ATOL,
        unit=" rad/s",
    )


def _zeta_wn(rng, n=6):
    return [(float(z), float(w)) for z, w in zip(rng.uniform(0.1, 0.9, n), rng.uniform(5.0, 50.0, n))]


@check(1, _zeta_wn)
def check_alpha_beta(args, output):
    zeta, wn = args
    expected = np.array([2 * zeta * wn, wn**2])
    value = as_array(output, (2,), f"alpha_beta({zeta:.4g}, {wn:.4g})")
    if not all(_close(v, e) for v, e in zip(value, expected)):
        raise Failure(
            f"wrong (alpha, beta) for zeta = {zeta:.4g}, w_n = {wn:.4g} rad/s: got "
            f"{fmt(value)}, expected {fmt(expected)}"
        )


def _experiments(rng, n=5):
    """(loads [kg m^2], pairs (M, 2)): eq. 9 of a random servo, measured with 2 % noise."""
    cases = []
    for _ in range(n):
        a, c, k = rng.uniform(0.003, 0.02), rng.uniform(0.1, 1.0), rng.uniform(1.0, 10.0)
        loads = np.sort(rng.choice(np.linspace(0.0, 0.05, 11), int(rng.integers(3, 7)), replace=False))
        pairs = np.column_stack([c / (a + loads), k / (a + loads)])
        cases.append((loads, pairs * (1 + rng.normal(0.0, 0.02, pairs.shape))))
    return cases


@check(3, _experiments)
def check_identify_servo(args, output):
    loads, pairs = args
    expected = _servo().identify(loads, [tuple(p) for p in pairs]).x
    value = as_array(output, (3,), "identify_servo")
    if not all(_close(v, e) for v, e in zip(value, expected)):
        raise Failure(
            f"wrong (a, c, k) for loads {fmt(loads * 1e3)} g m^2: got {fmt(value * [1e3, 1, 1])}, "
            f"expected {fmt(expected * [1e3, 1, 1])} (a in g m^2, c in N m s/rad, k in N m/rad)"
        )
