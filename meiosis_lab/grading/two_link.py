"""Checks of the high-school two-link assignments (labs 01a and 03a): forward and inverse
kinematics of a two-link arm by trigonometry, and the MEIOSIS arm's shoulder and elbow.

These assignments work at the human boundary: lengths in millimetres and angles in degrees, as
a student reads them off a drawing. The shoulder angle ``s`` is measured from the x axis, the
elbow angle ``e`` from the upper arm (counter-clockwise positive)::

    elbow = a (cos s, sin s)        hand = elbow + b (cos(s + e), sin(s + e))

For the MEIOSIS arm the plane is its vertical plane at q1 = 0 (reach along +y, height z), the
upper arm is l2, the forearm l3 + l4 (to the wrist centre), and the kit's q2 and q3 are exactly
``s`` and ``e`` (T2 = T1 Rx(q2), T3 = T2 Rx(q3), links along y). Each check gives part of its
points where part of the answer is right (``Partial``), with a reason and a hint.
"""

from __future__ import annotations

import numpy as np

from .. import kinematics as reference
from ..model import default_model
from .core import Failure, Partial, as_array, check, fmt

__all__ = [
    "check_elbow_point",
    "check_hand_point",
    "check_wrist_in_plane",
    "check_reach_ring",
    "check_two_link_ik",
    "check_can_reach",
    "check_shoulder_elbow",
    "hand_reference",
    "wrist_reference",
]

TOL = 1e-6  # [mm] and [deg]


def hand_reference(s, e, a, b) -> np.ndarray:
    """Hand point (2,) [mm] of a two-link arm: shoulder ``s`` and elbow ``e`` [deg], links [mm]."""
    s, e = np.radians(s), np.radians(e)
    return np.array([a * np.cos(s) + b * np.cos(s + e), a * np.sin(s) + b * np.sin(s + e)])


def wrist_reference(q2, q3) -> np.ndarray:
    """The MEIOSIS wrist centre (reach along y, height z) [mm] at q1 = 0 and q2, q3 [deg]."""
    r5 = reference.fk_frames(np.radians([0.0, q2, q3, 0.0, 0.0, 0.0]))[0][4]
    return np.array([r5[1], r5[2]]) * 1e3


def _lengths():
    L = default_model().lengths
    return L["l2"] * 1e3, (L["l3"] + L["l4"]) * 1e3, (L["lb"] + L["l1"]) * 1e3  # [mm]


def _judge_xy(name, where, got, expected, points, mistakes=()):
    """Full marks, a ``Partial`` for one coordinate right, or a ``Failure`` naming a known slip.

    ``mistakes`` are ``(what a slip gives (2,), hint)``: an answer equal to one of them earns 0
    with that hint.
    """
    xy = as_array(got, (2,), f"{name} for {where}")
    right = np.abs(xy - expected) <= TOL
    if right.all():
        return
    for wrong, hint in mistakes:
        if np.allclose(xy, wrong, atol=TOL):
            raise Failure(
                f"wrong point for {where}: got {fmt(xy)}, expected {fmt(expected)} (mm). Hint: {hint}"
            )
    if right.any():
        good, bad = ("x", "y") if right[0] else ("y", "x")
        raise Partial(
            f"{good} is right but {bad} is wrong for {where}: got {fmt(xy)}, expected "
            f"{fmt(expected)} (mm). Hint: {bad} uses {'sin' if bad == 'y' else 'cos'}, "
            f"like {good} uses {'cos' if good == 'x' else 'sin'}",
            points // 2,
        )
    raise Failure(f"wrong point for {where}: got {fmt(xy)}, expected {fmt(expected)} (mm)")


def _arms(rng, n=5):
    """(shoulder, elbow [deg], a, b [mm]): one easy case, then random ones."""
    cases = [(30.0, 45.0, 250.0, 280.0)]
    for _ in range(n):
        s, e = rng.uniform(-180, 180), rng.uniform(-170, 170)
        cases.append((float(s), float(e), float(rng.uniform(50, 300)), float(rng.uniform(50, 300))))
    return cases


def _elbow_cases(rng):
    """(shoulder angle, upper arm length) of the arms of ``_arms``."""
    return [(s, a) for s, _, a, _ in _arms(rng)]


@check(2, _elbow_cases)
def check_elbow_point(args, output):
    s, a = args
    expected = a * np.array([np.cos(np.radians(s)), np.sin(np.radians(s))])
    radians_slip = a * np.array([np.cos(s), np.sin(s)])
    _judge_xy(
        "elbow_point",
        f"shoulder {s:.3f} deg, a = {a:.1f} mm",
        output,
        expected,
        2,
        [(radians_slip, "np.cos and np.sin take radians: convert with np.radians(shoulder)")],
    )


@check(3, _arms)
def check_hand_point(args, output):
    s, e, a, b = args
    sr, er = np.radians(s), np.radians(e)
    expected = hand_reference(s, e, a, b)
    absolute = a * np.array([np.cos(sr), np.sin(sr)]) + b * np.array([np.cos(er), np.sin(er)])
    slips = [
        (
            absolute,
            "the elbow angle is measured from the upper arm, so the forearm points at "
            "shoulder + elbow from the x axis",
        ),
        (
            hand_reference(np.degrees(s), np.degrees(e), a, b),
            "np.cos and np.sin take radians: use np.radians",
        ),
    ]
    _judge_xy(
        "hand_point",
        f"shoulder {s:.3f} deg, elbow {e:.3f} deg, a = {a:.1f}, b = {b:.1f} mm",
        output,
        expected,
        3,
        slips,
    )


def _planes(rng, n=5):
    """Kit angles (q2, q3) [deg]: the straight arm's neighbour first, then random ones in the limits."""
    limits = np.degrees(default_model().limits)
    cases = [(45.0, -90.0)]
    for _ in range(n):
        cases.append((float(rng.uniform(*limits[1])), float(rng.uniform(*limits[2]))))
    return cases


@check(3, _planes)
def check_wrist_in_plane(args, output):
    q2, q3 = args
    expected = wrist_reference(q2, q3)
    shoulder = _lengths()[2]
    where = f"q2 = {q2:.3f} deg, q3 = {q3:.3f} deg"
    xy = as_array(output, (2,), f"wrist_in_plane for {where}")
    if np.abs(xy[0] - expected[0]) <= TOL and abs(xy[1] + shoulder - expected[1]) <= TOL:
        raise Partial(
            f"the reach is right but the height is {shoulder:.1f} mm too low for {where}. "
            f"Hint: the shoulder's axis sits lb + l1 = {shoulder:.1f} mm above the table",
            2,
        )
    _judge_xy("wrist_in_plane", where, xy, expected, 3)


def _rings(rng, n=5):
    return [(250.0, 280.0)] + [(float(rng.uniform(50, 300)), float(rng.uniform(50, 300))) for _ in range(n)]


@check(2, _rings)
def check_reach_ring(args, output):
    a, b = args
    expected = np.array([abs(a - b), a + b])
    got = as_array(output, (2,), f"reach_ring for a = {a:.1f}, b = {b:.1f} mm")
    right = np.abs(got - expected) <= TOL
    where = f"a = {a:.1f} mm, b = {b:.1f} mm"
    if right.all():
        return
    if right[1]:
        raise Partial(
            f"the outer radius is right but the inner one is wrong for {where}: got "
            f"{got[0]:.3f}, expected {expected[0]:.3f} mm. Hint: folded back, the hand is "
            f"as far from the shoulder as the two lengths differ (use abs)",
            1,
        )
    if right[0]:
        raise Partial(
            f"the inner radius is right but the outer one is wrong for {where}: got "
            f"{got[1]:.3f}, expected {expected[1]:.3f} mm. Hint: stretched out straight",
            1,
        )
    raise Failure(f"wrong ring for {where}: got {fmt(got)}, expected {fmt(expected)} (mm)")


def _targets(rng, n=5):
    """Reachable hand points (x, y, a, b) [mm], made by the reference FK (elbow never straight)."""
    cases: list[tuple[float, ...]] = [(300.0, 200.0, 250.0, 280.0)]
    for s, e, a, b in _arms(rng, n)[1:]:
        e = np.sign(e) * max(abs(e), 5.0)
        cases.append((*map(float, hand_reference(s, e, a, b)), a, b))
    return cases


def _branch_reaches(row, x, y, a, b) -> bool:
    return bool(np.all(np.abs(hand_reference(row[0], row[1], a, b) - [x, y]) <= 1e-5))


@check(4, _targets)
def check_two_link_ik(args, output):
    x, y, a, b = args
    where = f"the point ({x:.3f}, {y:.3f}) mm with a = {a:.1f}, b = {b:.1f} mm"
    rows = as_array(output, (2, 2), f"two_link_ik for {where}")
    good = [_branch_reaches(row, x, y, a, b) for row in rows]
    if all(good) and np.sign(rows[0][1]) != np.sign(rows[1][1]):
        return
    if all(good):
        raise Partial(
            f"both rows are the same answer for {where}: {fmt(rows)} (deg). Hint: the elbow "
            f"can bend either way: elbow-up and elbow-down have elbow angles of opposite sign",
            2,
        )
    if any(good):
        raise Partial(
            f"one of the two answers is right for {where}: {fmt(rows)} (deg); the other does not "
            f"reach the point. Hint: for the second answer use -e, and the shoulder "
            f"atan2(y, x) - atan2(b sin(-e), a + b cos(-e))",
            2,
        )
    if all(_branch_reaches(np.degrees(row), x, y, a, b) for row in rows):
        raise Failure(
            f"the answers for {where} are in radians: {fmt(rows)}. Hint: return degrees (np.degrees)"
        )
    raise Failure(
        f"neither answer reaches {where}: got {fmt(rows)} (deg). Hint: the law of cosines gives "
        f"the elbow: x^2 + y^2 = a^2 + b^2 + 2ab cos(e)"
    )


def _reach_cases(rng, n=8):
    cases = [(600.0, 0.0, 250.0, 280.0), (100.0, 100.0, 250.0, 280.0)]
    for _ in range(n):
        a, b = rng.uniform(50, 300, 2)
        r, angle = rng.uniform(0, a + b + 100), rng.uniform(-np.pi, np.pi)
        if min(abs(r - abs(a - b)), abs(r - (a + b))) > 1.0:  # never on the rim, where rounding decides
            cases.append((float(r * np.cos(angle)), float(r * np.sin(angle)), float(a), float(b)))
    return cases


def _truth(output):
    """A yes or no answer as ``True``/``False`` for the result file, anything else as its text."""
    return bool(output) if isinstance(output, (bool, np.bool_, int)) else repr(output)[:80]


@check(1, _reach_cases, encode=_truth)
def check_can_reach(args, output):
    x, y, a, b = args
    expected = abs(a - b) <= np.hypot(x, y) <= a + b
    if not isinstance(output, (bool, np.bool_)) and output not in (0, 1):
        raise Failure(f"can_reach should return True or False, got {output!r}")
    if bool(output) != expected:
        raise Failure(
            f"wrong for the point ({x:.1f}, {y:.1f}) mm, {np.hypot(x, y):.1f} mm from the shoulder, "
            f"with a = {a:.1f}, b = {b:.1f} mm: got {bool(output)}, expected {expected}. Hint: "
            f"the hand reaches every distance from |a - b| to a + b"
        )


def _wrist_targets(rng, n=5):
    """Wrist-centre points (reach y, height z) [mm] that the kit's limits allow."""
    return [tuple(map(float, wrist_reference(q2, q3))) for q2, q3 in _planes(rng, n)]


@check(3, _wrist_targets)
def check_shoulder_elbow(args, output):
    y, z = args
    where = f"the wrist centre at reach {y:.3f} mm, height {z:.3f} mm"
    q2, q3 = as_array(output, (2,), f"shoulder_elbow for {where}")
    limits = np.degrees(default_model().limits)
    if np.all(np.abs(wrist_reference(q2, q3) - [y, z]) <= 1e-5):
        if limits[2][0] <= q3 <= limits[2][1]:
            return
        raise Partial(
            f"(q2, q3) = ({q2:.3f}, {q3:.3f}) deg reaches {where}, but q3 is outside its limits "
            f"{limits[2][0]:.1f} to {limits[2][1]:.1f} deg. Hint: the kit's elbow bends one way "
            f"only, q3 < 0: take the other answer",
            2,
        )
    a, b, h = _lengths()
    e = -np.degrees(np.arccos(np.clip((y**2 + (z - h) ** 2 - a**2 - b**2) / (2 * a * b), -1, 1)))
    if abs(q3 - e) <= 1e-5:
        raise Partial(
            f"q3 = {q3:.3f} deg is right but q2 = {q2:.3f} deg is wrong for {where}. Hint: measure "
            f"from the shoulder, {h:.1f} mm above the table: use z - {h:.1f}",
            1,
        )
    raise Failure(
        f"(q2, q3) = ({q2:.3f}, {q3:.3f}) deg does not reach {where}. Hint: the law of cosines "
        f"with the distance from the shoulder gives q3 (negative)"
    )
