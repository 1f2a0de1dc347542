"""Open-loop simulation (report 5.6): the derived equations beside MuJoCo's mj_step."""

import numpy as np
import pytest

from meiosis_lab import open_loop as S
from meiosis_lab.dynamics import dynamics_for
from meiosis_lab.errors import InputError


def wave(t, q, qd):
    """A torque for every joint [N m], of the size the servos give through their reductions."""
    return 0.3 * np.sin(2 * np.pi * t * np.array([0.5, 0.7, 1.1, 1.3, 1.7, 1.9]))


@pytest.mark.parametrize("integrator", ["semi_implicit", "rk4"])
def test_derived_and_mujoco_agree_over_2_s(arm, integrator):
    """Same model, same scheme (implicitfast or RK4), same torques: the two simulators agree
    to rounding, because the derived H and d + G equal MuJoCo's to 1e-16."""
    for qd0, torque in ((np.zeros(6), None), (np.array([0.5, -1, 1, 2, -2, 3]), wave)):
        ours, theirs = S.side_by_side(arm.home, qd0, torque, duration=2.0, dt=0.002, integrator=integrator)
        assert len(ours.t) == 1001 and np.array_equal(ours.t, theirs.t)
        assert np.abs(ours.q - theirs.q).max() < 1e-10
        assert np.abs(ours.qd - theirs.qd).max() < 1e-9
        assert np.abs(ours.q[-1] - ours.q[0]).max() > 0.5  # the arm really moved


def test_implicitfast_is_first_order_and_rk4_fourth(arm):
    """Against a fine RK4 reference, halving the step halves MuJoCo's implicitfast error
    (about 1 mrad after 1 s at 2 ms) and divides RK4's by 16."""
    ref = S.run_derived(arm.home, np.zeros(6), duration=1.0, dt=0.00025, integrator="rk4", coulomb=False)
    err_mj, err_rk = [], []
    for dt in (0.004, 0.002):
        k = int(round(dt / 0.00025))
        mj = S.run_mujoco(arm.home, np.zeros(6), duration=1.0, dt=dt)
        rk = S.run_derived(arm.home, np.zeros(6), duration=1.0, dt=dt, integrator="rk4", coulomb=False)
        err_mj.append(np.abs(mj.q - ref.q[::k]).max())
        err_rk.append(np.abs(rk.q - ref.q[::k]).max())
    assert 1.8 < err_mj[0] / err_mj[1] < 2.2 and err_mj[1] < 2e-3
    assert 12 < err_rk[0] / err_rk[1] < 20 and err_rk[1] < 1e-9


@pytest.mark.parametrize("integrator, order", [("rk4", 4), ("semi_implicit", 1)])
def test_energy_is_conserved_to_the_integrators_order(arm, integrator, order):
    dyn = dynamics_for()
    qd0 = np.array([1.0, -0.5, 0.8, 2.0, -1.0, 3.0])  # [rad/s]
    errors = []
    for dt in (0.004, 0.002):
        tr = S.run_derived(
            arm.home, qd0, duration=1.0, dt=dt, integrator=integrator, damping=False, coulomb=False
        )
        energy = dyn.energy(tr.q, tr.qd)
        errors.append(np.abs(energy - energy[0]).max())
    ratio = errors[0] / errors[1]
    assert 0.8 * 2**order < ratio < 1.25 * 2**order, (errors, ratio)


def test_friction_takes_energy_out(arm):
    dyn = dynamics_for()
    qd0 = np.array([1.0, -0.5, 0.8, 2.0, -1.0, 3.0])
    for damping, coulomb in ((True, False), (False, True), (True, True)):
        tr = S.run_derived(arm.home, qd0, duration=0.5, damping=damping, coulomb=coulomb)
        energy = dyn.energy(tr.q, tr.qd)
        assert np.isfinite(energy).all() and energy[-1] < energy[0] - 0.1


def test_torque_rows_and_bad_input(arm):
    rows = np.tile(wave(0.0, None, None) + 0.1, (50, 1))
    a = S.run_derived(arm.home, np.zeros(6), rows, duration=0.1)
    b = S.run_derived(arm.home, np.zeros(6), rows[0], duration=0.1)
    np.testing.assert_array_equal(a.q, b.q)
    with pytest.raises(InputError, match="torque"):
        S.run_derived(arm.home, np.zeros(6), np.zeros((3, 6)), duration=0.1)
    with pytest.raises(InputError, match="integrator"):
        S.run_derived(arm.home, np.zeros(6), integrator="leapfrog")
    with pytest.raises(InputError, match="dt"):
        S.run_derived(arm.home, np.zeros(6), dt=0.0)
    with pytest.raises(InputError, match="joint angles"):
        S.run_derived([np.nan] * 6, np.zeros(6))


def test_welded_fingers_are_fair_to_the_full_model(arm):
    """In the full model the fingers are slide joints tied by a soft equality (right follows
    left) and held by the gripper servo (kp 2.5e5 N/m, armature 134 kg): falling for 2 s, they
    move by ~1e-11 m and the arm follows the welded-finger model to ~1e-11 rad."""
    import mujoco

    m = mujoco.MjModel.from_xml_path(str(arm.path))
    m.actuator_gainprm[:6], m.actuator_biasprm[:6] = 0, 0  # arm servos off, gripper servo on
    m.opt.disableflags |= (
        mujoco.mjtDisableBit.mjDSBL_CONTACT
        | mujoco.mjtDisableBit.mjDSBL_LIMIT
        | mujoco.mjtDisableBit.mjDSBL_FRICTIONLOSS
    )
    data = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, data, m.key("home").id)
    fingers = [m.jnt_qposadr[m.joint(n).id] for n in ("finger_left", "finger_right")]
    start = data.qpos[fingers].copy()
    q = [data.qpos[arm.qpos_ids].copy()]
    for _ in range(1000):
        mujoco.mj_step(m, data)
        q.append(data.qpos[arm.qpos_ids].copy())
    welded = S.run_mujoco(arm.home, np.zeros(6), duration=2.0, dt=m.opt.timestep)
    assert np.abs(np.array(q) - welded.q).max() < 1e-9
    assert np.abs(data.qpos[fingers] - start).max() < 1e-9
