"""Measured servo samples and the checks every analysis runs on them first."""

from __future__ import annotations

import dataclasses

import numpy as np

from ..checks import as_array, as_number
from ..errors import InputError

__all__ = ["DataError", "StepData", "check_samples", "MIN_SAMPLES"]

MIN_SAMPLES = 20  # fewest samples a step response may have: a peak and a settled tail
MIN_STEP = 1e-9  # [s] shortest time between samples accepted: no recorder samples faster


class DataError(InputError):
    """Measured data that cannot be analysed: too few samples, NaN, unsorted time, no overshoot."""


@dataclasses.dataclass(frozen=True)
class StepData:
    """One servo's record: the columns of the kit's CSV files.

    Attributes:
        time: sample times [s], strictly increasing, shape (n,).
        goal: commanded position [rad], shape (n,).
        position: measured position [rad], shape (n,).
        load: torque the servo applies [N m] at its joint, shape (n,) (NaN where unknown).
    """

    time: np.ndarray
    goal: np.ndarray
    position: np.ndarray
    load: np.ndarray

    def __post_init__(self):
        check_samples(self.time, self.position, self.goal)
        if np.shape(self.load) != np.shape(self.time):
            raise DataError(
                f"load has shape {np.shape(self.load)}, time has {np.shape(self.time)}: one value a sample."
            )


def check_samples(t, *columns, minimum: int = MIN_SAMPLES, names=("position", "goal", "load")):
    """Return ``t`` and ``columns`` as float arrays, or raise ``DataError`` saying what is wrong.

    Args:
        t: sample times [s], shape (n,).
        columns: arrays of shape (n,) to check with it (positions [rad], goals [rad]).
        minimum: fewest samples accepted.
        names: the columns' names, for the messages.
    """
    minimum = int(as_number("minimum", minimum, "a number of samples", 2, 1e7))
    t = _column("time", t)
    if t.ndim != 1:
        raise DataError(f"time must be one column of samples, got shape {t.shape}.")
    if len(t) < minimum:
        raise DataError(
            f"too few samples: {len(t)}, at least {minimum} are needed to see a "
            f"step response's rise, peak and settling; record longer or faster."
        )
    if (
        isinstance(names, str)
        or not isinstance(names, (tuple, list))
        or not all(isinstance(n, str) for n in names)
    ):
        raise DataError(f"names must be a list of the columns' names (texts), got {names!r:.80}.")
    names = tuple(names) + tuple(f"column {k + 1}" for k in range(len(names), len(columns)))
    arrays = [_column(name, c) for name, c in zip(names, columns)]
    for name, a in zip(("time",) + names, [t] + arrays):
        if a.shape != t.shape:
            raise DataError(f"{name} has shape {a.shape}, time has {t.shape}: one value a sample.")
        bad = np.flatnonzero(~np.isfinite(a))
        if bad.size:
            raise DataError(
                f"{name} has NaN or infinite values at samples {bad[:5].tolist()} "
                f"(of {len(a)}); drop or re-record them."
            )
    steps = np.diff(t)
    if np.any(steps <= 0):
        k = int(np.flatnonzero(steps <= 0)[0])
        raise DataError(
            f"time is not strictly increasing: sample {k + 1} at {t[k + 1]:.6g} s "
            f"follows {t[k]:.6g} s; sort the samples and remove duplicates."
        )
    if np.min(steps) < MIN_STEP:
        raise DataError(
            f"samples {np.min(steps):.3g} s apart are closer than {MIN_STEP:g} s, "
            f"faster than any recorder: time must be in seconds."
        )
    return (t, *arrays)


def _column(name, values):
    """A column as a float array through the one input check; NaN and inf are left for
    ``check_samples`` to locate, any other bad input is a ``DataError``."""
    try:
        return as_array(name, values, None, "samples (numbers)")
    except InputError as exc:
        if "NaN or infinite" in str(exc):
            return np.asarray(values, dtype=float)
        raise DataError(str(exc)) from None
