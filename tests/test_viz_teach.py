"""The teach widgets headlessly: set a widget's value, the viewer, the arm and read-outs follow."""

import time

import numpy as np
import pytest

pytest.importorskip("ipywidgets")
pytest.importorskip("meshcat")

import meiosis_lab as ml
from meiosis_lab import Arm
from meiosis_lab.viz import Viewer, teach
from tests.conftest import random_q


class FakeArm(Arm):
    """An ``Arm`` that records what it is told; ``fail`` makes its next move raise."""

    def __init__(self, q):
        self._q = np.array(q, dtype=float)
        self.moves, self.grips, self.fail = [], [], None

    @property
    def q(self):
        return self._q.copy()

    def move_joints(self, q, duration=None):
        if self.fail:
            raise self.fail
        self._q = np.array(q, dtype=float)
        self.moves.append(self._q)

    def move_to(self, pose_vector, duration=None):
        p, R = ml.vector_to_pose(pose_vector)
        self.move_joints(ml.ik_nearest(p, R, self._q), duration)

    def grip(self, width_mm):
        self.grips.append(width_mm)

    def home(self):
        self.move_joints(ml.default_model().home)

    def close(self):
        pass


@pytest.fixture(scope="module")
def viewer():
    with Viewer() as v:
        yield v


@pytest.fixture
def panel(viewer, arm):
    fake = FakeArm(arm.home)
    pendant = teach(fake, viewer=viewer)
    yield pendant
    pendant.close()


@pytest.fixture
def bare(viewer):
    """A pendant with no arm: the viewer is the arm."""
    pendant = teach(viewer=viewer)
    yield pendant
    pendant.close()


def pose_boxes(panel):
    return np.array([box.value for box in panel.pose])


def test_starts_at_the_arms_joints_and_bounds_sliders_by_the_limits(panel, arm):
    np.testing.assert_allclose([s.value for s in panel.joints], np.degrees(arm.home), atol=0.06)
    for slider, (lo, hi) in zip(panel.joints, np.degrees(arm.limits)):
        assert (slider.min, slider.max) == pytest.approx((lo, hi))
    lo, hi = sorted(arm.gripper_width_range * 1e3)
    assert (panel.gripper.min, panel.gripper.max) == pytest.approx((lo, hi))


def test_a_joint_slider_moves_viewer_arm_and_readout(panel, viewer, arm):
    panel.joints[0].value = 35.0
    q = np.radians([s.value for s in panel.joints])
    assert panel.streamer.wait(10, tolerance=1e-9)
    np.testing.assert_allclose(viewer.q, q, atol=1e-9)  # the view shows the measured arm
    np.testing.assert_allclose(panel.arm.moves[-1], q)
    expected = ml.pose_to_vector(*ml.fk(q))
    np.testing.assert_allclose(pose_boxes(panel), expected, atol=0.006)
    assert " ".join(f"{v:.1f}" for v in expected + 0.0) in ml.viz.readout.readout_html(panel)
    assert "manipulability" in panel.readout.value and panel.status.value == ""


def test_the_pose_vector_solves_ik_and_moves_everything(panel, viewer, arm, rng):
    for q_goal in random_q(arm, rng, 5):
        vector = ml.pose_to_vector(*ml.fk(q_goal))
        with panel._quiet():  # type all six boxes, then commit with the last one
            for box, v in zip(panel.pose[:5], vector[:5]):
                box.value = float(v)
        panel.pose[5].value = float(vector[5]) + 1e-2
        assert panel.status.value == "", panel.status.value
        assert panel.streamer.wait(20, tolerance=1e-9)
        p, R = ml.fk(viewer.q)
        np.testing.assert_allclose(ml.pose_to_vector(p, R)[:3], vector[:3], atol=0.05)  # [mm]
        assert ml.eigen_angle(R, ml.fk(q_goal)[1]) < np.radians(0.05)
        np.testing.assert_allclose(panel.arm.q, viewer.q)
        np.testing.assert_allclose(
            np.radians([s.value for s in panel.joints]), viewer.q, atol=np.radians(0.05)
        )  # the sliders show it to their 0.1°


def test_an_unreachable_pose_shows_the_reason_instead_of_raising(panel, viewer):
    q_before, moves = viewer.q.copy(), len(panel.arm.moves)
    panel.pose[0].value = 2000.0  # x [mm], far beyond the 582.5 mm reach
    assert "out of reach" in panel.status.value and "2000" in panel.status.value
    np.testing.assert_allclose(viewer.q, q_before)
    assert len(panel.arm.moves) == moves


def test_a_pose_outside_the_joint_limits_says_so(panel, viewer):
    q_before = viewer.q.copy()
    vector = ml.pose_to_vector(*ml.fk(np.radians([-126.7, -64.4, 47.0, 103.4, -145.8, 108.9])))
    with panel._quiet():
        for box, v in zip(panel.pose[:5], vector[:5]):
            box.value = float(v)
    panel.pose[5].value = float(vector[5])
    assert "outside the joint limits" in panel.message and "q2" in panel.message
    np.testing.assert_allclose(viewer.q, q_before)


def test_the_gripper_slider_mirrors_width_in_mm(panel, bare, viewer):
    panel.gripper.value = 20.0
    panel.streamer.wait(10)
    assert panel.arm.grips[-1] == 20.0
    bare.gripper.value = 25.0
    assert viewer.width == pytest.approx(0.025)


def test_warnings_near_a_limit_and_a_singularity(bare):
    bare.joints[4].value = -2.0  # q5 [deg]: 0.4 deg from its limit, axes 4 and 6 almost aligned
    assert "q5 within" in bare.readout.value and "wrist singularity" in bare.readout.value


def test_teach_does_not_move_the_arm_until_told(viewer, arm):
    fake = FakeArm(arm.home + np.radians([0, 0, 0, 0.03, 0, 0]))  # off the slider grid
    pendant = teach(fake, viewer=viewer)
    pendant.streamer.wait(5)
    pendant.close()
    assert fake.moves == []


def test_an_arm_outside_its_limits_is_announced(viewer, arm):
    fake = FakeArm(arm.home)
    fake._q[4] = np.radians(-1.0)  # q5 = -1 deg, 0.6 deg above its -1.6 deg limit
    panel = teach(fake, viewer=viewer)
    panel.close()
    assert "q5 reads -1.0°" in panel.message and fake.moves == []


def test_a_closed_viewer_says_so_instead_of_hanging(arm):
    v = Viewer()
    v.close()
    with pytest.raises(RuntimeError, match="closed"):
        v.set_q(arm.home)


def test_a_refusal_stays_until_the_next_successful_move(panel):
    panel.arm.fail = ml.JointLimitError("joint2 refused by the servo")
    panel.joints[1].value = 80.0
    panel.streamer.wait(10)
    assert "joint2 refused" in panel.status.value
    time.sleep(0.3)  # ticks go by: the reason stays
    assert "joint2 refused" in panel.status.value
    np.testing.assert_allclose(panel.goal, panel.arm.q)  # the sliders show where the arm is
    panel.arm.fail = None
    panel.joints[1].value = 70.0
    panel.streamer.wait(10)
    assert panel.status.value == "" and panel.arm.q[1] == pytest.approx(np.radians(70.0))


def test_teach_streams_to_a_simulated_arm_and_shows_where_it_is(viewer):
    sim = ml.SimArm(scene=False, record=False, compensation="offset")
    panel = teach(sim, viewer=viewer)
    panel.joints[0].value = 90.0
    assert np.degrees(sim.goal[0]) < 80.0  # the callback returned long before the move ends
    assert panel.streamer.wait(30, tolerance=np.radians(1.0))
    assert np.degrees(sim.goal[0]) == pytest.approx(90.0, abs=1e-6)
    panel.gripper.value = 30.0
    panel.streamer.wait(10)
    panel.close()  # the worker stops: the view keeps the last pose it drew
    np.testing.assert_allclose(viewer.q, sim.q, atol=np.radians(0.1))  # measured, not commanded
    finger = sim.data.qpos[sim.mj_model.joint("finger_left").qposadr[0]]
    assert sim.arm.finger_to_width(finger) * 1e3 == pytest.approx(30.0, abs=1.0)
