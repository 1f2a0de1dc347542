"""Checks of the writing assignment (lab 11, report 4.3.8): ``place_on_sheet``, ``azimuth``,
``marker_orientation``, ``tool_point``, ``stroke_time``.

The references are the kit's ``meiosis_lab.marker.writing``: letters from ``text_strokes`` placed as
``plan_writing`` places them, ``marker_orientation`` (marker down, turned with the azimuth) and the
tool point ``p = tip - R @ marker_tip`` that ``plan_writing`` hands to IK. Lengths are metres in
the functions and millimetres in the verdicts.
"""

from __future__ import annotations

import functools

import numpy as np

from ..marker import writing as reference
from ..model import default_model
from .core import Failure, as_array, check, fmt, judge_number, judge_points
from .rotations import judge_rotation

__all__ = [
    "check_place_on_sheet",
    "check_azimuth",
    "check_marker_orientation",
    "check_tool_point",
    "check_stroke_time",
]

TOL = 1e-9  # [m] and [rad]: the references are exact, this is room for rounding
LETTERS = "aegmorsBCGJOPRS235&"


@functools.lru_cache(maxsize=1)
def _sheet():
    return reference.Sheet.from_model()


def _tips(rng, n=6):
    """Marker-tip points on the sheet [m], the sheet's centre first."""
    sheet = _sheet()
    xy = sheet.centre[:2] + rng.uniform(-0.45, 0.45, (n, 2)) * sheet.size
    return [sheet.centre.copy()] + [np.array([x, y, sheet.centre[2]]) for x, y in xy]


def _where(p) -> str:
    return f"p = {fmt(p, 1000)} mm"


def _letters(rng, n=5):
    """(points (k, 2) of a letter of height 1, height [m], origin (2,) [m], z [m])."""
    sheet, cases = _sheet(), []
    for char in rng.choice(list(LETTERS), n):
        points = np.concatenate([p for p, _, _ in reference.text_strokes(str(char), 0.1)]) / 0.1
        origin = sheet.centre[:2] + rng.uniform(-0.08, 0.04, 2)
        cases.append((points, float(rng.uniform(0.01, 0.04)), origin, float(sheet.centre[2])))
    return cases


def place_reference(points, height, origin, z):
    """Tip points (k, 3) [m]: the letter scaled to ``height``, moved to ``origin``, at height ``z``."""
    return np.column_stack([np.asarray(points) * height + origin, np.full(len(points), z)])


@check(2, _letters)
def check_place_on_sheet(args, output):
    points, height, origin, _z = args
    expected = place_reference(*args)
    where = f"a letter of {len(points)} points, height {height * 1000:.1f} mm, origin {fmt(origin, 1000)} mm"
    judge_points(
        output, expected, f"place_on_sheet for {where}", lambda k: f"wrong point {k} for {where}", TOL
    )


def _points(rng, n=6):
    return [(p,) for p in _tips(rng, n)] + [(np.array([0.2, 0.0, 0.0]),), (np.array([-0.1, -0.2, 0.0]),)]


@check(1, _points)
def check_azimuth(args, output):
    (p,) = args
    expected = float(np.arctan2(-p[0], p[1]))
    value = float(as_array(output, (), f"azimuth at {_where(p)}"))
    if abs(np.angle(np.exp(1j * (value - expected)))) > TOL:
        raise Failure(
            f"wrong azimuth at {_where(p)}: got {np.degrees(value):.4f} deg, expected "
            f"{np.degrees(expected) + 0.0:.4f} deg"
        )


@check(2, _points)
def check_marker_orientation(args, output):
    (p,) = args
    judge_rotation("marker_orientation", _where(p), output, reference.marker_orientation(p))


def _tip_and_rotation(rng, n=6):
    return [(tip, reference.marker_orientation(tip)) for tip in _tips(rng, n)]


@check(2, _tip_and_rotation)
def check_tool_point(args, output):
    tip, R = args
    expected = tip - R @ default_model().marker_tip
    where = f"for the tip at {_where(tip)}"
    judge_points(output, expected, f"tool_point {where}", f"wrong tool point {where}", TOL)


def _strokes(rng, n=5):
    cases = [(place_reference(p, h, o, z), float(rng.uniform(0.01, 0.05))) for p, h, o, z in _letters(rng, n)]
    return [(np.array([[0.0, 0.3, 0.0], [0.03, 0.34, 0.0]]), 0.025)] + cases


@check(1, _strokes)
def check_stroke_time(args, output):
    points, speed = args
    expected = float(np.sum(np.linalg.norm(np.diff(points, axis=0), axis=1)) / speed)
    judge_number(
        output,
        expected,
        "stroke_time",
        f"wrong time for a stroke of {len(points)} points at {speed * 1000:.1f} mm/s",
        rel=1e-9,
        atol=1e-9,
        unit=" s",
    )
