"""FK, Jacobian and IK against MuJoCo, finite differences and round trips."""

import mujoco
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import meiosis_lab as ml
from meiosis_lab.kinematics import kinematics_for
from tests.conftest import random_q


def mujoco_tool(arm, q, site="tool"):
    data = mujoco.MjData(arm.mj_model)
    out_p, out_R = [], []
    for qi in np.atleast_2d(q):
        data.qpos[arm.qpos_ids] = qi
        mujoco.mj_kinematics(arm.mj_model, data)
        s = arm.mj_model.site(site).id
        out_p.append(data.site_xpos[s].copy())
        out_R.append(data.site_xmat[s].reshape(3, 3).copy())
    return np.array(out_p), np.array(out_R)


def test_zero_pose_is_the_reports(arm):
    p, R = ml.fk(np.zeros(6))
    np.testing.assert_allclose(p, [0, 0.5825, 0.2208], atol=1e-15)
    np.testing.assert_allclose(R, np.eye(3), atol=1e-15)


def test_fk_equals_mujoco_at_1000_random_configurations(arm, rng):
    q = random_q(arm, rng, 1000)
    p, R = ml.fk(q)
    p_mj, R_mj = mujoco_tool(arm, q)
    assert np.abs(p - p_mj).max() < 1e-12
    assert ml.eigen_angle(R, R_mj).max() < 1e-12
    # one configuration through the scalar path equals the batch path
    p1, R1 = ml.fk(q[7])
    np.testing.assert_allclose(p1, p[7], atol=1e-15)
    np.testing.assert_allclose(R1, R[7], atol=1e-15)


def test_fk_marker_tip_and_wrist_centre_equal_mujoco(arm, rng):
    q = random_q(arm, rng, 200)
    p_tip, _ = ml.fk(q, tool="marker_tip")
    np.testing.assert_allclose(p_tip, mujoco_tool(arm, q, "marker_tip")[0], atol=1e-12)
    p, R = ml.fk(q)
    centre = p - arm.lengths["l5"] * R[:, :, 1]
    np.testing.assert_allclose(centre, mujoco_tool(arm, q, "wrist_centre")[0], atol=1e-12)


def test_fk_broadcasts_over_leading_dimensions(arm, rng):
    q = random_q(arm, rng, 12).reshape(3, 4, 6)
    p, R = ml.fk(q)
    assert p.shape == (3, 4, 3) and R.shape == (3, 4, 3, 3)
    np.testing.assert_allclose(p[2, 1], ml.fk(q[2, 1])[0], atol=1e-15)


def test_jacobian_equals_mj_jacsite(arm, rng):
    q = random_q(arm, rng, 200)
    J = ml.jacobian(q)
    model, data = arm.mj_model, mujoco.MjData(arm.mj_model)
    jacp, jacr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
    for qi, Ji in zip(q, J):
        data.qpos[arm.qpos_ids] = qi
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        mujoco.mj_jacSite(model, data, jacp, jacr, model.site("tool").id)
        expected = np.vstack([jacp[:, arm.dof_ids], jacr[:, arm.dof_ids]])
        assert np.abs(Ji - expected).max() < 1e-12


def test_jacobian_equals_finite_differences(arm, rng):
    h = 1e-6
    for q in random_q(arm, rng, 50):
        _p, R = ml.fk(q)
        J = ml.jacobian(q)
        for j in range(6):
            dq = np.zeros(6)
            dq[j] = h
            (pp, Rp), (pm, Rm) = ml.fk(q + dq), ml.fk(q - dq)
            np.testing.assert_allclose(J[:3, j], (pp - pm) / (2 * h), atol=1e-8)
            W = (Rp - Rm) / (2 * h) @ R.T  # skew matrix of the angular velocity
            np.testing.assert_allclose(J[3:, j], [W[2, 1], W[0, 2], W[1, 0]], atol=1e-8)


def _singular(q):
    return abs(np.sin(q[4])) < 1e-6


@settings(max_examples=300, deadline=None)
@given(st.tuples(*[st.floats(0.0, 1.0) for _ in range(6)]))
def test_ik_round_trip_property(u):
    arm = kinematics_for().model
    q = arm.limits[:, 0] + np.array(u) * (arm.limits[:, 1] - arm.limits[:, 0])
    p, R = ml.fk(q)
    solutions = ml.ik(p, R)
    assert 1 <= len(solutions) <= 8
    assert np.all(solutions >= arm.limits[:, 0]) and np.all(solutions <= arm.limits[:, 1])
    p2, R2 = ml.fk(solutions)
    assert np.abs(p2 - p).max() < 1e-9
    assert ml.eigen_angle(R2, R).max() < 1e-9
    if not _singular(q):
        diff = np.angle(np.exp(1j * (solutions - q)))  # equal up to whole turns
        assert np.abs(diff).max(axis=1).min() < 1e-7


def test_all_eight_branches_solve_the_pose(arm, rng):
    for q in random_q(arm, rng, 100):
        p, R = ml.fk(q)
        solutions = ml.ik(p, R, within_limits=False)
        assert len(solutions) == 8
        p2, R2 = ml.fk(solutions)
        assert np.abs(p2 - p).max() < 1e-9 and ml.eigen_angle(R2, R).max() < 1e-9
        assert len(np.unique(np.round(solutions, 6), axis=0)) == 8


def test_ik_batch_equals_single_pose_ik(arm, rng):
    q = random_q(arm, rng, 500)
    p, R = ml.fk(q)
    qs, ok = ml.ik_batch(p, R)
    assert qs.shape == (500, 8, 6) and ok.shape == (500, 8)
    assert np.isfinite(qs).all() and ok.any(axis=1).all()
    for i in range(0, 500, 7):
        np.testing.assert_allclose(qs[i][ok[i]], ml.ik(p[i], R[i]), atol=1e-12)


def test_ik_batch_marks_unreachable_poses_without_nan(arm):
    p = np.array([[0, 2.0, 0.2], [0, 0.4, 0.3]])
    qs, ok = ml.ik_batch(p, np.eye(3))
    assert not ok[0].any() and np.isfinite(qs).all()


def test_ik_nearest_returns_the_closest(arm, rng):
    for q in random_q(arm, rng, 50):
        p, R = ml.fk(q)
        best = ml.ik_nearest(p, R, q)
        assert np.abs(best - q).max() < 1e-7 or _singular(q)


def test_ik_at_exact_wrist_singularity_has_no_nan(arm):
    R = ml.rotz(0.3) @ ml.rotx(-0.5) @ ml.rotx(-np.pi)  # q4 + q6 free
    p = ml.fk(np.array([0.3, 0.7, -1.2, 0.0, -np.pi, 0.0]))[0]
    solutions = ml.ik(p, R)
    assert np.isfinite(solutions).all()
    p2, R2 = ml.fk(solutions)
    assert np.abs(p2 - p).max() < 1e-12 and ml.eigen_angle(R2, R).max() < 1e-12


def test_unreachable_pose_says_how_far(arm):
    p, R = ml.vector_to_pose([0, 900, 220.8, 0, 0, 0])
    with pytest.raises(ml.UnreachableError, match=r"mm out of reach") as info:
        ml.ik(p, R)
    assert isinstance(info.value, ValueError) and isinstance(info.value, ml.MeiosisError)
    assert "317.5 mm" in str(info.value)  # wrist centre 847.5 mm away, reach 530 mm


def test_pose_outside_joint_limits_names_the_joint(arm):
    # Straight arm pointing along +y: reachable with q3 = 0, but q3 <= -19.3 deg.
    p, R = ml.fk(np.array([0, 0.3, 0.0, 0, -0.5, 0]))
    with pytest.raises(ml.JointLimitError, match=r"q3 = .* outside its limits -150.6 to -19.3"):
        ml.ik(p, R)


@pytest.mark.parametrize(
    "p, R, message",
    [
        (np.zeros(2), np.eye(3), "shape"),
        ([np.nan, 0, 0], np.eye(3), "NaN"),
        ([0, 0.3, 0.2], np.full((3, 3), np.inf), "NaN or infinite"),
        ([0, 0.3, 0.2], 2 * np.eye(3), "not a rotation"),
    ],
)
def test_ik_bad_input(p, R, message):
    with pytest.raises(ml.InputError, match=message):
        ml.ik(p, R)
    with pytest.raises(ValueError, match=message):
        ml.ik_batch(p, R)


@pytest.mark.parametrize("q", [np.zeros(5), np.full(6, np.nan), np.array([0, 0, 0, 0, np.inf, 0])])
def test_fk_bad_input(q):
    with pytest.raises(ml.InputError):
        ml.fk(q)
    with pytest.raises(ml.InputError):
        ml.jacobian(q)


def test_ik_batch_speed_path_handles_many_shapes(arm, rng):
    q = random_q(arm, rng, 24).reshape(2, 3, 4, 6)
    p, R = ml.fk(q)
    qs, ok = ml.ik_batch(p, R)
    assert qs.shape == (2, 3, 4, 8, 6) and ok.shape == (2, 3, 4, 8)


def test_fk_frames_equal_mujoco_bodies(arm, rng):
    q = random_q(arm, rng, 50)
    r, T = ml.fk_frames(q)
    assert r.shape == (50, 6, 3) and T.shape == (50, 6, 3, 3)
    data = mujoco.MjData(arm.mj_model)
    names = ["link2", "link3", "link4", "link5"]  # bodies sit at r2, r3, r4, r5
    for qi, ri, Ti in zip(q, r, T):
        data.qpos[arm.qpos_ids] = qi
        mujoco.mj_kinematics(arm.mj_model, data)
        for k, name in enumerate(names, start=1):
            np.testing.assert_allclose(ri[k], data.body(name).xpos, atol=1e-12)
        for k in range(6):
            np.testing.assert_allclose(Ti[k], data.body(f"link{k + 1}").xmat.reshape(3, 3), atol=1e-12)
    np.testing.assert_allclose(r[:, 5], ml.fk(q)[0], atol=1e-15)


def test_check_joint_limits_names_the_joint(arm):
    q = arm.home.copy()
    assert ml.check_joint_limits(q) is not None
    q[4] = 0.0
    with pytest.raises(ml.JointLimitError, match=r"joint 5: 0.00 deg is outside its limits -180.0 to -1.6"):
        ml.check_joint_limits(q)
