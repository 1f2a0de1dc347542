"""``SimArm()`` with its defaults lands ``move_to`` within 1 mm and 1 deg of the target (report
4.3.3), or refuses the pose before anything moves with the torque reason (issue 13): a few of
``benchmarks/arrival_poses.py``'s random poses, judged the same way. Simulated time only: no
wall-clock bound, so a busy machine cannot fail it."""

import pathlib
import re
import sys

import pytest

import meiosis_lab as ml

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "benchmarks"))
import arrival_poses


@pytest.fixture(scope="module")
def sim():
    return ml.SimArm(record=False)


@pytest.mark.parametrize("k", range(4))
def test_move_to_lands_within_a_millimetre_and_a_degree_or_refuses(sim, k):
    _, target = arrival_poses.poses(4, seed=13)[k]
    result = arrival_poses.land(sim, target)
    assert result.outcome in ("landed", "refused"), result
    if result.outcome == "refused":
        assert re.search(r"joint\d would need \d+\.\d\d N m to hold this pose", result.reason)
        assert result.moved < 1e-3, result  # nothing moved
    else:
        assert result.mm <= 1.0 and result.deg <= 1.0, result
    assert sim.last_move is None or sim.last_move.still


def test_the_judge_sees_a_miss():
    """The bound is not vacuous: over 1 mm, over 1 deg, a miss or a refusal that moved fail."""
    Landing = arrival_poses.Landing
    assert Landing("landed", mm=0.99, deg=0.99).within
    assert not Landing("landed", mm=1.01, deg=0.1).within
    assert not Landing("landed", mm=0.1, deg=1.01).within
    assert not Landing("missed", reason="joint1 stopped").within
    assert Landing("refused", moved=0.0).within and not Landing("refused", moved=0.01).within
