"""Checks of the high-school drawing assignment: a square and a circle on the sheet, judged by the
ink the simulated marker leaves (report 4.3.8).

The student's function returns the pen-down polyline (n, 2) [m] of the shape. The check plans it
with ``writing.plan_drawing`` (marker down, pen pressed 2 mm, starting with the pen just above
the first point), draws it in MuJoCo with the
marker in the gripper (``write_sim.simulate_writing``) and measures the ink: where its middle
is, how big it is, and how close it lies to the true shape. Each of the three earns a point, so
a shape of the right size in the wrong place earns part of the points, with a hint. A shape that
cannot be drawn (off the sheet, out of reach) is judged on its points alone. The simulation is
deterministic, so the grader's re-judging sees the same ink.
"""

from __future__ import annotations

import functools

import numpy as np

from ..errors import MeiosisError
from .core import Check, Failure, Partial, as_array, check, fmt

__all__ = [
    "check_square",
    "check_circle",
    "square_reference",
    "circle_reference",
    "ink_of",
    "PLACE_TOL",
    "SIZE_TOL",
    "INK_TOL",
]

# The simulated arm draws within about 1.5 mm (median) and 3.5 mm (95 %) of a shape; a student's
# slip (half the size, the corner at the centre, degrees for radians) moves the ink 20 mm or more.
PLACE_TOL = 8.0  # [mm] the ink's middle from the asked centre
SIZE_TOL = 8.0  # [mm] the ink's width (square) or diameter (circle) from the asked one
INK_TOL = 5.0  # [mm] 95 % of the ink within this of the true shape, and of the shape within this of ink
PRESS = 0.002  # [m] the pen aimed this far below the paper (as lab 11 writes)
LIFT = 0.01  # [m] the pen's height between strokes (plan_drawing's default lift)


@functools.lru_cache(maxsize=1)
def _sheet():
    from ..marker.writing import Sheet

    return Sheet.from_model()


def square_reference(centre, side) -> np.ndarray:
    """The closed polyline (5, 2) [m] of an axis-aligned square: centre (2,) [m], side [m]."""
    corners = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1], [-1, -1]], dtype=float)
    return np.asarray(centre, dtype=float) + corners * side / 2


def circle_reference(centre, radius, n: int = 73) -> np.ndarray:
    """The closed polyline (n, 2) [m] of a circle: centre (2,) [m], radius [m]."""
    t = np.linspace(0.0, 2 * np.pi, n)
    return np.asarray(centre, dtype=float) + radius * np.column_stack([np.cos(t), np.sin(t)])


@functools.lru_cache(maxsize=8)
def _ink_cached(key: bytes, n: int):
    from ..marker.write_sim import simulate_writing
    from ..marker.writing import plan_drawing

    line = np.frombuffer(key).reshape(n, 2)
    return simulate_writing(plan_drawing([line], press=PRESS, q_start=_above(line[0])))


def _above(xy):
    """Joint angles [rad] that hold the marker down, its tip ``LIFT`` above ``xy`` [m] (where the
    pen comes down first), nearest home: the drawing starts there, not with the walk from home."""
    from ..kinematics import ik_nearest
    from ..marker.writing import marker_orientation
    from ..model import default_model

    model = default_model()
    tip = np.array([xy[0], xy[1], _sheet().centre[2] + LIFT])
    R = marker_orientation(tip)
    return ik_nearest(tip - R @ model.marker_tip, R, model.home)


def ink_of(line):
    """The ``WritingResult`` of drawing ``line`` (n, 2) [m] with the simulated arm.

    Raises:
        MeiosisError: the line cannot be drawn (the kit's message says why).
    """
    line = np.ascontiguousarray(line, dtype=float)
    return _ink_cached(line.tobytes(), len(line))


def _cases(rng, size_range):
    """One shape on the sheet: centre (2,) [m] and size [m], well inside the sheet's edges."""
    sheet, size = _sheet(), float(rng.uniform(*size_range))
    room = sheet.size / 2 - size / 2 - 0.02
    return [(sheet.centre[:2] + rng.uniform(-room, room) * [0.6, 0.5], size)]


def _judge_shape(name, where, output, target, size, what_size, hint_place, hint_size):
    """Judge the polyline ``output`` (n, 2) [m] drawn for ``target``: its ink's place, width
    (``size`` [m] across, called ``what_size``) and shape each earn a point; the hints name the
    slip behind a wrong place or size."""
    try:
        line = np.asarray(output, dtype=float)
    except (TypeError, ValueError):
        raise Failure(f"{name} should return numbers of shape (n, 2), got {type(output).__name__}") from None
    if line.ndim != 2 or line.shape[1] != 2 or len(line) < 3:
        raise Failure(f"{name} should return points of shape (n, 2) with n >= 3, got shape {line.shape}")
    line = as_array(line, line.shape, f"{name} for {where}")
    centre = (target.min(0) + target.max(0)) / 2
    try:
        result = ink_of(line)
    except MeiosisError as error:  # judged on its points alone
        size_ok = abs(_width(line) - size) * 1e3 <= SIZE_TOL
        message = f"the {name} for {where} cannot be drawn: {str(error)[:200].rstrip('.')}"
        if size_ok:
            raise Partial(
                f"{message}. Its {what_size} is right, but it is in the wrong place. Hint: {hint_place}", 1
            ) from error
        raise Failure(message) from error
    ink = result.ink[:, :2]
    middle = (ink.min(0) + ink.max(0)) / 2
    off = float(np.linalg.norm(middle - centre)) * 1e3
    drawn = _width(ink)
    place_ok, size_ok = off <= PLACE_TOL, abs(drawn - size) * 1e3 <= SIZE_TOL
    shape_ok = bool(
        np.quantile(_uncovered(target, ink), 0.95) <= INK_TOL
        and np.quantile(_ink_to(ink, target), 0.95) <= INK_TOL
    )
    if place_ok and size_ok and shape_ok:
        return
    said = [
        f"its middle is {off:.1f} mm from {fmt(centre * 1e3)} mm"
        + ("" if place_ok else f" (hint: {hint_place})"),
        f"its {what_size} is {drawn * 1e3:.1f} mm, asked {size * 1e3:.1f} mm"
        + ("" if size_ok else f" (hint: {hint_size})"),
        "the ink follows the shape"
        if shape_ok
        else "the ink strays from the shape or leaves part of it undrawn",
    ]
    message = f"the ink of your {name} for {where}: " + "; ".join(said)
    earned = int(place_ok) + int(size_ok) + int(shape_ok)
    if earned:
        raise Partial(message, earned)
    raise Failure(message)


def _ink_to(ink, target) -> np.ndarray:
    from ..marker.ink import distance_to_strokes

    return distance_to_strokes(ink, [target]) * 1e3


def _uncovered(target, ink) -> np.ndarray:
    """Distance [mm] from each point of the true shape (every 0.5 mm) to the nearest ink."""
    from ..marker.ink import distance_to_ink

    return distance_to_ink([target], ink) * 1e3


def _width(points) -> float:
    points = np.asarray(points)[:, :2]
    return float(np.mean(points.max(0) - points.min(0)))


def _squares(rng):
    """(centre [m], side [m]) of squares 40 to 60 mm wide."""
    return _cases(rng, (0.04, 0.06))


def _circles(rng):
    """(centre [m], radius [m]) of circles 40 to 60 mm across."""
    return [(c, s / 2) for c, s in _cases(rng, (0.04, 0.06))]


def _drawing_check(name, draw, reference, size_word, across, words) -> Check:
    """Register the check of drawing ``name``: ``draw`` gives (centre (2,) [m], size [m]), the
    size being its ``size_word``; ``reference(centre, size)`` is the true polyline and ``across``
    times the size its width [m]; ``words`` are what its width is called and the hints for a shape
    in the wrong place and for one of the wrong size."""

    def check_drawing(args, output):
        centre, size = args
        where = f"centre {fmt(centre * 1e3)} mm, {size_word} {size * 1e3:.1f} mm"
        _judge_shape(name, where, output, reference(centre, size), across * size, *words)

    return check(3, draw, name=name, time_limit=120.0)(check_drawing)


_SQUARE_WORDS = (
    "width",
    "the corners are centre + (+-side/2, +-side/2)",
    "each corner is side/2 from the centre along x and y",
)
_CIRCLE_WORDS = (
    "diameter",
    "x = cx + r cos(t), y = cy + r sin(t)",
    "the diameter is twice the radius; t runs from 0 to 2 pi (radians) to close the circle",
)
check_square = _drawing_check("square", _squares, square_reference, "side", 1, _SQUARE_WORDS)
check_circle = _drawing_check("circle", _circles, circle_reference, "radius", 2, _CIRCLE_WORDS)
