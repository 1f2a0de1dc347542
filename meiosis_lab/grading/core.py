"""What every check does: draw inputs, call the student's function with a time limit, judge, say why.

A check has a fixed name and a fixed number of points. It draws its random inputs from a numpy
``Generator`` seeded by ``MEIOSIS_GRADING_SEED`` if set, else the public practice seed, calls the
student's function on each input with a time limit, compares with the kit's reference and prints
one line: the PASS verdict, or the first failure with the input, what came back and what was
expected.

While grading, inside a box (``channel.connected()``), the check gets its inputs from the grader
and sends what the student's function returned back to it; the grader judges them with its own
reference and replies with the verdict line, so the seed and the references never enter the box
and a printed (forged) verdict earns nothing. Out of band for practice: when
``MEIOSIS_GRADING_RESULTS`` names a file, the check also appends the outputs there, as JSON.

Partial credit: a judge may raise ``Partial(reason, points)`` for an answer that is partly right
(x right but y wrong, one of two branches). The check keeps judging the other inputs and earns
the fewest points any input earned; ``evaluate`` (in the kernel) and ``score`` (in the grader)
share that rule, so both give the same points for the same outputs.
"""

from __future__ import annotations

import dataclasses
import json
import os
import signal
import threading
import zlib
from collections.abc import Callable

import numpy as np

__all__ = [
    "Check",
    "CHECKS",
    "Failure",
    "Partial",
    "PRACTICE_SEED",
    "SEED_ENV",
    "RESULTS_ENV",
    "INCOMPLETE",
    "seed",
    "register",
    "check",
    "verdict_pass",
    "as_array",
    "judge_number",
    "judge_array",
    "judge_points",
    "fmt",
]

SEED_ENV = "MEIOSIS_GRADING_SEED"
RESULTS_ENV = "MEIOSIS_GRADING_RESULTS"
PRACTICE_SEED = 20261212  # the public seed students practise with
CHECKS: dict[str, Check] = {}
INCOMPLETE = "no verified result for every input"


class Failure(Exception):
    """A wrong answer; the message is the reason shown to the student."""


class Partial(Failure):
    """A partly right answer: the reason (with a hint) and the points it still earns."""

    def __init__(self, reason: str, points: int):
        super().__init__(reason)
        self.points = int(points)


def seed() -> int:
    """The grading seed: ``$MEIOSIS_GRADING_SEED`` if set, else the public practice seed."""
    text = os.environ.get(SEED_ENV, "").strip()
    return int(text) if text else PRACTICE_SEED


def verdict_pass(name: str, points: int) -> str:
    """The line a passing check prints (the output stored in the assignment's check cell)."""
    return f"{name}: PASS ({points}/{points} points)"


def as_array(value, shape: tuple, what: str) -> np.ndarray:
    """``value`` as a float array of ``shape``, or ``Failure`` saying what came back instead."""
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise Failure(f"{what} should be numbers of shape {shape}, got {type(value).__name__}") from None
    if array.shape != shape:
        raise Failure(f"{what} should have shape {shape}, got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise Failure(f"{what} contains NaN or inf: {fmt(array)}")
    return array


def judge_number(
    output,
    expected: float,
    what: str,
    wrong: str,
    *,
    rel: float = 0.0,
    atol: float = 0.0,
    unit: str = "",
    digits: int = 6,
) -> float:
    """``output`` as a float, or ``Failure`` unless it is within ``max(atol, rel |expected|)`` of
    ``expected``.

    Args:
        what: names the output in a shape failure, e.g. ``"zeta_from_overshoot(5)"``.
        wrong: the failure's words before ``: got ..., expected ...``, e.g. ``"wrong damping ratio
            for 5 % overshoot"``.
        rel, atol: the relative and the absolute tolerance (in the output's unit).
        unit: written after both numbers, e.g. ``" rad/s"``.
        digits: significant digits of the numbers in the failure.
    """
    value = float(as_array(output, (), what))
    if not abs(value - expected) <= max(atol, rel * abs(expected)):
        raise Failure(f"{wrong}: got {value:.{digits}g}{unit}, expected {expected:.{digits}g}{unit}")
    return value


def judge_array(
    output,
    expected,
    what: str,
    wrong: str | Callable[[int], str],
    *,
    atol: float,
    rel: float = 0.0,
    unit: str,
    scale: float = 1.0,
    rows: bool = False,
) -> np.ndarray:
    """``output`` as a float array of ``expected``'s shape, or ``Failure`` at its first entry (or
    row) off by more than ``atol + rel |expected|``.

    Args:
        what: names the output in a shape failure, e.g. ``"gravity_torque at q = [...] deg"``.
        wrong: the failure's words before ``: got ..., expected ... (unit)``; a function of the
            index of the first wrong entry (or row) when the words name it.
        atol, rel: the absolute tolerance (in the output's unit) and the relative one.
        unit: written in brackets after the numbers, e.g. ``"N m"``.
        scale: the numbers are shown times this (``1000``: metres shown in mm).
        rows: judge each row by the length of its error (``rel`` unused) and show the first wrong
            row alone; a vector is then judged as one point.
    """
    expected = np.asarray(expected, dtype=float)
    got = as_array(output, expected.shape, what)
    if rows:
        bad = np.flatnonzero(np.linalg.norm(got - expected, axis=-1) > atol)
    else:
        bad = np.flatnonzero(np.abs(got - expected) > atol + rel * np.abs(expected))
    if len(bad):
        k = int(bad[0])
        shown = (got[k], expected[k]) if rows and got.ndim == 2 else (got, expected)
        words = wrong(k) if callable(wrong) else wrong
        raise Failure(f"{words}: got {fmt(shown[0], scale)}, expected {fmt(shown[1], scale)} ({unit})")
    return got


def judge_points(output, expected, what: str, wrong: str | Callable[[int], str], tol: float) -> np.ndarray:
    """``judge_array`` for a point (3,) or points (k, 3) [m]: each judged by its distance [m] from
    the expected one, within ``tol``, and shown in mm."""
    return judge_array(output, expected, what, wrong, atol=tol, unit="mm", scale=1000, rows=True)


def fmt(value, scale: float = 1.0) -> str:
    """Short text of an array, entries rounded to 3 decimals: ``[0, 582.5, 220.8]``."""
    array = np.round(np.asarray(value, dtype=float) * scale, 3) + 0.0
    if array.ndim == 0:
        return f"{float(array):g}"
    return "[" + ", ".join(fmt(row) for row in array) + "]"


class _Deadline:
    """Raise ``TimeoutError`` in the main thread after ``seconds`` (SIGALRM; no-op elsewhere)."""

    def __init__(self, seconds: float):
        self.seconds = seconds
        self.armed = threading.current_thread() is threading.main_thread() and hasattr(signal, "SIGALRM")

    def _fire(self, signum, frame):
        raise TimeoutError(f"took longer than {self.seconds:g} s")

    def __enter__(self):
        if self.armed:
            self.previous = signal.signal(signal.SIGALRM, self._fire)
            signal.setitimer(signal.ITIMER_REAL, self.seconds)
        return self

    def __exit__(self, *exc):
        if self.armed:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, self.previous)
        return False


@dataclasses.dataclass(frozen=True)
class Check:
    """One graded function: its fixed name, points, inputs, reference and judge.

    Attributes:
        name: the function the student writes, e.g. ``"rotz"``.
        points: what a pass is worth.
        draw: ``rng -> list of argument tuples`` (SI units: rad, m).
        judge: ``(args, output) -> None``; raises ``Failure`` naming what is wrong.
        encode: ``output -> JSON-able`` for the result file (default: nested lists of floats).
        time_limit: seconds allowed for all the calls together.
    """

    name: str
    points: int
    draw: Callable
    judge: Callable
    encode: Callable | None = None
    time_limit: float = 10.0

    def inputs(self, seed_value: int) -> list:
        """The argument tuples for ``seed_value``: the same in the kernel and in the grader."""
        rng = np.random.default_rng([int(seed_value) % 2**63, zlib.crc32(self.name.encode())])
        return list(self.draw(rng))

    def evaluate(self, function, inputs=None, judge: bool = True) -> tuple[str | None, list]:
        """Call ``function`` on every input (default: those of ``seed()``); the verdict line and
        the encoded outputs. With ``judge=False`` nothing is judged and a clean run gives ``None``."""
        outputs, worst = [], None
        inputs = self.inputs(seed()) if inputs is None else inputs
        try:
            if not callable(function):
                raise Failure(f"{self.name} should be a function, got {type(function).__name__}")
            with _Deadline(self.time_limit):
                for args in inputs:
                    output = function(*args)
                    outputs.append(self._encode(output))
                    if judge:
                        worst = self._judged(args, output, worst)
        except NotImplementedError:
            return f"{self.name}: not implemented yet: 0/{self.points} points", outputs
        except Failure as failure:
            return f"{self.name}: {failure}: 0/{self.points} points", outputs
        except TimeoutError as error:
            return f"{self.name}: too slow ({error}): 0/{self.points} points", outputs
        except Exception as error:  # the student's function raised: name it, do not crash the cell
            return f"{self.name}: raised {type(error).__name__}: {error}: 0/{self.points} points", outputs
        if not judge:
            return None, outputs
        if worst is not None:
            return f"{self.name}: {worst[1]}: {worst[0]}/{self.points} points", outputs
        return verdict_pass(self.name, self.points), outputs

    def _judged(self, args, output, worst):
        """Judge one input; the fewest ``(points, reason)`` so far, ``None`` while all are right."""
        try:
            self.judge(args, output)
        except Partial as partial:
            if not 0 <= partial.points < self.points:
                raise ValueError(
                    f"{self.name}: partial credit {partial.points} is outside 0 to "
                    f"{self.points - 1} points; fix the judge"
                ) from partial
            if worst is None or partial.points < worst[0]:
                return partial.points, str(partial)
        return worst

    def score(self, seed_value: int, outputs: object) -> tuple[int, str | None]:
        """Judge recorded ``outputs`` against the reference: the points earned and the reason
        (``None`` if fully right), by the same rule as ``evaluate``."""
        inputs, worst = self.inputs(seed_value), None
        if not isinstance(outputs, list) or len(outputs) != len(inputs):
            return 0, INCOMPLETE
        try:
            for args, output in zip(inputs, outputs):
                worst = self._judged(args, output, worst)
        except Failure as failure:
            return 0, str(failure)
        except Exception as error:
            return 0, f"recorded result unreadable ({type(error).__name__})"
        return (self.points, None) if worst is None else worst

    def verify(self, seed_value: int, outputs: list) -> str | None:
        """Judge recorded ``outputs`` against the reference: ``None`` if right, else the reason."""
        return self.score(seed_value, outputs)[1]

    def _encode(self, output):
        if self.encode is not None:
            return self.encode(output)
        return _plain(output)

    def __call__(self, function) -> None:
        """Run the check on ``function`` and print the verdict (returns nothing to display)."""
        from . import channel

        if channel.connected():  # graded in a box: the grader gives the inputs and judges
            line, outputs = self.evaluate(function, channel.inputs(self.name), judge=False)
            print(channel.verdict(self.name, outputs, line))
            return
        line, outputs = self.evaluate(function)
        path = os.environ.get(RESULTS_ENV)
        if path:
            with open(path, "a", encoding="utf-8") as results:
                record = {"check": self.name, "outputs": outputs, "verdict": line}
                results.write(json.dumps(record) + "\n")
        print(line)


def _plain(value):
    """Numbers, arrays and tuples of them as nested lists of floats (NaN stays NaN)."""
    if isinstance(value, (tuple, list)):
        return [_plain(v) for v in value]
    try:
        return np.asarray(value, dtype=float).tolist()
    except (TypeError, ValueError):
        return repr(value)[:80]


def register(check: Check) -> Check:
    """Add ``check`` to ``CHECKS`` under its name; the grader finds it there."""
    if check.name in CHECKS:
        raise ValueError(f"two checks are named {check.name!r}")
    CHECKS[check.name] = check
    return check


def check(points: int, draw: Callable, *, name: str | None = None, **options) -> Callable[[Callable], Check]:
    """Decorator: the judge below becomes the registered ``Check`` of the function it is named for.

    ``@check(2, _angles)`` on ``def check_rotz(args, output)`` registers ``Check("rotz", 2, _angles,
    judge)`` and binds it to ``check_rotz``, the name the assignment calls; ``name`` overrides the
    graded function's name, ``options`` are ``Check``'s ``encode`` and ``time_limit``.
    """

    def make(judge: Callable) -> Check:
        graded = name or judge.__name__.removeprefix("check_")
        if graded == judge.__name__:
            raise ValueError(f"a judge is named check_<graded function>, got {judge.__name__!r}")
        return register(Check(graded, points, draw, judge, **options))

    return make
