"""The derived equations of motion (report 5.5) against MuJoCo, and their properties."""

import mujoco
import numpy as np
import pytest

from meiosis_lab.dynamics import dynamics_for
from meiosis_lab.open_loop import locked_model
from tests.conftest import random_q

N = 1000


@pytest.fixture(scope="module")
def dyn():
    return dynamics_for()


def mujoco_state(arm, q, qd):
    """MuJoCo's full model with the fingers at home and still, the arm at (q, qd)."""
    m = arm.mj_model
    data = mujoco.MjData(m)
    data.qpos[:] = m.key_qpos[m.key("home").id]
    data.qpos[arm.qpos_ids], data.qvel[arm.dof_ids] = q, qd
    mujoco.mj_forward(m, data)
    M = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, data, M)
    return data, M[np.ix_(arm.dof_ids, arm.dof_ids)]


def test_h_and_bias_equal_mujoco_at_1000_random_states(arm, dyn, rng):
    q, qd = random_q(arm, rng, N), rng.normal(scale=2.0, size=(N, 6))
    H, bias = dyn.H(q), dyn.bias(q, qd)
    worst_H = worst_b = 0.0
    for k in range(N):
        data, M = mujoco_state(arm, q[k], qd[k])
        b = data.qfrc_bias[arm.dof_ids]
        worst_H = max(worst_H, np.abs(H[k] - M).max() / np.abs(M).max())
        worst_b = max(worst_b, np.abs(bias[k] - b).max() / np.abs(b).max())
    assert worst_H < 1e-12 and worst_b < 1e-12, (worst_H, worst_b)
    # the single-state (math) path equals the batch (numpy) path
    np.testing.assert_allclose(dyn.H(q[3]), H[3], rtol=0, atol=1e-15)
    np.testing.assert_allclose(dyn.bias(q[3], qd[3]), bias[3], rtol=0, atol=1e-14)


def test_locked_model_is_the_same_arm(arm, dyn, rng):
    m = locked_model()
    assert m.nv == 6 and m.nu == 0 and m.neq == 0
    data = mujoco.MjData(m)
    for qk, qdk in zip(random_q(arm, rng, 20), rng.normal(size=(20, 6))):
        data.qpos[:], data.qvel[:] = qk, qdk
        mujoco.mj_forward(m, data)
        M = np.zeros((6, 6))
        mujoco.mj_fullM(m, data, M)
        np.testing.assert_allclose(dyn.H(qk), M, rtol=0, atol=1e-12 * np.abs(M).max())
        np.testing.assert_allclose(dyn.bias(qk, qdk), data.qfrc_bias, rtol=0, atol=1e-13)


def test_h_is_symmetric_positive_definite(arm, dyn, rng):
    H = dyn.H(random_q(arm, rng, N))
    assert np.array_equal(H, np.swapaxes(H, -1, -2))
    assert np.linalg.eigvalsh(H).min() > 0


def _dH(dyn, q, h=1e-30):
    """∂H/∂q_k by complex step (exact to rounding): dH[..., k, i, j]."""
    out = []
    for k in range(6):
        qc = q.astype(complex)
        qc[..., k] += 1j * h
        res = dyn.np.mass_matrix(*np.moveaxis(qc, -1, 0))
        res = np.stack(np.broadcast_arrays(*res, qc[..., 0]), axis=-1)[..., :36]
        out.append(res.imag.reshape(q.shape[:-1] + (6, 6)) / h)
    return np.stack(out, axis=-3)


def test_hdot_minus_2c_is_skew_and_c_qd_is_d(arm, dyn, rng):
    q, qd = random_q(arm, rng, 200), rng.normal(scale=2.0, size=(200, 6))
    dH = _dH(dyn, q)  # [n, k, i, j]
    # Christoffel symbols Γ_ijk = ½ (∂_k H_ij + ∂_j H_ik - ∂_i H_jk), C_ij = Σ_k Γ_ijk qd_k
    gamma = 0.5 * (np.einsum("nkij->nijk", dH) + np.einsum("njik->nijk", dH) - np.einsum("nijk->nijk", dH))
    C = np.einsum("nijk,nk->nij", gamma, qd)
    Hdot = np.einsum("nkij,nk->nij", dH, qd)
    N_ = Hdot - 2 * C
    scale = np.abs(Hdot).max()
    assert np.abs(N_ + np.swapaxes(N_, 1, 2)).max() < 1e-12 * scale
    d = dyn.d(q, qd)
    assert np.abs(np.einsum("nij,nj->ni", C, qd) - d).max() < 1e-12 * np.abs(d).max()
    # and d + G is the bias
    np.testing.assert_allclose(dyn.bias(q, qd), d + dyn.G(q), rtol=0, atol=1e-14)


def test_g_is_the_gradient_of_the_potential(arm, dyn, rng):
    q = random_q(arm, rng, 200)
    h = 1e-6  # [rad] central differences: error ~ h² U''' ~ 1e-12
    grad = np.stack(
        [(dyn.potential(q + h * e) - dyn.potential(q - h * e)) / (2 * h) for e in np.eye(6)], axis=-1
    )
    G = dyn.G(q)
    assert np.abs(grad - G).max() < 1e-8 * np.abs(G).max()
    np.testing.assert_allclose(G, dyn.bias(q, np.zeros_like(q)), rtol=0, atol=1e-15)


def test_energy_equals_mujocos(arm, dyn, rng):
    m = locked_model()
    m.opt.enableflags |= mujoco.mjtEnableBit.mjENBL_ENERGY
    data = mujoco.MjData(m)
    offsets = []
    for qk, qdk in zip(random_q(arm, rng, 50), rng.normal(size=(50, 6))):
        data.qpos[:], data.qvel[:] = qk, qdk
        mujoco.mj_forward(m, data)
        assert abs(dyn.kinetic(qk, qdk) - data.energy[1]) < 1e-13
        offsets.append(dyn.potential(qk) - data.energy[0])
    # MuJoCo also counts the fixed base body: a constant
    assert np.ptp(offsets) < 1e-13


def test_viscous_friction_is_mujocos_damping(arm, dyn, rng):
    m = locked_model()
    data = mujoco.MjData(m)
    for qk, qdk in zip(random_q(arm, rng, 20), rng.normal(size=(20, 6))):
        data.qpos[:], data.qvel[:] = qk, qdk
        mujoco.mj_forward(m, data)
        viscous, _coulomb = dyn.friction(qdk)
        np.testing.assert_allclose(-viscous, data.qfrc_passive, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(dyn.damping, arm.mj_model.dof_damping[arm.dof_ids])
    np.testing.assert_array_equal(dyn.frictionloss, arm.mj_model.dof_frictionloss[arm.dof_ids])


def test_coulomb_friction_is_mujocos_frictionloss_while_sliding(arm, dyn, rng):
    """MuJoCo's friction loss is a soft constraint, |force| <= f, solved with the rest of the
    dynamics: while a joint slides it saturates at -f sgn(qd), which is eq. 1's C sgn(qd);
    near zero velocity it is smaller (MuJoCo can stick, a sign function cannot)."""
    m = locked_model()
    m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT | mujoco.mjtDisableBit.mjDSBL_LIMIT
    data = mujoco.MjData(m)
    for qk in random_q(arm, rng, 20):
        qdk = rng.choice([-1.0, 1.0], size=6) * rng.uniform(0.5, 2.0, size=6)  # [rad/s]
        data.qpos[:], data.qvel[:] = qk, qdk
        mujoco.mj_forward(m, data)
        _viscous, coulomb = dyn.friction(qdk)
        np.testing.assert_allclose(-coulomb, data.qfrc_constraint, rtol=0, atol=1e-12)
        np.testing.assert_allclose(dyn.forward(qk, qdk, np.zeros(6)), data.qacc, rtol=1e-12, atol=1e-12)
        data.qvel[:] = 1e-6 * qdk  # nearly still: the constraint force is below f
        mujoco.mj_forward(m, data)
        assert (np.abs(data.qfrc_constraint) <= dyn.frictionloss + 1e-15).all()


def test_inverse_and_forward_dynamics_are_inverse(arm, dyn, rng):
    q, qd, tau = random_q(arm, rng, 100), rng.normal(size=(100, 6)), rng.normal(size=(100, 6))
    for friction in (True, False):
        qdd = dyn.forward(q, qd, tau, friction=friction)
        np.testing.assert_allclose(dyn.inverse(q, qd, qdd, friction=friction), tau, atol=1e-12)
        np.testing.assert_allclose(dyn.forward(q[5], qd[5], tau[5], friction=friction), qdd[5], atol=1e-12)
    h = 0.002  # [s] (H + h B) qdd = tau - d - G - B qd
    qdd = dyn.forward(q, qd, tau, friction=True, h=h)
    lhs = np.einsum("nij,nj->ni", dyn.H(q), qdd) + h * dyn.damping * qdd
    rhs = tau - dyn.bias(q, qd) - dyn.damping * qd - dyn.frictionloss * np.sign(qd)
    np.testing.assert_allclose(lhs, rhs, atol=1e-12)


def test_batches_broadcast(arm, dyn, rng):
    q = random_q(arm, rng, 12).reshape(3, 4, 6)
    assert dyn.H(q).shape == (3, 4, 6, 6)
    assert dyn.bias(q, np.zeros(6)).shape == (3, 4, 6)
    assert dyn.potential(q).shape == (3, 4) and dyn.energy(q, q).shape == (3, 4)
    np.testing.assert_allclose(dyn.G(q)[2, 1], dyn.G(q[2, 1]), atol=1e-15)
