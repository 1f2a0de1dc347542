"""Where the gripper points, in words, and orientations by name (report 4.4.2, 4.4.2.a).

The tool frame (report 5.2): its **y** axis is the *approach* axis, the way the jaws reach out and
the marker's nib points; its **x** axis is the *jaw* axis, along which the two fingers close; its z
axis is x × y. At the zero pose the arm points along +y and ``R`` is the identity: the gripper
points away from the base, level, jaws along x.

The one rule that makes a pose vector predictable: *the gripper points along the second column of
R*, ``a = R[:, 1]``. For a novice the six numbers are easier made from words:
``pointing("down", at=[0, 300, 100])`` is the pose vector ``[0, 300, 100, -90, 0, 0]``.

Directions "left" and "right" are as seen by someone standing at the base looking out at the tool
point: "left" is counter-clockwise seen from above.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .checks import as_array, as_number
from .errors import InputError
from .rotations import check_rotation, matrix_to_rpy

__all__ = ["orientation_words", "pointing", "DIRECTIONS"]

DIRECTIONS = ("down", "up", "forward", "back", "left", "right", "toward")
_UP = np.array([0.0, 0.0, 1.0])
_STRAIGHT = 80.0  # [deg] elevation beyond which "straight down / up" is said (within 10 deg)


def _radial(at_m) -> np.ndarray:
    """Unit vector in the table plane from the base's axis out to the point ``at_m`` [m]; +y on the axis."""
    if at_m is None:
        return np.array([0.0, 1.0, 0.0])
    horizontal = np.array([at_m[0], at_m[1], 0.0])
    norm = np.linalg.norm(horizontal)
    return horizontal / norm if norm > 1e-9 else np.array([0.0, 1.0, 0.0])


def _vector3(name: str, value) -> np.ndarray:
    return as_array(name, value, (3,), "three finite numbers [x, y, z] [mm]")


def pointing(direction: str, at: ArrayLike, jaw: float = 0.0, toward: ArrayLike | None = None) -> np.ndarray:
    """The pose vector that puts the tool point at ``at`` with the gripper pointing ``direction``.

    Args:
        direction: ``"down"`` (at the table), ``"up"``, ``"forward"`` (away from the base, level),
            ``"back"`` (toward the base, level), ``"left"``, ``"right"`` (level, sideways as seen
            from the base), or ``"toward"`` (at the point ``toward``).
        at: tool point ``[x, y, z]`` [mm] in the base frame.
        jaw: turn of the jaws about the approach axis [deg]; at 0 the jaws lie level, across the
            line from the base (along x when the tool point is straight ahead on +y).
        toward: the point ``[x, y, z]`` [mm] the gripper points at, for ``direction="toward"``.

    Returns:
        The report's pose vector ``[x, y, z, roll, pitch, yaw]`` [mm, deg] (a ``PoseVector``, which
        prints its direction in words), for ``move_to`` and wherever a pose vector is taken.
    """
    if not isinstance(direction, str):
        raise InputError(
            f"direction must be one of {', '.join(DIRECTIONS)} (a word in quotes); got {direction!r}."
        )
    at = _vector3("at", at)
    radial = _radial(at * 1e-3)
    left = np.cross(_UP, radial)
    approaches = {"down": -_UP, "up": _UP, "forward": radial, "back": -radial, "left": left, "right": -left}
    if direction == "toward":
        if toward is None:
            raise InputError('pointing("toward", ...) needs the point: toward=[x, y, z] in mm.')
        target = _vector3("toward", toward)
        offset = target - at
        if np.linalg.norm(offset) < 1e-6:
            raise InputError(f"toward={target.tolist()} mm is the tool point itself: name a point elsewhere.")
        approach = offset / np.linalg.norm(offset)
    elif direction in approaches:
        if toward is not None:
            raise InputError(f'toward= is only for pointing("toward", ...), not {direction!r}.')
        approach = approaches[direction]
    else:
        raise InputError(f"direction must be one of {', '.join(DIRECTIONS)}; got {direction!r}.")
    jaw = as_number("jaw", jaw, "a turn of the jaws [deg]")
    across = np.cross(approach, _UP)
    if np.linalg.norm(across) < 1e-9:  # vertical approach: level jaws across the radial line
        across = np.cross(radial, _UP)
    across /= np.linalg.norm(across)
    c, s = np.cos(np.radians(jaw)), np.sin(np.radians(jaw))
    x_axis = c * across + s * np.cross(approach, across)
    R = np.column_stack([x_axis, approach, np.cross(x_axis, approach)])
    from .pose import PoseVector  # pose builds on this module

    vector = np.concatenate([at, np.degrees(matrix_to_rpy(R)) + 0.0])  # + 0.0: no "-0"
    return vector.view(PoseVector)


def _elevation_azimuth(approach, radial):
    """Elevation above level [deg] and azimuth from ``radial``, positive to the left [deg]."""
    elevation = np.degrees(np.arcsin(np.clip(approach[2], -1.0, 1.0)))
    left = np.cross(_UP, radial)
    azimuth = np.degrees(np.arctan2(approach @ left, approach @ radial))
    return elevation, azimuth


def _horizontal_words(azimuth: float) -> str:
    a = int(5 * round(azimuth / 5))
    side = "left" if a > 0 else "right"
    if a == 0:
        return "away from the base"
    if abs(a) == 180:
        return "back toward the base"
    if abs(a) == 90:
        return f"to the {side}"
    if abs(a) < 90:
        return f"away from the base, turned {abs(a)}° {side}"
    return f"back toward the base, turned {180 - abs(a)}° {side}"


def _jaw_words(jaw_axis) -> str:
    for name, axis in (("x", (1, 0, 0)), ("y", (0, 1, 0))):
        if abs(jaw_axis @ np.array(axis, dtype=float)) > np.cos(np.radians(10)):
            return f"jaws along {name}"
    tilt = np.degrees(np.arcsin(min(1.0, abs(jaw_axis[2]))))
    if tilt > 80:
        return "jaws one above the other"
    if tilt < 10:
        return "jaws level"
    return f"jaws tilted {5 * round(tilt / 5):.0f}° from level"


def orientation_words(R: ArrayLike, at: ArrayLike | None = None) -> str:
    """Where the gripper points and how its jaws lie, in words, computed from ``R``.

    Args:
        R: tool rotation (3, 3) in the base frame.
        at: tool point ``[x, y, z]`` [mm], which says where "away from the base" is; without it
            the arm's straight-ahead direction, +y, is used.

    Returns:
        For example ``"pointing straight down at the table, jaws along x"`` or
        ``"pointing away from the base, turned 30° left, 25° below level, jaws level"``. Angles are
        rounded to 5°; "straight down" and "straight up" are said within 10° of vertical.
    """
    R = check_rotation(R)
    if R.shape != (3, 3):
        raise InputError(f"orientation_words describes one rotation (3, 3), got shape {R.shape}.")
    radial = _radial(None if at is None else _vector3("at", at) * 1e-3)
    elevation, azimuth = _elevation_azimuth(R[:, 1], radial)
    jaws = _jaw_words(R[:, 0])
    if elevation <= -_STRAIGHT:
        return f"pointing straight down at the table, {jaws}"
    if elevation >= _STRAIGHT:
        return f"pointing straight up, {jaws}"
    e = int(5 * round(elevation / 5))
    level = "level" if e == 0 else f"{abs(e)}° {'below' if e < 0 else 'above'} level"
    return f"pointing {_horizontal_words(azimuth)}, {level}, {jaws}"
