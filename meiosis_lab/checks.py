"""The one input check: every public function turns its arguments into arrays here.

``as_array`` gives back a float array of the expected shape, or raises ``InputError`` naming the
argument, what it got and what it expects: a string, a ragged nested list, complex numbers,
booleans, the wrong shape, NaN, infinity, or numbers too large to compute with (beyond
``LARGEST``; a square of 1e300 already overflows).

It also catches the two unit slips students make, as a ``MeiosisWarning`` where the input is
legal (``warn_if_degrees``, ``warn_if_millimetres``): joint angles typed in degrees where the
library takes radians, and a tool point typed in millimetres where it takes metres.
"""

from __future__ import annotations

import itertools
import math
import os
import pathlib
import sys
import types
import warnings

import numpy as np

from .errors import InputError, MeiosisWarning

__all__ = [
    "as_array",
    "as_number",
    "as_integer",
    "as_flag",
    "as_text",
    "as_choice",
    "as_path",
    "as_instance",
    "as_callable",
    "as_items",
    "LARGEST",
    "degrees_hint",
    "millimetres_hint",
    "warn_if_degrees",
    "warn_if_millimetres",
]

LARGEST = 1e9  # [any unit] largest magnitude accepted: far past any arm; its square stays finite
MOST_SAMPLES = 1_000_000  # samples (or steps) one call may compute; a lab's longest takes 10 000
_TURNS = 2.0  # joint angles beyond this many turns can only be degrees
_MM_FACTOR = 20.0  # a tool point this many reaches away, that fits as millimetres, is millimetres
_PACKAGE = str(pathlib.Path(__file__).resolve().parent)


def _describe(value) -> str:
    """A short description of what was passed, for messages."""
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _shape_words(shape) -> str:
    return (
        "("
        + ", ".join("..." if s is Ellipsis else "n" if s is None else str(s) for s in shape)
        + ("," if len(shape) == 1 else "")
        + ")"
    )


def _shape_ok(actual: tuple, shape: tuple) -> bool:
    if shape and shape[0] is Ellipsis:
        tail = shape[1:]
        return len(actual) >= max(len(tail), 1) and _match(actual[len(actual) - len(tail) :], tail)
    return len(actual) == len(shape) and _match(actual, shape)


def _match(actual, shape) -> bool:
    return all(s is None or a == s for a, s in zip(actual, shape))


def as_array(
    name: str, value, shape: tuple | None = None, expects: str = "numbers", largest: float = LARGEST
) -> np.ndarray:
    """``value`` as a finite float array of ``shape``, or ``InputError`` naming ``name``.

    Args:
        name: the argument's name as the caller knows it (``"q"``, ``"the tool point p"``).
        value: what the caller passed: a number, a list, a nested list or an array.
        shape: the expected shape; ``None`` for any size along an axis, a leading ``...`` for
            any number of leading (batch) axes, e.g. ``(..., 6)``; ``None`` accepts any shape.
        expects: what the argument is, with its unit, for the message (``"joint angles [rad]"``).
        largest: the largest magnitude accepted.

    Returns:
        A float64 array (a copy only when the input was not already one).

    Raises:
        InputError: with the argument's name, what it got and what it expects.
    """
    want = expects + (
        "" if shape is None else " (one number)" if tuple(shape) == () else f" of shape {_shape_words(shape)}"
    )
    if isinstance(value, (str, bytes)):
        raise InputError(
            f"{name} must be {want}; got the text {_describe(value)}. Type numbers without quotes."
        )
    try:
        array = np.asarray(value)
    except (ValueError, TypeError):  # ragged nested lists, objects numpy cannot read
        raise InputError(
            f"{name} must be {want}; got {_describe(value)}, which is not a "
            f"rectangular block of numbers (rows of unequal length?)."
        ) from None
    kind = array.dtype.kind
    if kind == "c":
        raise InputError(
            f"{name} must be {want}: real numbers; got complex numbers "
            f"{_describe(value)}. Take the real part (np.real) if it is meant."
        )
    if kind not in "iuf":
        what = "True/False values" if kind == "b" else f"{_describe(value)} (not numbers)"
        raise InputError(f"{name} must be {want}; got {what}.")
    if shape is not None and not _shape_ok(array.shape, tuple(shape)):
        raise InputError(f"{name} must be {want}; got shape {array.shape}: {_describe(value)}.")
    array = array.astype(float, copy=False)
    if not array.size or np.max(np.abs(array)) <= largest:  # NaN fails the comparison too
        return array
    if not np.isfinite(array).all():
        bad = np.argwhere(~np.isfinite(array))[0]
        where = f" at index {tuple(int(i) for i in bad)}" if array.ndim else ""
        raise InputError(
            f"{name} must be {want}, with no NaN or infinite values; got "
            f"{array[tuple(bad)]}{where}. Check the calculation that made it."
        )
    raise InputError(
        f"{name} must be {want} of magnitude at most {largest:g}; got "
        f"{np.max(np.abs(array)):g}, too large to compute with."
    )


def as_number(
    name: str,
    value,
    expects: str = "a number",
    low: float = -LARGEST,
    high: float = LARGEST,
    above: bool = False,
) -> float:
    """``value`` as one finite float in [``low``, ``high``], or ``InputError`` naming ``name``.

    With ``above``, ``low`` itself is excluded: (``low``, ``high``] (a positive duration).
    """
    number = float(as_array(name, value, (), expects))
    if not (low < number if above else low <= number) or not number <= high:
        raise InputError(
            f"{name} must be {expects} in {'(' if above else '['}{low:g}, {high:g}]; got {number:g}."
        )
    return number


def as_integer(
    name: str, value, expects: str = "a whole number", low: int = -(10**9), high: int = 10**9
) -> int:
    """``value`` as an ``int`` in [``low``, ``high``], or ``InputError`` naming ``name``.

    Python and numpy integers are taken, and floats with a whole value (``3.0``); booleans,
    texts, fractions, NaN and infinity are not.
    """
    whole = isinstance(value, (int, np.integer)) or (
        isinstance(value, (float, np.floating)) and math.isfinite(value) and value == int(value)
    )
    if isinstance(value, (bool, np.bool_)) or not whole:
        raise InputError(f"{name} must be {expects} (an integer in [{low}, {high}]), got {_describe(value)}.")
    number = int(value)
    if not low <= number <= high:
        raise InputError(f"{name} must be {expects} in [{low}, {high}], got {_describe(value)}.")
    return number


def as_items(name: str, value, most: int, expects: str = "a list") -> tuple:
    """``value`` (a list, tuple, range or other iterable) as a tuple of at most ``most`` items,
    or ``InputError`` naming ``name``: a text, a number or an endless iterator is refused."""
    if (
        isinstance(value, (str, bytes, dict))
        or not hasattr(value, "__iter__")
        or getattr(value, "ndim", None) == 0
    ):  # a 0-d array has __iter__ but cannot be iterated
        raise InputError(f"{name} must be {expects} (at most {most} items), got {_describe(value)}.")
    if hasattr(value, "__len__") and len(value) > most:
        raise InputError(f"{name} must be {expects} of at most {most} items, got {len(value)}.")
    items = tuple(itertools.islice(iter(value), most + 1))
    if len(items) > most:
        raise InputError(f"{name} must be {expects} of at most {most} items, got more.")
    return items


def check_samples(count: float, what: str, advice: str) -> None:
    """Refuse a computation of ``count`` samples or steps over ``MOST_SAMPLES``: the message
    says ``what`` makes them (for example "the strokes sampled every 1e-05 m") and ``advice``."""
    if count > MOST_SAMPLES:
        raise InputError(f"{what} make {count:.3g} samples, more than {MOST_SAMPLES}; {advice}.")


def check_known(what: str, names, known) -> None:
    """Refuse any of ``names`` not among ``known``, naming it and every known one
    ("unknown fault(s) ['lag']; choose from ...")."""
    unknown = [str(n) for n in names if n not in known]
    if unknown:
        raise InputError(f"unknown {what} {unknown}; choose from {', '.join(map(str, known))}.")


def as_flag(name: str, value) -> bool:
    """``value`` as True or False, or ``InputError`` naming ``name`` (no arrays, no strings)."""
    if not isinstance(value, (bool, np.bool_)):
        raise InputError(f"{name} must be True or False, got {_describe(value)}.")
    return bool(value)


def as_text(name: str, value, expects: str = "a text") -> str:
    """``value`` as a ``str``, or ``InputError`` naming ``name`` (no numbers, no bytes)."""
    if not isinstance(value, str):
        raise InputError(f"{name} must be {expects}, got {_describe(value)}.")
    return value


def as_choice(name: str, value, choices) -> str:
    """``value`` if it is one of the texts ``choices``, or ``InputError`` listing them."""
    if not isinstance(value, str) or value not in choices:
        raise InputError(f"{name} must be one of {sorted(choices)}, got {_describe(value)}.")
    return value


def as_path(name: str, value) -> pathlib.Path:
    """``value`` (a text or ``os.PathLike``) as a ``pathlib.Path``, or ``InputError``."""
    if isinstance(value, str) and value and "\0" not in value:
        return pathlib.Path(value)
    if isinstance(value, os.PathLike):
        return pathlib.Path(value)
    raise InputError(
        f"{name} must be the path of a file (a text such as 'run.csv' or a "
        f"pathlib.Path), got {_describe(value)}."
    )


def as_instance(name: str, value, kind, expects: str, allow_none: bool = False):
    """``value`` if it is an instance of ``kind`` (or None with ``allow_none``), else
    ``InputError`` saying what ``name`` expects (``"a Trajectory (from joint_trajectory)"``)."""
    if (allow_none and value is None) or isinstance(value, kind):
        return value
    raise InputError(f"{name} must be {expects}, got {_describe(value)}.")


def as_callable(name: str, value, expects: str, allow_none: bool = False):
    """``value`` if it can be called (or is None with ``allow_none``), else ``InputError``
    saying what ``name`` expects (``"a function f(progress)"``)."""
    if (allow_none and value is None) or callable(value):
        return value
    raise InputError(f"{name} must be {expects}, got {_describe(value)}.")


def _caller_level() -> int:
    """The ``stacklevel`` of the first frame outside the package, so warnings point at the
    student's line."""
    frame: types.FrameType | None = sys._getframe(1)
    level = 1
    while frame is not None and frame.f_code.co_filename.startswith(_PACKAGE):
        frame, level = frame.f_back, level + 1
    return level


def degrees_hint(q: np.ndarray, limits: np.ndarray | None) -> str:
    """The unit-slip sentence if joint angles ``q`` (..., 6) look like degrees, else ``""``.

    They do when some angle is beyond a few turns, or when some joint is outside its
    ``limits`` (6, 2) [rad] while every joint would be inside them read as degrees.
    """
    if not q.size:
        return ""
    beyond = np.max(np.abs(q)) > _TURNS * 2 * math.pi
    fits = False
    if limits is not None and not beyond:
        lo, hi = limits[:, 0], limits[:, 1]
        outside = ((q < lo - 1e-9) | (q > hi + 1e-9)).any(-1)
        if outside.any():
            as_rad = np.radians(q)
            fits = bool((outside & ((as_rad >= lo) & (as_rad <= hi)).all(-1)).any())
    if not (beyond or fits):
        return ""
    return "these look like degrees: use np.radians(...) (the library takes joint angles in radians)"


def millimetres_hint(p: np.ndarray, centre, reach: float) -> str:
    """The unit-slip sentence if tool points ``p`` (..., 3) [m] look like millimetres, else "".

    They do when some point is many times farther than ``reach`` [m] from ``centre`` [m] yet
    within reach read as millimetres.
    """
    if not p.size:
        return ""
    d = np.linalg.norm(p - np.asarray(centre), axis=-1)
    d_mm = np.linalg.norm(p * 1e-3 - np.asarray(centre), axis=-1)
    if not ((d > _MM_FACTOR * reach) & (d_mm <= 2 * reach)).any():
        return ""
    return "these look like millimetres: the library takes metres (the pose vector takes mm); divide by 1000"


def warn_if_degrees(q: np.ndarray, limits: np.ndarray | None, name: str = "q") -> None:
    """Warn (``MeiosisWarning``) when joint angles ``q`` [rad] look like degrees."""
    hint = degrees_hint(q, limits)
    if hint:
        warnings.warn(
            f"{name} = {_describe(q.tolist())}: {hint}.", MeiosisWarning, stacklevel=_caller_level()
        )


def warn_if_millimetres(p: np.ndarray, centre, reach: float, name: str = "p") -> None:
    """Warn (``MeiosisWarning``) when tool points ``p`` [m] look like millimetres."""
    hint = millimetres_hint(p, centre, reach)
    if hint:
        warnings.warn(
            f"{name} = {_describe(p.tolist())}: {hint}.", MeiosisWarning, stacklevel=_caller_level()
        )
