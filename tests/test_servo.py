"""The servo model (eqs. 4-10, corrected): derived numbers against the model, identification
from synthetic step responses, the mapping into MuJoCo, and clear errors for bad data."""

import math

import mujoco
import numpy as np
import pytest

from meiosis_lab.dynamics import dynamics_for
from meiosis_lab.errors import InputError
from meiosis_lab.model import JOINTS, default_model
from meiosis_lab.servo import (
    DataError,
    ServoParams,
    apply_servos,
    compliance_kp,
    compliance_torque,
    fit_step,
    identify,
    overshoot_from_zeta,
    read_csv,
    step_metrics,
    step_response,
    write_csv,
    zeta_from_overshoot,
)

ARM = default_model()
TRUE = ServoParams.from_model().replace(rotor_inertia=2.0e-7, rotor_damping=2.0e-6, friction=0.0)
LOADS = np.repeat([0.0, 0.005, 0.01, 0.02, 0.04], 3)  # [kg m^2] on the horn
NAMES = ("rotor_inertia", "rotor_damping", "kp")


def synthetic_steps(servo, loads, quantise, seed=0, step=0.15, dt=0.002, length=1.5):
    rng, fits = np.random.default_rng(seed), []
    res = ARM.ax12a["resolution"]
    for J in loads:
        zeta, wn = servo.zeta_wn(J)
        t = np.arange(0, length, dt)
        start = rng.uniform(-0.5, 0.5) if quantise else 0.0
        goal = np.where(t >= 0.01, start + step, start)
        y = step_response(t, zeta, wn, start, start + step, t0=0.01)
        fits.append(fit_step(t, np.round(y / res) * res if quantise else y, goal))
    return fits


def test_defaults_match_the_models_derived_numbers():
    servo = ServoParams.from_model()
    for name, n in zip(JOINTS, ARM.reductions):
        c, dof = servo.at_joint(n), ARM.mj_model.joint(name).dofadr[0]
        act = ARM.mj_model.actuator(name).id
        assert c.kp == pytest.approx(ARM.mj_model.actuator_gainprm[act, 0], rel=1e-5)
        assert c.damping == pytest.approx(ARM.mj_model.dof_damping[dof], rel=1e-5)
        assert c.force_limit == pytest.approx(ARM.mj_model.actuator_forcerange[act, 1], rel=1e-5)
        assert c.friction == pytest.approx(ARM.mj_model.dof_frictionloss[dof], rel=1e-9)
        # eq. 7 (derived again) puts eta on the reflected inertia as on the damping; so does the model
        assert c.armature == pytest.approx(ARM.mj_model.dof_armature[dof], rel=1e-5)


def test_eq8_closed_form_matches_the_coefficients_of_eq7():
    s = TRUE.replace(kd=0.5)
    zeta, wn = s.zeta_wn(0.0)
    K, R, J, b, N = s.torque_constant, s.resistance, s.rotor_inertia, s.rotor_damping, s.gear_ratio
    assert wn**2 == pytest.approx(K * s.kp / (R * J * N), rel=1e-12)
    alpha = b / J + K**2 / (R * J) + K * s.kd / (R * J * N)
    assert 2 * zeta * wn == pytest.approx(alpha, rel=1e-12)


@pytest.mark.parametrize("load, kd", [(0.0, 0.0), (0.02, 0.3)])
def test_the_raw_motor_equations_integrate_to_the_derived_step_response(load, kd):
    """Eqs. 4 and 5 with the gearbox and the PD law, integrated as they stand (no algebra),
    against the closed form of eqs. 7-9."""
    from scipy.integrate import solve_ivp

    s = TRUE.replace(kd=kd)
    K, R, J, b, e, N = (
        s.torque_constant,
        s.resistance,
        s.rotor_inertia,
        s.rotor_damping,
        s.efficiency,
        s.gear_ratio,
    )

    def rhs(t, x):
        theta, omega = x
        V = s.kp * (0.1 - theta) - s.kd * omega  # PD on the horn angle
        i = (V - K * N * omega) / R  # eq. 5
        # eq. 4 with theta_m = N theta and tau_m = tau / (N eta), tau = J_m theta''
        return [omega, (K * i - b * N * omega) / (J * N + load / (N * e))]

    t = np.linspace(0, 1, 2001)
    raw = solve_ivp(rhs, (0, 1), [0.0, 0.0], t_eval=t, rtol=1e-11, atol=1e-13).y[0]
    zeta, wn = s.zeta_wn(load)
    np.testing.assert_allclose(raw, step_response(t, zeta, wn, 0.0, 0.1), atol=1e-8)


@pytest.mark.parametrize("start, final", [(0.2, 0.5), (1.0, -0.3)])
def test_step_metrics_up_and_down_from_any_start(start, final):
    t = np.arange(0, 3, 0.001)
    m = step_metrics(t, step_response(t, 0.4, 15.0, start, final))
    assert m.zeta == pytest.approx(0.4, rel=1e-3) and m.wn == pytest.approx(15.0, rel=1e-3)
    assert m.start == start and m.final == pytest.approx(final, abs=1e-6)


def test_compliance_controller_is_the_models_kp_on_average():
    ax = ARM.ax12a
    kp = compliance_kp(ax["stall_torque"], ax["resolution"])
    assert kp * 1.5**2 == pytest.approx(ARM.mj_model.actuator_gainprm[1, 0], rel=1e-5)
    tau = compliance_torque(np.array([0, 1, 1.5, 16, 32, 40, -40]), ax["stall_torque"], punch=0)
    assert tau[0] == tau[1] == 0 and tau[-2] == -tau[-1] == ax["stall_torque"]
    assert tau[3] == pytest.approx(ax["stall_torque"] * 15 / 32)


def test_step_metrics_of_an_exact_response():
    t = np.arange(0, 3, 0.001)
    m = step_metrics(t, step_response(t, 0.3, 20.0, 0.2, 0.5))
    assert m.overshoot == pytest.approx(overshoot_from_zeta(0.3), rel=1e-3)
    assert m.zeta == pytest.approx(0.3, rel=1e-3) and m.wn == pytest.approx(20.0, rel=1e-3)
    fine = np.arange(0, 3, 1e-5)
    outside = np.abs(step_response(fine, 0.3, 20.0, 0.2, 0.5) - 0.5) > 0.02 * 0.3
    assert m.settling_time == pytest.approx(fine[outside][-1], abs=2e-3)


def test_identification_without_noise_within_1_percent():
    ident = identify(LOADS, synthetic_steps(TRUE, LOADS, quantise=False))
    fitted, _se = ident.servo(TRUE)
    for name in NAMES:
        assert getattr(fitted, name) == pytest.approx(getattr(TRUE, name), rel=0.01), name


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_identification_with_quantisation_within_10_percent_and_covered(seed):
    ident = identify(LOADS, synthetic_steps(TRUE, LOADS, quantise=True, seed=seed))
    fitted, se = ident.servo(TRUE)
    for name in NAMES:
        error = abs(getattr(fitted, name) - getattr(TRUE, name))
        assert error < 0.10 * abs(getattr(TRUE, name)), name
        assert error < 3 * se[name], f"{name}: error {error:.3g} vs se {se[name]:.3g}"


def test_mapped_mujoco_joint_has_the_identified_overshoot_and_peak_time():
    ident = identify(LOADS, synthetic_steps(TRUE, LOADS, quantise=True))
    servo = ident.servo(TRUE)[0]
    mj = apply_servos(ARM, servo)
    data = mujoco.MjData(mj)
    mujoco.mj_resetDataKeyframe(mj, data, mj.key("home").id)
    for _ in range(500):
        mujoco.mj_step(mj, data)
    load = dynamics_for(ARM).H(ARM.home)[0, 0] - ARM.mj_model.dof_armature[ARM.dof_ids[0]]
    zeta, wn = servo.zeta_wn(load, ARM.reductions[0])
    t, q = [data.time], [data.qpos[0]]
    data.ctrl[mj.actuator("joint1").id] += 0.08
    for _ in range(2000):
        mujoco.mj_step(mj, data)
        t.append(data.time)
        q.append(data.qpos[0])
    m = step_metrics(np.array(t), np.array(q), np.r_[0.0, np.ones(len(t) - 1)])
    assert m.overshoot == pytest.approx(overshoot_from_zeta(zeta), rel=0.05)
    assert m.peak_time == pytest.approx(math.pi / (wn * math.sqrt(1 - zeta**2)), rel=0.05)
    assert ARM.mj_model.dof_armature[0] != mj.dof_armature[0]  # a copy; the model is unchanged


def test_csv_round_trip(tmp_path):
    t = np.linspace(0, 1, 50)
    path = write_csv(tmp_path / "s.csv", t, np.ones(50), np.sin(t), np.cos(t), comment="bench")
    data = read_csv(path)
    np.testing.assert_array_equal(data.position, np.sin(t))
    np.testing.assert_array_equal(data.load, np.cos(t))


@pytest.mark.parametrize(
    "t, y, message",
    [
        (np.arange(5.0), np.ones(5), "too few samples: 5"),
        (np.arange(50.0), np.r_[np.nan, np.ones(49)], "NaN"),
        (np.r_[np.arange(25.0), np.arange(25.0)], np.ones(50), "not strictly increasing"),
        (np.linspace(0, 3, 300), step_response(np.linspace(0, 3, 300), 1.5, 10.0), "no overshoot"),
    ],
)
def test_bad_data_gives_clear_errors(t, y, message):
    with pytest.raises(DataError, match=message):
        step_metrics(t, y)


def test_identification_needs_two_loads_and_csv_needs_its_header(tmp_path):
    fits = synthetic_steps(TRUE, [0.01, 0.01], quantise=False)
    with pytest.raises(DataError, match="at least 2 distinct"):
        identify([0.01, 0.01], fits)
    (tmp_path / "bad.csv").write_text("t,q\n0,1\n")
    with pytest.raises(DataError, match="header"):
        read_csv(tmp_path / "bad.csv")


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: compliance_kp(1.5, 0.0051, slope=0), r"slope 0\.0 \(1-254 ticks\)"),
        (lambda: compliance_kp(1.5, 0.0), r"resolution must be an encoder resolution"),
        (lambda: compliance_torque("3", 1.5), "error_ticks must be position errors"),
        (lambda: step_response(np.linspace(0, 1, 5), 0.5, 0.0), r"wn must be .* in \(0"),
        (lambda: step_response(np.linspace(0, 1, 5), -0.5, 10.0), r"zeta must be .* in \[0"),
        (lambda: overshoot_from_zeta(1.0), "zeta must be below 1"),
        (lambda: overshoot_from_zeta(np.nan), "zeta must be .* no NaN"),
        (lambda: zeta_from_overshoot(0.0), r"percent must be .* in \(0, 100\]"),
        (lambda: zeta_from_overshoot(100.0), "percent must be below 100"),
        (lambda: apply_servos("arm", TRUE), "model must be an ArmModel"),
        (lambda: apply_servos(ARM, {"joint1": 3.0}), "servos must be a ServoParams or a dict"),
        (lambda: identify(0.01, [(1.0, 2.0)]), r"loads must be inertial loads .* shape \(n,\)"),
        (lambda: identify([0.0, 0.01], [(1.0, np.nan), (1.0, 2.0)]), "fits must be .* no NaN"),
        (lambda: read_csv(3), "path must be the path of a file"),
        (lambda: read_csv("/nonexistent/run.csv"), "cannot be read as a servo record"),
        (lambda: write_csv("x.csv", "0 1 2", [0.0], [0.0]), "time must be samples"),
        (lambda: step_metrics(np.arange(50) * 1e-300, np.r_[0.0, np.ones(49)]), "closer than 1e-09 s"),
        (lambda: identify([0.0, 1e-300], [(1e-300, 1e-300)] * 2), "give no solution of eq. 10"),
    ],
)
def test_bad_arguments_name_what_is_wrong(call, message):
    with pytest.raises(InputError, match=message):
        call()
