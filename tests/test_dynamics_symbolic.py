"""The report's forms of the dynamics (5.5, eqs. 2-3, U) against the fast programs."""

import inspect

import numpy as np
import pytest

from meiosis_lab.dynamics import dynamics_for
from meiosis_lab.symbolic import chain
from meiosis_lab.symbolic import dynamics as sd
from tests.conftest import random_q


@pytest.fixture(scope="module")
def dyn():
    return dynamics_for()


def test_eq2_and_textbook_mass_matrices_equal_the_fast_one(arm, dyn, rng):
    for q in random_q(arm, rng, 3):
        values = sd.symbol_values(dyn.numbers, q)
        H = dyn.H(q)
        for form in (sd.mass_matrix, sd.textbook_mass_matrix):
            np.testing.assert_allclose(np.array(form(values=values), dtype=float), H, rtol=0, atol=1e-14)


def test_body_jacobians_give_body_angular_velocity(arm, dyn, rng):
    """Eq. 2's J_B: S(ω_B) = Tᵀ Ṫ and ṙ_B, checked against a finite-difference motion."""
    c = chain()
    Js = sd.body_jacobians(c)
    q0, qd = random_q(arm, rng, 1)[0], rng.normal(size=6)
    dt = 1e-6  # [s]

    def at(q):
        return sd.symbol_values(dyn.numbers, q)

    for k, J in enumerate(Js):

        def T(q, k=k):
            return np.array(c.T[k].xreplace(at(q)), dtype=float)

        def r(q, k=k):
            return np.array(c.r[min(k, 4)].xreplace(at(q)), dtype=float).ravel()

        Tdot = (T(q0 + dt * qd) - T(q0 - dt * qd)) / (2 * dt)
        S = T(q0).T @ Tdot
        twist = np.array(J.xreplace(at(q0)), dtype=float) @ qd
        np.testing.assert_allclose(twist[:3], [S[2, 1], S[0, 2], S[1, 0]], atol=1e-8)
        np.testing.assert_allclose(twist[3:], (r(q0 + dt * qd) - r(q0 - dt * qd)) / (2 * dt), atol=1e-8)


def test_symbolic_gravity_and_potential_equal_the_fast_ones(arm, dyn, rng):
    U, G = sd.potential_energy(), sd.gravity_vector()
    for q in random_q(arm, rng, 3):
        values = sd.symbol_values(dyn.numbers, q)
        assert abs(float(U.xreplace(values)) - dyn.potential(q)) < 1e-14
        np.testing.assert_allclose(
            np.array(G.xreplace(values), dtype=float).ravel(), dyn.G(q), rtol=0, atol=1e-14
        )


def test_kinetic_energy_and_friction_forms(arm, dyn, rng):
    q, qd = random_q(arm, rng, 1)[0], rng.normal(size=6)
    values = sd.symbol_values(dyn.numbers, q, qd)
    K = sd.kinetic_energy(sd.mass_matrix(values=values)).xreplace(values)
    assert abs(float(K) - dyn.kinetic(q, qd)) < 1e-14
    for form, fast in zip(sd.friction_torques(), dyn.friction(qd)):
        np.testing.assert_allclose(np.array(form.xreplace(values), dtype=float).ravel(), fast, rtol=1e-15)


def test_eq3_coriolis_equals_the_fast_one(arm, dyn, rng):
    """Eq. 3, summed over the bodies with J̇_B γ̇, equals recursive Newton-Euler's d."""
    q, qd = random_q(arm, rng, 1)[0], rng.normal(scale=2.0, size=6)
    d = sd.coriolis_vector(values=sd.symbol_values(dyn.numbers, q, qd))
    fast = dyn.d(q, qd)
    np.testing.assert_allclose(
        np.array(d, dtype=float).ravel(), fast, rtol=0, atol=1e-13 * np.abs(fast).max()
    )


def test_printed_mass_matrix_is_short_and_ignores_q1(arm, dyn, rng):
    """The numbers are substituted before printing, so zeros vanish from the code; and H
    does not depend on the base joint's angle."""
    assert len(inspect.getsource(dyn.math.mass_matrix).splitlines()) < 200
    q = random_q(arm, rng, 10)
    turned = q.copy()
    turned[:, 0] = rng.uniform(-np.pi, np.pi, 10)
    np.testing.assert_array_equal(dyn.H(q), dyn.H(turned))
