"""The joint error budget (report 4.3.4.a-c) carried to the tool and checked against 4.3.4."""

import math

import numpy as np
import pytest

from meiosis_lab import accuracy as acc
from meiosis_lab import fk, jacobian
from meiosis_lab import workspace as ws
from meiosis_lab.errors import InputError
from tests.conftest import random_q


def test_linear_bound_is_the_worst_box_corner_and_bounds_monte_carlo(arm, rng):
    for q in random_q(arm, rng, 5):
        lin = acc.linear_error(q)
        mc = acc.monte_carlo(q, n=3000, seed=1)
        # first order: the sampled worst case stays under the corner bound (to 2nd order terms)
        assert mc["max"].position <= lin.position * 1.01 + 1e-9
        assert mc["max"].orientation <= lin.orientation * 1.01 + 1e-9
        assert mc["max"].position > 0.6 * lin.position  # and comes close to it
        # a corner through the full FK moves the tool by the linear amount
        Jv = jacobian(q)[:3]
        corners = acc._CORNERS * acc.JOINT_ERROR_BUDGET
        e = acc._CORNERS[np.argmax(np.linalg.norm(corners @ Jv.T, axis=1))]
        dp = np.linalg.norm(fk(q + e * acc.JOINT_ERROR_BUDGET)[0] - fk(q)[0])
        assert abs(dp - lin.position) < 0.02 * lin.position


def test_covariance_matches_monte_carlo(arm, rng):
    q = random_q(arm, rng, 1)[0]
    Cp, Cw = acc.covariance(q)
    mc = acc.monte_carlo(q, n=20000, seed=2)
    assert math.isclose(np.sqrt(np.trace(Cp)), mc["rms"].position, rel_tol=0.05)
    assert math.isclose(np.sqrt(np.trace(Cw)), mc["rms"].orientation, rel_tol=0.05)
    assert np.all(np.linalg.eigvalsh(Cp) >= -1e-18)


@pytest.fixture(scope="module")
def section():
    return ws.cross_section(0.02, 300, wrist_tolerance=True, progress=False)


def test_budget_meets_repeatability_over_the_workspace(section):
    err = acc.error_map(section)
    pos, ang = err.mm_deg()
    assert np.isfinite(pos[section.dexterous]).all()
    assert 0.3 < np.nanmax(pos) < acc.REPEATABILITY_POSITION[1] * 1e3  # < 1.5 mm (4.3.4)
    assert np.nanmax(ang) < math.degrees(acc.REPEATABILITY_ORIENTATION)  # < 4 deg
    assert acc.meets_repeatability(err)


def test_reductions_needed_and_what_the_model_gives(arm, section):
    need = acc.required_reductions()
    res = math.degrees(arm.ax12a["resolution"])
    assert res == pytest.approx(300 / 1023)
    assert need[:3] == pytest.approx([res / 0.025, res / 0.025, res / 0.03])  # ~11.7, 11.7, 9.8
    assert need[3:] == pytest.approx([res / 0.29] * 3)  # ~1: one tick
    assert (arm.reductions[:3] < need[:3]).all()  # the model's 0.8, 1.5, 2.0 fall short
    model = acc.error_map(section, acc.joint_resolution())
    assert not acc.meets_repeatability(model)  # one tick at those reductions: > 1.5 mm
    assert np.nanmax(model.position) > acc.REPEATABILITY_POSITION[1]


@pytest.mark.parametrize("delta", [np.ones(5), [np.nan] * 6, -np.ones(6)])
def test_bad_budget(delta):
    with pytest.raises(InputError):
        acc.linear_error(np.zeros(6), delta)


def test_bad_input():
    with pytest.raises(InputError):
        acc.monte_carlo(np.zeros((2, 6)))
    with pytest.raises(InputError):
        acc.monte_carlo(np.zeros(6), n=0)
    with pytest.raises(InputError):
        acc.required_reductions(ticks=0)
