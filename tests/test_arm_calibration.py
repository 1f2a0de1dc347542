"""The kinematic calibration (report 4.3.3.a) where the arms read it: ``SimArm`` and ``RealArm``
take ``kinematic_calibration=`` (a ``Calibration`` or its TOML file), apply its zero offsets at
their boundary and its lengths in ``move_to``'s IK.

The reference is independent of the arms' own beliefs: MuJoCo's tool site on the "true" arm
(a model with other link lengths, servos that misreport their joints), and the emulated bus's
own joint angles.
"""

import numpy as np
import pytest

import meiosis_lab as ml
from meiosis_lab import calibration as kc
from meiosis_lab.hardware import EmulatedBus, RealArm, ServoMounting, save_calibration
from meiosis_lab.hardware.driver.servo_mounting import SERVOS
from meiosis_lab.model import default_model
from meiosis_lab.sim import SimArm

MODEL = default_model()
TIP = float(MODEL.marker_tip[1])
ERRORS = np.radians([1.0, -1.5, 1.2, -0.8, 1.0, 0.6])  # the simulated servos' zero errors
TRUE_LENGTHS = {
    **MODEL.lengths,
    "l1": MODEL.lengths["l1"] + 0.002,
    "l2": MODEL.lengths["l2"] + 0.004,
    "l3": MODEL.lengths["l3"] - 0.003,
}
TARGET_Q = np.radians([25, 75, -95, 20, -55, 15])


@pytest.fixture(scope="module")
def true_model():
    """The arm as built: other lengths, and no gravity, so only geometry separates the arms
    (a position servo's sag is lab 08's subject)."""
    model = kc.apply_calibration(kc.Calibration(np.zeros(6), TRUE_LENGTHS, TIP))
    model.mj_model.opt.gravity[:] = 0.0
    return model


def built_arm(true_model, **options):
    return SimArm(scene=False, model=true_model, zero_errors=ERRORS, settle=2.0, record=False, **options)


def tool_pose(sim):
    """Where the simulated arm's tool really is: MuJoCo's ``tool`` site [m]."""
    site = sim.data.site("tool")
    return site.xpos.copy(), site.xmat.reshape(3, 3).copy()


@pytest.fixture(scope="module")
def identified(true_model, tmp_path_factory):
    """Calibrate as a student would: move the miscalibrated arm to 12 configurations, read its
    (wrong) joint angles, measure the tool (here: MuJoCo's site), fit, save the TOML."""
    rng = np.random.default_rng(7)
    sim = built_arm(true_model)
    reported, points, rotations = [], [], []
    for dq in rng.uniform(-1, 1, (12, 6)) * np.radians([40, 20, 20, 60, 30, 60]):
        sim.move_joints(MODEL.home + dq)
        p, R = tool_pose(sim)
        reported.append(sim.q)
        points.append(p + R @ MODEL.marker_tip)
        rotations.append(R)
    fit = kc.calibrate(np.array(reported), np.array(points), np.array(rotations))
    return fit, kc.save(fit, tmp_path_factory.mktemp("cal") / "kinematic.toml")


def test_the_fit_finds_the_injected_offsets(identified):
    fit, _ = identified
    print("offsets found - injected [deg]:", np.round(np.degrees(fit.offsets - ERRORS), 3))
    assert np.abs(fit.offsets - ERRORS).max() < np.radians(0.1)
    L, true = fit.lengths, TRUE_LENGTHS  # l3 and l4 lie along one axis: only their sum shows
    assert L["l2"] == pytest.approx(true["l2"], abs=3e-4)
    assert L["l3"] + L["l4"] == pytest.approx(true["l3"] + true["l4"], abs=3e-4)
    assert L["lb"] + L["l1"] == pytest.approx(true["lb"] + true["l1"], abs=3e-4)


def test_a_calibrated_simarm_reaches_a_pose_better_than_without(true_model, identified):
    _, path = identified
    target = ml.pose_to_vector(*ml.fk(TARGET_Q))  # [mm, deg]
    p_goal, R_goal = ml.vector_to_pose(target)
    errors = {}
    for name, option in (("plain", None), ("calibrated", path)):
        sim = built_arm(true_model, kinematic_calibration=option)
        sim.move_to(target)
        p, R = tool_pose(sim)
        errors[name] = (1e3 * np.linalg.norm(p - p_goal), np.degrees(ml.eigen_angle(R, R_goal)))
    print({k: f"{mm:.2f} mm, {deg:.2f} deg" for k, (mm, deg) in errors.items()})
    assert errors["plain"][0] > 5 and errors["plain"][1] > 0.5
    assert errors["calibrated"][0] < 0.2 * errors["plain"][0] and errors["calibrated"][0] < 1.5
    assert errors["calibrated"][1] < 0.5 * errors["plain"][1]


def test_a_calibrated_simarm_reports_true_angles(true_model, identified):
    fit, path = identified
    sim = built_arm(true_model, kinematic_calibration=fit)
    true_angles = sim.data.qpos[sim.arm.qpos_ids]
    np.testing.assert_allclose(sim.q, true_angles, atol=np.radians(0.1))
    plain = built_arm(true_model)
    np.testing.assert_allclose(plain.q, true_angles - ERRORS, atol=1e-12)
    from_file = built_arm(true_model, kinematic_calibration=path)
    assert from_file.kinematic_model.lengths == pytest.approx(fit.lengths, abs=1e-6)  # [m]
    np.testing.assert_allclose(from_file.kinematic_calibration.offsets, fit.offsets)


def test_a_bad_calibration_argument_is_refused(tmp_path):
    with pytest.raises(ml.InputError, match="kinematic_calibration must be None"):
        SimArm(scene=False, kinematic_calibration=42)
    (tmp_path / "bad.toml").write_text("[offsets]\njoint1 = 0.0\n")
    with pytest.raises(ml.InputError, match="is not a calibration file"):
        SimArm(scene=False, kinematic_calibration=tmp_path / "bad.toml")


# -- RealArm on the emulated bus ------------------------------------------------------------

OFFSETS = np.radians([2.0, -1.5, 1.0, -2.0, 1.5, 2.5])  # [rad] several ticks at every joint


@pytest.fixture(scope="module")
def misreporting_bus(tmp_path_factory):
    """Servos mounted so that with the default servo calibration each reads its joint's angle
    minus ``OFFSETS``: ticks at angle 0 moved by ``-direction * reduction * dq / resolution``."""
    default = ServoMounting.default(MODEL)
    mounted = default
    for joint, name, dq in zip(default.joints(MODEL), SERVOS, OFFSETS):
        mounted = mounted.replace(
            name, offset=round(joint.offset - joint.direction * joint.reduction * dq / joint.resolution, 3)
        )
    path = save_calibration(mounted, tmp_path_factory.mktemp("mount") / "mounted.toml")
    with EmulatedBus(calibration=path) as emu:
        yield emu


def test_realarm_applies_the_offsets_at_its_boundary(misreporting_bus):
    emu = misreporting_bus
    tick = np.array([j.resolution / j.reduction for j in ServoMounting.default(MODEL).joints(MODEL)[:6]])
    cal = kc.Calibration(OFFSETS, {**MODEL.lengths, "l2": MODEL.lengths["l2"] + 0.006}, TIP)
    with RealArm(emu.port) as plain:
        plain.move_joints(TARGET_Q)
        off = np.array(emu.state()["coords"][:6]) - TARGET_Q
    assert np.all(np.abs(off - OFFSETS) <= 3 * tick)  # the plain arm misses by the offsets
    with RealArm(emu.port, kinematic_calibration=cal) as arm:
        arm.move_joints(TARGET_Q)
        true_angles = np.array(emu.state()["coords"][:6])
        assert np.all(np.abs(true_angles - TARGET_Q) <= 3 * tick)
        assert np.all(np.abs(arm.q - true_angles) <= 1.5 * tick)
        # move_to solves IK on the model with the identified lengths
        target = ml.pose_to_vector(*ml.fk(TARGET_Q + np.radians([-10, 5, -5, 0, 5, 0])))
        arm.move_to(target)
        reached = np.array(emu.state()["coords"][:6])
    p, R = ml.vector_to_pose(target)
    calibrated_ik = ml.ik_nearest(p, R, TARGET_Q, model=arm.kinematic_model)
    nominal_ik = ml.ik_nearest(p, R, TARGET_Q)
    assert np.abs((calibrated_ik - nominal_ik) / tick).max() > 4  # [ticks]: the lengths matter
    assert np.all(np.abs(reached - calibrated_ik) <= 3 * tick)
    assert arm.kinematic_model.lengths["l2"] == pytest.approx(MODEL.lengths["l2"] + 0.006)
