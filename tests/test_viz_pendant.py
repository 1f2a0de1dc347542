"""The pendant's one state, headless: echoes change nothing, typed values stay, every view agrees."""

import numpy as np
import pytest

pytest.importorskip("ipywidgets")
pytest.importorskip("meshcat")

import meiosis_lab as ml
from meiosis_lab.viz import Viewer, teach
from meiosis_lab.viz.readout import readout_html


@pytest.fixture(scope="module")
def viewer():
    with Viewer() as v:
        yield v


@pytest.fixture
def panel(viewer):
    pendant = teach(viewer=viewer)
    draws = []
    viewer.listeners.append(lambda v: draws.append(v.q.copy()))
    pendant.draws = draws
    yield pendant
    viewer.listeners.pop()
    pendant.close()


def echo(panel):
    """What the browser sends back: every widget's value rounded to its step."""
    for slider in panel.joints:
        slider.value = round(slider.value + 0.04, 1) - 0.04  # within half of the 0.1° step
    for box in panel.pose:
        box.value = box.value + 0.004  # within half of the boxes' 0.01


def test_a_typed_pose_vector_stays_exactly_as_typed_and_the_view_moves_once(panel):
    panel.pose[2].value = 150.0  # z [mm]
    assert panel.pose[2].value == 150.0 and panel.vector[2] == 150.0
    assert len(panel.draws) == 1
    echo(panel)
    assert len(panel.draws) == 1  # the echo moved nothing
    assert panel.pose[2].value == pytest.approx(150.004) and panel.vector[2] == 150.0
    assert ml.fk(panel.goal)[0][2] * 1e3 == pytest.approx(150.0, abs=1e-6)


def test_an_echo_keeps_the_exact_goal_and_the_message(panel):
    panel.joints[0].value = 33.3
    goal = panel.goal.copy()
    panel.pose[0].value = 2000.0  # out of reach
    message = panel.message
    assert "out of reach" in message
    echo(panel)
    np.testing.assert_array_equal(panel.goal, goal)
    assert panel.message == message


def test_after_animate_and_set_q_the_sliders_show_the_view(panel, viewer):
    end = np.radians([40, 60, -100, 0, -50, 0])
    viewer.animate(np.linspace(viewer.model.home, end, 20), fps=30)
    np.testing.assert_allclose(np.radians([s.value for s in panel.joints]), viewer.q, atol=1e-9)
    viewer.set_q(np.radians([10, 80, -90, 5, -40, 3]))
    np.testing.assert_allclose(np.radians([s.value for s in panel.joints]), viewer.q, atol=np.radians(0.05))
    np.testing.assert_allclose(panel.goal, viewer.q)


def test_the_words_and_the_arrow_follow_the_roll_box(panel, viewer):
    panel.move_to([0, 300, 100, -90, 0, 0])
    assert "pointing straight down at the table" in panel.readout.value
    arrow = ml.fk(viewer.q)[1][:, 1]  # the tool frame node is the tool's rotation: its y axis
    np.testing.assert_allclose(arrow, [0, 0, -1], atol=1e-6)
    panel.pose[3].value = 0.0  # roll
    assert "pointing away from the base, level" in panel.readout.value
    np.testing.assert_allclose(ml.fk(viewer.q)[1][:, 1], [0, 1, 0], atol=1e-6)


@pytest.mark.parametrize("direction, approach", [("down", [0, 0, -1]), ("forward", None)])
def test_the_preset_menu_points_the_gripper_where_it_names(panel, direction, approach):
    panel.move_to([100, 300, 150, -90, 0, 0])
    panel.preset.value = direction
    p, R = ml.fk(panel.goal)
    if approach is None:  # forward: away from the base, level
        approach = np.array([p[0], p[1], 0]) / np.hypot(p[0], p[1])
    np.testing.assert_allclose(R[:, 1], approach, atol=1e-9)
    np.testing.assert_allclose(p * 1e3, [100, 300, 150], atol=1e-6)  # the tool point stays
    assert panel.preset.value == panel.preset.options[0]  # the menu is ready again


def test_jog_buttons_and_keys(panel):
    start = panel.goal.copy()
    panel.jog_step.value = 5.0
    panel.jog_plus[0].click()  # q1 + 5°
    np.testing.assert_allclose(np.degrees(panel.goal - start), [5, 0, 0, 0, 0, 0], atol=1e-9)
    panel.keys.value = "a"  # q1 - 5°
    np.testing.assert_allclose(panel.goal, start, atol=1e-12)
    assert panel.keys.value == ""  # the key box empties itself
    panel.jog_mode.value = "base"
    p0 = ml.fk(panel.goal)[0]
    panel.keys.value = "e"  # z + 5 mm
    np.testing.assert_allclose((ml.fk(panel.goal)[0] - p0) * 1e3, [0, 0, 5], atol=1e-6)


def test_waypoints_from_the_buttons_replay_in_the_view(panel, viewer, tmp_path):
    for q1 in (-20, 0, 20):
        panel.joints[0].value = q1
        panel.ui.add.click()
    assert len(panel.waypoints) == 3 and len(panel.ui.waypoints.options) == 3
    panel.ui.file.value = str(tmp_path / "w.json")
    panel.ui.save.click()
    panel.ui.waypoints.index = 0
    panel.ui.delete.click()
    panel.ui.load.click()
    assert len(panel.waypoints) == 3, panel.message
    panel.joints[0].value = 50
    assert panel.replay()
    assert np.degrees(viewer.q[0]) == pytest.approx(20.0)  # the animation's end
    assert panel.joints[0].value == pytest.approx(20.0)


def test_refusals_name_the_reason(panel):
    panel.pose[2].value = -400.0  # z far under the table, out of reach
    assert "cannot go to" in panel.message
    assert panel.pose[2].value == -400.0  # the box keeps what was typed
    panel.jog(1, 200.0)
    assert "q2 would go to" in panel.message
    panel.joints[0].value = 10.0  # a successful move clears it
    assert panel.message == ""
    panel.set_torque(False)
    assert "no torque switch" in panel.message and panel.torque.value is True


def test_the_dead_kernel_notice_watches_the_viewers_server(panel, viewer):
    assert viewer.url in panel.heartbeat.value and "kernel has stopped" in panel.heartbeat.value
    assert "onerror" in panel.heartbeat.value


def test_the_readout_reads_the_measured_arm_with_one(viewer):
    sim = ml.SimArm(scene=False, record=False, compensation="offset")
    pendant = teach(sim, viewer=viewer)
    try:
        assert pendant.streamer.wait(10)
        assert "measured" in readout_html(pendant)
    finally:
        pendant.close()
