"""The checks of the viewer's and the pendant's arguments, through the one input check.

Each gives back the value in the form the drawing code needs, or raises ``InputError`` naming
the argument, what it got and what it expects (``meiosis_lab.checks``).
"""

from __future__ import annotations

import numpy as np

from ..checks import as_array, as_integer, as_text
from ..errors import InputError

__all__ = [
    "points",
    "name",
    "color",
    "position",
    "rotation",
    "rgb",
    "height",
    "LARGEST_SCENE",
    "viewer_args",
    "animation",
    "length",
    "ink_args",
]

LARGEST_SCENE = 100.0  # [m] a point farther than this from the base is a slip (mm for m?)


def points(xyz, what: str) -> np.ndarray:
    """``xyz`` as finite points (n, 3) [m]; ``what`` names them in the message."""
    return as_array(what, xyz, (None, 3), "points [m]", largest=LARGEST_SCENE * 1e3)


def name(value) -> str:
    """A drawn object's name: a printable text without ``/`` (``"goal"``)."""
    value = as_text("name", value, "a name for the object (a text such as 'goal')")
    if not value or "/" in value or not value.isprintable():
        raise InputError(f"name must be a short text without '/' such as 'goal', got {value!r}.")
    return value


def color(label: str, value) -> int:
    """A colour as one integer ``0xRRGGBB``."""
    return as_integer(label, value, "a colour 0xRRGGBB", 0, 0xFFFFFF)


def position(p, allow_none: bool = True, label: str = "p"):
    """A point ``p`` [m] (3,), or None with ``allow_none``; ``label`` names it."""
    if allow_none and p is None:
        return None
    return as_array(label, p, (3,), "a point [m]", largest=LARGEST_SCENE)


def rotation(R):
    """A rotation matrix ``R`` (3, 3), or None."""
    if R is None:
        return None
    from ..rotations import check_rotation

    R = as_array("R", R, (3, 3), "a rotation matrix")
    return check_rotation(R)


def rgb(value, n: int) -> np.ndarray:
    """Colours in 0..1 for ``n`` points: one RGB triple, or one per point (n, 3)."""
    value = as_array("color", value, None, "RGB colours in 0..1")
    if value.shape not in ((3,), (n, 3)):
        raise InputError(f"color must be one RGB triple or one per point ({n}, 3), got shape {value.shape}.")
    if not (0 <= value.min() and value.max() <= 1):
        raise InputError(
            f"color must be RGB values in 0..1, got values from {value.min():g} to {value.max():g}."
        )
    return np.broadcast_to(value, (n, 3))


def height(value) -> int:
    """A display height [px]."""
    return as_integer("height", value, "a height [px]", 50, 5000)


def viewer_args(model, zmq_url, groups) -> tuple:
    """``Viewer``'s arguments checked; returns the geom ``groups`` as a tuple of ints."""
    from ..checks import as_instance
    from ..model import ArmModel

    as_instance("model", model, ArmModel, "an ArmModel (ml.load_model(...)), or None", True)
    if zmq_url is not None:
        as_text("zmq_url", zmq_url, "a meshcat server's address 'tcp://127.0.0.1:<port>'")
    return tuple(
        as_integer("groups", g, "a MuJoCo geom group", 0, 5)
        for g in np.atleast_1d(as_array("groups", groups, None, "geom groups")).tolist()
    )


def animation(n: int, times, widths, fps, repetitions, play) -> tuple:
    """``Viewer.animate``'s arguments for ``n`` samples, checked: ``(times [s] (n,) or None,
    widths [m] (n,) or None, fps [1/s], repetitions, play)``."""
    from ..checks import as_flag, as_number

    fps = as_number("fps", fps, "a frame rate [1/s]", 0.0, 1000.0, above=True)
    repetitions = as_integer("repetitions", repetitions, "how many times it plays", 1, 1000)
    play = as_flag("play", play)
    if times is not None:
        times = as_array("times", times, (n,), "sample times [s], increasing", largest=1e6)
        if np.any(np.diff(times) <= 0) or np.any(times < 0):
            raise InputError(
                f"times must be increasing with shape ({n},) in seconds, from 0 on; got {times.tolist()[:6]}."
            )
    if widths is not None:
        widths = as_array("widths", widths, (n,), "finger gaps [m], one per sample")
    return times, widths, fps, repetitions, play


def length(label: str, value, high: float) -> float:
    """A positive size [m] up to ``high`` (a frame's length, a sphere's radius, a dot's size)."""
    from ..checks import as_number

    return as_number(label, value, "a size [m]", 0.0, high, above=True)


def ink_args(surface, touch, colour) -> tuple:
    """``Viewer.ink_from``'s ``(surface [m] or None, touch [m], color)``, checked."""
    from ..checks import as_number

    if surface is not None:
        surface = as_number("surface", surface, "the paper's height [m]", -10.0, 10.0)
    return surface, as_number("touch", touch, "a distance [m]", 0.0, 1.0), color("color", colour)
