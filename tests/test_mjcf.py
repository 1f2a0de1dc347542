"""The MJCF of MEIOSIS: it compiles, steps without warnings, and says what the report says.

``models/meiosis/meiosis.xml`` holds every number of the arm (DESIGN.md, "One source of truth").
These tests read only the compiled ``mujoco.MjModel`` and hold it to the design report (4.3.5.a
lengths, 4.3.6.a joint limits, 4.3.7.a gripper) and to the derivations written down in
``models/meiosis/README.md``. Like Menagerie's ``test/model_test.py``, every file is stepped under
random controls and must not raise a single MuJoCo warning.
"""

import pathlib

import mujoco
import numpy as np
import pytest

MODEL_DIR = pathlib.Path(__file__).resolve().parents[1] / "models" / "meiosis"
ARM = MODEL_DIR / "meiosis.xml"
SCENE = MODEL_DIR / "scene.xml"
FILES = pytest.mark.parametrize("path", [ARM, SCENE], ids=["meiosis.xml", "scene.xml"])

JOINTS = tuple(f"joint{i}" for i in range(1, 7))
BODIES = tuple(f"link{i}" for i in range(1, 7))
ACTUATORS = JOINTS + ("gripper",)
AXES = ((0, 0, 1), (1, 0, 0), (1, 0, 0), (0, 1, 0), (1, 0, 0), (0, 1, 0))  # report 5.2
LIMITS_DEG = (
    (-180, 180),
    (-9.7, 177.5),
    (-150.6, -19.3),
    (-180, 180),
    (-180, -1.6),
    (-180, 180),
)  # report 4.3.6.a
LINK_ONE, L2, L3, L4, L5 = 0.2208, 0.250, 0.200, 0.080, 0.0525  # report 4.3.5.a [m]
MARKER_DIAMETER = 0.018  # report 4.3.7.a [m]
SIM_TIME = 3.0  # [s]


@pytest.fixture(scope="module")
def arm():
    return mujoco.MjModel.from_xml_path(str(ARM))


@pytest.fixture(scope="module")
def scene():
    return mujoco.MjModel.from_xml_path(str(SCENE))


def numeric(model, name):
    """One value of the model's <custom> block."""
    return float(model.numeric_data[model.numeric_adr[model.numeric(name).id]])


def at_zero(model):
    """Data after forward kinematics at q = 0 (every joint, fingers closed)."""
    data = mujoco.MjData(model)
    data.qpos[:] = 0.0
    mujoco.mj_kinematics(model, data)
    return data


def anchor(model, data, joint):
    return data.xanchor[model.joint(joint).id]


def rot(axis, angle):
    """Rotation about the unit base axis x, y or z, as in DESIGN.md (Rx, Ry, Rz)."""
    c, s = np.cos(angle), np.sin(angle)
    i = "xyz".index(axis)
    j, k = (i + 1) % 3, (i + 2) % 3
    r = np.eye(3)
    r[j, j], r[j, k], r[k, j], r[k, k] = c, -s, s, c
    return r


def warnings_of(data):
    return {mujoco.mjtWarning(i).name: n for i, n in enumerate(data.warning.number) if n}


# --- compiling and stepping -------------------------------------------------------------------


@FILES
def test_compiles(path):
    model = mujoco.MjModel.from_xml_path(str(path))
    assert model.nu == len(ACTUATORS)
    assert model.opt.timestep == 0.002
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST


@FILES
@pytest.mark.parametrize("start", ["qpos0", "home"])
def test_steps_without_warnings(path, start):
    """3 s under random goals inside every ctrlrange, held 0.1 s each: no MuJoCo warning."""
    model = mujoco.MjModel.from_xml_path(str(path))
    data = mujoco.MjData(model)
    if start == "home":
        mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    rng = np.random.default_rng(7)
    low, high = model.actuator_ctrlrange.T
    hold = round(0.1 / model.opt.timestep)
    step = 0
    while data.time < SIM_TIME:
        if step % hold == 0:
            data.ctrl[:] = rng.uniform(low, high)
        mujoco.mj_step(model, data)
        step += 1
    assert not warnings_of(data), f"MuJoCo warnings: {warnings_of(data)}"
    assert np.all(np.isfinite(data.qpos))


# --- the kinematic skeleton (report 4.3.5.a and 5.2) ------------------------------------------


def test_link_lengths_match_report(arm):
    data = at_zero(arm)
    base = data.xpos[arm.body("base").id]
    wrist = data.site_xpos[arm.site("wrist_centre").id]
    tool = data.site_xpos[arm.site("tool").id]
    np.testing.assert_allclose(base, 0.0, atol=1e-12)
    np.testing.assert_allclose(anchor(arm, data, "joint2") - base, [0, 0, LINK_ONE], atol=1e-12)
    np.testing.assert_allclose(
        anchor(arm, data, "joint3") - anchor(arm, data, "joint2"), [0, L2, 0], atol=1e-12
    )
    np.testing.assert_allclose(
        anchor(arm, data, "joint4") - anchor(arm, data, "joint3"), [0, L3, 0], atol=1e-12
    )
    np.testing.assert_allclose(
        anchor(arm, data, "joint5") - anchor(arm, data, "joint4"), [0, L4, 0], atol=1e-12
    )
    np.testing.assert_allclose(tool - wrist, [0, L5, 0], atol=1e-12)
    # Axes 4, 5 and 6 meet at the wrist centre; joint 1 sits on the base axis.
    np.testing.assert_allclose(anchor(arm, data, "joint5"), wrist, atol=1e-12)
    np.testing.assert_allclose(anchor(arm, data, "joint6"), wrist, atol=1e-12)
    np.testing.assert_allclose(anchor(arm, data, "joint1")[:2], 0.0, atol=1e-12)


def test_tool_point_at_zero_pose(arm):
    data = at_zero(arm)
    np.testing.assert_allclose(data.site_xpos[arm.site("tool").id], [0, 0.5825, 0.2208], atol=1e-12)


def test_frames_are_parallel_and_axes_are_the_reports(arm):
    for body in BODIES + ("gripper", "finger_left", "finger_right"):
        np.testing.assert_array_equal(arm.body(body).quat, [1, 0, 0, 0], err_msg=body)
    for joint, body, axis in zip(JOINTS, BODIES, AXES):
        j = arm.joint(joint)
        assert j.type == mujoco.mjtJoint.mjJNT_HINGE
        assert arm.body(int(j.bodyid[0])).name == body
        np.testing.assert_array_equal(j.axis, axis, err_msg=joint)
        np.testing.assert_array_equal(j.pos, 0.0, err_msg=joint)
    for site in ("tool", "marker_tip", "wrist_centre"):
        np.testing.assert_array_equal(arm.site(site).quat, [1, 0, 0, 0], err_msg=site)


def test_chain_is_the_design_chain(arm):
    """At random q, link frames are Rz Rx Rx Ry Rx Ry and the tool is the sum of link vectors."""
    rng = np.random.default_rng(3)
    data = mujoco.MjData(arm)
    lo, hi = np.deg2rad(LIMITS_DEG).T
    lb = arm.body("link1").pos[2]
    links = [
        np.array(v)
        for v in ([0, 0, LINK_ONE - lb], [0, L2, 0], [0, L3, 0], [0, L4, 0], [0, 0, 0], [0, L5, 0])
    ]
    for _ in range(20):
        q = rng.uniform(lo, hi)
        data.qpos[:6] = q
        mujoco.mj_kinematics(arm, data)
        r, p = np.eye(3), np.array([0, 0, lb])
        for k, (axis, link) in enumerate(zip("zxxyxy", links)):
            r = r @ rot(axis, q[k])
            np.testing.assert_allclose(data.xmat[arm.body(BODIES[k]).id].reshape(3, 3), r, atol=1e-12)
            p = p + r @ link
        np.testing.assert_allclose(data.site_xpos[arm.site("tool").id], p, atol=1e-12)


def test_joint_ranges_match_report(arm):
    for joint, (lo, hi) in zip(JOINTS, LIMITS_DEG):
        j = arm.joint(joint)
        assert arm.jnt_limited[j.id]
        np.testing.assert_allclose(j.range, np.deg2rad([lo, hi]), rtol=0, atol=1e-12, err_msg=joint)
    for finger in ("finger_left", "finger_right"):
        assert arm.jnt_limited[arm.joint(finger).id]


# --- masses, inertias, servo numbers -----------------------------------------------------------


@FILES
def test_bodies_have_mass_and_positive_definite_inertia(path):
    model = mujoco.MjModel.from_xml_path(str(path))
    for b in range(1, model.nbody):
        name = model.body(b).name
        assert model.body_mass[b] > 0, name
        i1, i2, i3 = model.body_inertia[b]
        assert min(i1, i2, i3) > 0, name
        assert i1 + i2 >= i3 and i2 + i3 >= i1 and i1 + i3 >= i2, name


def test_arm_mass_is_plausible(arm):
    """Seven AX-12A (54.6 g each) and their aluminium: about 1.1 kg with the base."""
    servo = numeric(arm, "ax12a_mass")
    total = arm.body_mass.sum()
    assert 7 * servo < total < 2.0
    for body in BODIES[:5] + ("gripper",):
        assert arm.body(body).mass > servo, body  # every such body carries one servo


def test_servo_numbers_follow_the_datasheet(arm):
    """README's derivations: K, eta, and each joint's armature, damping, friction, kp, force."""
    ratio, stall = numeric(arm, "ax12a_gear_ratio"), numeric(arm, "ax12a_stall_torque")
    speed, res = numeric(arm, "ax12a_no_load_speed"), numeric(arm, "ax12a_resistance")
    k, eta = numeric(arm, "ax12a_torque_constant"), numeric(arm, "ax12a_efficiency")
    rotor, tick = numeric(arm, "ax12a_rotor_inertia"), numeric(arm, "ax12a_resolution")
    volts, slope = numeric(arm, "ax12a_voltage"), numeric(arm, "ax12a_compliance_slope")
    assert speed == pytest.approx(59 * 2 * np.pi / 60, rel=1e-9)
    assert tick == pytest.approx(np.deg2rad(300) / 1023, rel=1e-9)
    assert res == pytest.approx(volts / numeric(arm, "ax12a_stall_current"))
    assert k == pytest.approx(volts / (speed * ratio), rel=1e-9)
    assert stall == pytest.approx(k * numeric(arm, "ax12a_stall_current") * ratio * eta, rel=1e-9)
    # The back-EMF damping and the datasheet's torque-speed slope are one number.
    assert k**2 / res * ratio**2 * eta == pytest.approx(stall / speed, rel=1e-9)
    for joint in JOINTS:
        n = numeric(arm, f"reduction_{joint}")
        j, a = arm.joint(joint), arm.actuator(joint)
        lo, hi = j.range
        assert (hi - lo) * n <= np.deg2rad(300) + 1e-9, f"{joint} range does not fit the servo"
        assert j.armature[0] == pytest.approx(eta * rotor * (ratio * n) ** 2, rel=1e-5)
        assert j.damping[0] == pytest.approx(stall / speed * n**2, rel=1e-5)
        assert j.frictionloss[0] == pytest.approx(0.025 * stall * n, rel=1e-5)
        assert a.gainprm[0] == pytest.approx(stall * n**2 / (slope * tick), rel=1e-5)
        np.testing.assert_allclose(a.forcerange, [-stall * n, stall * n], rtol=1e-9)
    # Gripper: one pinion of radius r drives both racks; the actuator drives finger_left.
    travel = numeric(arm, "gripper_pinion_radius") / numeric(arm, "reduction_gripper")  # m/rad
    finger, grip = arm.joint("finger_left"), arm.actuator("gripper")
    assert (finger.range[1] - finger.range[0]) / travel <= np.deg2rad(300)
    assert finger.armature[0] == pytest.approx(eta * rotor * ratio**2 / travel**2 / 2, rel=1e-5)
    assert finger.damping[0] == pytest.approx(stall / speed / travel**2 / 2, rel=1e-5)
    assert grip.gainprm[0] == pytest.approx(stall / (slope * tick) / travel**2, rel=1e-5)
    np.testing.assert_allclose(grip.forcerange, [-stall / travel, stall / travel], rtol=1e-9)


# --- actuators and keyframes -------------------------------------------------------------------


def test_seven_position_actuators_named_like_their_joints(arm):
    names = tuple(arm.actuator(i).name for i in range(arm.nu))
    assert names == ACTUATORS
    for name, joint in zip(ACTUATORS, JOINTS + ("finger_left",)):
        a = arm.actuator(name)
        assert a.trntype == mujoco.mjtTrn.mjTRN_JOINT
        assert arm.joint(int(a.trnid[0])).name == joint
        assert a.biastype == mujoco.mjtBias.mjBIAS_AFFINE
        assert a.biasprm[1] == -a.gainprm[0]  # a position servo: kp (ctrl - q)
        assert arm.actuator_ctrllimited[a.id] and arm.actuator_forcelimited[a.id]
        np.testing.assert_allclose(a.ctrlrange, arm.joint(joint).range, atol=1e-12)  # inheritrange
    # The right finger follows the left one: one pinion, two racks.
    eq = arm.eq("finger_coupling")
    assert eq.type == mujoco.mjtEq.mjEQ_JOINT
    assert {arm.joint(int(eq.obj1id[0])).name, arm.joint(int(eq.obj2id[0])).name} == {
        "finger_left",
        "finger_right",
    }


@FILES
def test_home_keyframe_lies_inside_every_range(path):
    model = mujoco.MjModel.from_xml_path(str(path))
    key = model.key("home")
    for j in range(model.njnt):
        if model.jnt_limited[j]:
            q = key.qpos[model.jnt_qposadr[j]]
            lo, hi = model.jnt_range[j]
            assert lo < q < hi, model.joint(j).name
    lo, hi = model.actuator_ctrlrange.T
    assert np.all((lo < key.ctrl) & (key.ctrl < hi))
    arm_qpos = key.qpos[[model.jnt_qposadr[model.joint(j).id] for j in JOINTS]]
    np.testing.assert_allclose(key.ctrl[:6], arm_qpos)


def test_scene_home_leaves_the_marker_in_its_stand(arm, scene):
    """The scene reuses the arm's home; MuJoCo pads the marker's free joint with its qpos0."""
    np.testing.assert_array_equal(scene.key("home").qpos[: arm.nq], arm.key("home").qpos)
    adr = scene.jnt_qposadr[scene.joint("marker").id]
    np.testing.assert_array_equal(scene.key("home").qpos[adr : adr + 7], scene.qpos0[adr : adr + 7])
    data = mujoco.MjData(scene)
    mujoco.mj_resetDataKeyframe(scene, data, scene.key("home").id)
    start = data.qpos[adr : adr + 7].copy()
    while data.time < 1.0:
        mujoco.mj_step(scene, data)
    np.testing.assert_allclose(data.qpos[adr : adr + 3], start[:3], atol=1e-3)
    assert abs(abs(np.dot(data.qpos[adr + 3 : adr + 7], start[3:])) - 1) < 1e-4


# --- gripper (report 4.3.7) ---------------------------------------------------------------------


def pad_gap(model, side):
    data = mujoco.MjData(model)
    for finger in ("finger_left", "finger_right"):
        j = model.joint(finger)
        data.qpos[model.jnt_qposadr[j.id]] = j.range[side]
    mujoco.mj_kinematics(model, data)
    left = data.site_xpos[model.site("finger_left_pad").id]
    right = data.site_xpos[model.site("finger_right_pad").id]
    return np.linalg.norm(left - right), 0.5 * (left + right), data


def test_gripper_closes_past_the_marker_and_opens_wide(arm):
    closed, middle, data = pad_gap(arm, 0)
    opened, _, _ = pad_gap(arm, 1)
    assert closed < MARKER_DIAMETER  # it closes past 18 mm and squeezes (4.3.7.a)
    assert closed == pytest.approx(0.012, abs=1e-3)
    assert opened >= 0.050
    # The pads face each other across the tool point.
    np.testing.assert_allclose(middle, data.site_xpos[arm.site("tool").id], atol=1e-12)


# --- the scene: the sheet and the stand lie within reach --------------------------------------


def planar_ik_tool_down(model, tool_target, below_tool):
    """Joint angles that put a point ``below_tool`` [m] beyond the tool (along its y axis) at
    ``tool_target`` with the tool pointing straight down; q4 = q6 = 0, elbow up (q3 < 0)."""
    data = at_zero(model)
    shoulder = anchor(model, data, "joint2")
    l2 = np.linalg.norm(anchor(model, data, "joint3") - shoulder)
    l34 = np.linalg.norm(anchor(model, data, "joint5") - anchor(model, data, "joint3"))
    reach = below_tool + np.linalg.norm(
        data.site_xpos[model.site("tool").id] - data.site_xpos[model.site("wrist_centre").id]
    )
    wrist = np.asarray(tool_target) + [0, 0, reach]
    q1 = np.arctan2(-wrist[0], wrist[1])
    r, h = np.hypot(wrist[0], wrist[1]), wrist[2] - shoulder[2]
    q3 = -np.arccos((r * r + h * h - l2 * l2 - l34 * l34) / (2 * l2 * l34))
    q2 = np.arctan2(h, r) - np.arctan2(l34 * np.sin(q3), l2 + l34 * np.cos(q3))
    return np.array([q1, q2, q3, 0.0, -np.pi / 2 - q2 - q3, 0.0])


def assert_reaches(model, q, site, target):
    lo, hi = model.jnt_range[:6].T
    assert np.all((lo <= q) & (q <= hi)), np.rad2deg(q)
    data = mujoco.MjData(model)
    data.qpos[:6] = q
    mujoco.mj_kinematics(model, data)
    np.testing.assert_allclose(data.site_xpos[model.site(site).id], target, atol=1e-9)
    tool_y = data.site_xmat[model.site("tool").id].reshape(3, 3)[:, 1]
    np.testing.assert_allclose(tool_y, [0, 0, -1], atol=1e-9)


def test_marker_reaches_every_point_of_the_sheet_held_vertically(arm, scene):
    data = mujoco.MjData(scene)
    mujoco.mj_kinematics(scene, data)
    centre = data.site_xpos[scene.site("sheet_centre").id]
    half = scene.geom("sheet").size[:2]
    tip = np.linalg.norm(data.site_xpos[scene.site("marker_tip").id] - data.site_xpos[scene.site("tool").id])
    for sx in (-1, 0, 1):
        for sy in (-1, 0, 1):
            target = centre + [sx * half[0], sy * half[1], 0]
            q = planar_ik_tool_down(arm, target, tip)
            assert_reaches(arm, q, "marker_tip", target)


def test_tool_reaches_down_to_the_marker_in_its_stand(scene):
    data = mujoco.MjData(scene)
    mujoco.mj_kinematics(scene, data)
    grasp = data.site_xpos[scene.site("marker_grasp").id].copy()
    q = planar_ik_tool_down(scene, grasp, 0.0)
    assert_reaches(scene, q, "tool", grasp)


def test_gripper_picks_the_marker_out_of_its_stand(scene):
    """Open, descend, close on the marker, lift 12 cm along z: the marker comes along, held
    where the arm's ``marker_tip`` site says its nib is. Goals carry the servo sag G(q) / kp."""
    data = mujoco.MjData(scene)
    mujoco.mj_resetDataKeyframe(scene, data, scene.key("home").id)
    mujoco.mj_forward(scene, data)
    grasp = data.site_xpos[scene.site("marker_grasp").id].copy()
    kp = scene.actuator_gainprm[:6, 0]
    finger = scene.actuator("gripper")

    def hold(target, opening, duration):
        q = planar_ik_tool_down(scene, target, 0.0)
        for _ in range(round(duration / scene.opt.timestep)):
            data.ctrl[:6] = q + data.qfrc_bias[:6] / kp
            data.ctrl[finger.id] = opening
            mujoco.mj_step(scene, data)

    data.qpos[:6] = planar_ik_tool_down(scene, grasp + [0, 0, 0.05], 0.0)
    data.qpos[scene.jnt_qposadr[scene.joint("finger_left").id]] = finger.ctrlrange[1]
    data.qpos[scene.jnt_qposadr[scene.joint("finger_right").id]] = finger.ctrlrange[1]
    hold(grasp + [0, 0, 0.05], finger.ctrlrange[1], 0.3)
    hold(grasp, finger.ctrlrange[1], 1.0)
    hold(grasp, finger.ctrlrange[0], 0.6)
    for k in range(1, 101):
        hold(grasp + [0, 0, 0.12 * k / 100], finger.ctrlrange[0], 0.02)
    hold(grasp + [0, 0, 0.12], finger.ctrlrange[0], 0.5)
    gap = np.linalg.norm(
        data.site_xpos[scene.site("finger_left_pad").id] - data.site_xpos[scene.site("finger_right_pad").id]
    )
    assert gap == pytest.approx(MARKER_DIAMETER, abs=1e-3)  # squeezing the barrel
    assert data.body("marker").xpos[2] > grasp[2] + 0.10 - 0.0515  # lifted with the gripper
    np.testing.assert_allclose(
        data.site_xpos[scene.site("marker_tip").id], data.site_xpos[scene.site("marker_nib").id], atol=2e-3
    )
    assert not warnings_of(data)
