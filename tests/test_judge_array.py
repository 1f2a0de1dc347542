"""``grading.core.judge_array`` and ``judge_points`` against an independent reference.

The reference is written here from the rule: an entry is wrong when ``|got - expected| > atol +
rel |expected|`` (``np.isclose`` with those tolerances), a row (``rows=True``) when the length of
its error exceeds ``atol``; the failure names the first wrong one and shows what came back and what
was expected. Inputs are random arrays with a few entries pushed just past or kept just inside the
tolerance; bad outputs (wrong shape, text, NaN) get the shape failure of ``as_array``.
"""

from __future__ import annotations

import numpy as np
import pytest

from meiosis_lab.grading.core import Failure, fmt, judge_array, judge_points


def _pushed(rng, expected, atol, rel, rows):
    """``expected`` with some entries (or rows) moved 1.5x past the tolerance, others 0.5x inside."""
    got = expected.copy()
    flat = got.reshape(-1, got.shape[-1]) if rows else got.reshape(-1)
    for i in range(len(flat)):
        factor = rng.choice([0.0, 0.5, 1.5])
        if rows:
            direction = rng.normal(size=flat.shape[1])
            flat[i] += factor * atol * direction / np.linalg.norm(direction)
        else:
            flat[i] += factor * (atol + rel * abs(flat[i])) * rng.choice([-1.0, 1.0])
    return got


@pytest.mark.parametrize("seed", range(40))
def test_entries_judged_as_the_rule_says(seed):
    rng = np.random.default_rng(seed)
    shape = tuple(int(n) for n in rng.integers(1, 5, rng.integers(1, 3)))
    expected = rng.normal(0, 10, shape)
    atol, rel = 10.0 ** rng.uniform(-9, -3), float(rng.choice([0.0, 1e-6, 1e-3]))
    got = _pushed(rng, expected, atol, rel, rows=False)
    wrong = np.flatnonzero(~np.isclose(got, expected, atol=atol, rtol=rel))
    scale = float(rng.choice([1.0, 1000.0]))
    if not len(wrong):
        assert np.array_equal(judge_array(got, expected, "f", "bad", atol=atol, rel=rel, unit="u"), got)
        return
    with pytest.raises(Failure) as failure:
        judge_array(
            got, expected, "f", lambda k: f"bad entry {k}", atol=atol, rel=rel, unit="N m", scale=scale
        )
    assert str(failure.value) == (
        f"bad entry {wrong[0]}: got {fmt(got, scale)}, expected {fmt(expected, scale)} (N m)"
    )


@pytest.mark.parametrize("seed", range(40))
def test_rows_judged_by_the_length_of_their_error(seed):
    rng = np.random.default_rng(seed)
    expected = rng.normal(0, 0.3, (int(rng.integers(1, 6)), 3))
    tol = 10.0 ** rng.uniform(-9, -4)
    got = _pushed(rng, expected, tol, 0.0, rows=True)
    wrong = [k for k in range(len(got)) if np.sqrt(np.sum((got[k] - expected[k]) ** 2)) > tol]
    if not wrong:
        judge_points(got, expected, "f", "bad", tol)
        return
    with pytest.raises(Failure) as failure:
        judge_points(got, expected, "f", lambda k: f"bad point {k}", tol)
    k = wrong[0]
    assert str(failure.value) == (
        f"bad point {k}: got {fmt(got[k], 1000)}, expected {fmt(expected[k], 1000)} (mm)"
    )


def test_a_single_point_is_one_row_shown_whole():
    expected = np.array([0.1, 0.2, 0.3])
    got = expected + [0.0, 0.0, 2e-6]
    judge_points(got, expected, "p", "wrong point", 3e-6)
    with pytest.raises(
        Failure, match=r"^wrong point: got \[100, 200, 300.002\], expected \[100, 200, 300\] \(mm\)$"
    ):
        judge_points(got, expected, "p", "wrong point", 1e-6)


@pytest.mark.parametrize(
    "output, says",
    [
        (np.zeros(4), r"^tau should have shape \(3,\), got shape \(4,\)$"),
        ("three", r"^tau should be numbers of shape \(3,\), got str$"),
        ([1.0, np.nan, 0.0], r"^tau contains NaN or inf"),
        (None, r"^tau should have shape \(3,\), got shape \(\)$"),
    ],
)
def test_bad_outputs_get_the_shape_failure(output, says):
    with pytest.raises(Failure, match=says):
        judge_array(output, np.zeros(3), "tau", "wrong torque", atol=1e-6, unit="N m")
