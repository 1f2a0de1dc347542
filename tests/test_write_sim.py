"""Writing simulated in MuJoCo: the ink is where the nib touched the sheet (4.3.8)."""

import itertools

import numpy as np
import pytest

from meiosis_lab.marker.ink import distance_to_strokes
from meiosis_lab.marker.write_sim import simulate_writing
from meiosis_lab.marker.writing import plan_writing
from meiosis_lab.sim import SimArm


@pytest.fixture(scope="module")
def written():
    return simulate_writing(plan_writing("ME", press=0.002), SimArm(compensation="feedforward", settle=0.2))


def test_the_ink_follows_the_target_strokes(written):
    assert len(written.ink) > 500
    assert written.ink_error.mean() < 0.6 and written.ink_error.max() < 2.0  # [mm]
    assert np.mean(written.missed < 2.0) > 0.85  # most of every stroke got ink
    assert np.all(np.abs(written.ink[:, 2] - written.ink[0, 2]) < 1e-3)  # on the paper


def test_the_chisel_band_is_wider_than_the_line(written):
    spread = distance_to_strokes(written.band, written.strokes) * 1e3
    assert spread.max() > written.ink_error.max()


def test_distance_to_strokes_is_exact_on_a_square():
    square = [np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]], float)]
    points = np.array([[0.5, 0.5], [0.5, -0.2], [2.0, 1.0], [1.0, 0.3]])
    np.testing.assert_allclose(distance_to_strokes(points, square), [0.5, 0.2, 1.0, 0.0], atol=1e-15)


def test_bad_input_is_named_before_any_simulation():
    """``simulate_writing`` is not fuzzed (a call simulates for seconds): its bad input here."""
    from meiosis_lab.errors import InputError
    from meiosis_lab.marker.write_sim import plot_ink

    with pytest.raises(InputError, match="plan must be a WritingPlan"):
        simulate_writing("ME")
    plan = plan_writing("I")
    with pytest.raises(InputError, match="sim must be a SimArm"):
        simulate_writing(plan, sim="sim")
    with pytest.raises(InputError, match="result must be a WritingResult"):
        plot_ink({"ink": []})


def test_the_inked_result_counts_its_coverage(written):
    assert written.inked and written.covered == pytest.approx(np.mean(written.missed < 2.0))
    assert f"{written.covered:.0%} of the strokes inked within 2 mm" in written.summary()


def test_a_nib_that_never_touches_the_paper_says_so_with_finite_fields():
    """Issue 17: no ink gave ``inf`` in ``ink_error`` and ``missed``. A sheet planned 3 cm above
    the scene's paper writes in the air: a warning and the summary say what to check."""
    from meiosis_lab.errors import MeiosisWarning
    from meiosis_lab.marker.writing import Sheet
    from tests.fuzz_values import finite

    paper = Sheet.from_model()
    raised = Sheet(centre=paper.centre + [0.0, 0.0, 0.03], size=paper.size)
    with pytest.warns(MeiosisWarning, match="the nib never touched the paper"):
        result = simulate_writing(plan_writing("I", sheet=raised))
    assert not result.inked and len(result.ink) == 0 and result.covered == 0.0
    assert result.ink_error.shape == result.missed.shape == (0,)
    assert finite(result) and len(result.q) > 0
    assert result.summary().startswith("no ink: the nib never touched the paper")
    assert "press=0.002" in result.summary()


def test_distance_to_ink_samples_every_stroke_and_refuses_what_it_cannot_measure(rng):
    from meiosis_lab.errors import InputError
    from meiosis_lab.marker.ink import distance_to_ink

    square = 0.1 * np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]], float)  # [m]
    ink = rng.uniform(-0.05, 0.15, size=(7, 3))
    side = np.linspace(0, 1, 5)  # every 25 mm along each side, corners once
    samples = np.concatenate(
        [[[0.0, 0.0]]] + [a + np.outer(side[1:], b - a) for a, b in itertools.pairwise(square)]
    )
    reference = [min(np.hypot(*(s - i[:2])) for i in ink) for s in samples]
    np.testing.assert_allclose(distance_to_ink([square], ink, step=0.025), reference, atol=1e-16)
    assert distance_to_ink([square], square, step=0.025)[::4].max() == 0.0  # ink on every corner
    for strokes, ink_, step, message in (
        ([square], np.zeros((0, 2)), 0.025, "ink must be one or more points"),
        ([np.array([[0.0, 0.0], [20.0, 0.0]])], ink, 1e-5, "2e\\+06 samples, more than 1000000"),
        ([square], ink, float("nan"), "step must be"),
        ([square[:1]], ink, 0.025, "strokes must hold at least one polyline"),
    ):
        with pytest.raises(InputError, match=message):
            distance_to_ink(strokes, ink_, step)
