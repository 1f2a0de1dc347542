"""The pendant driving the real driver on the emulated bus: streaming, replay, teaching by hand.

The emulated servos answer byte for byte as AX-12A do and move as MuJoCo says; the test reads
their true joint angles from the emulator's control channel, apart from the driver's own reads.
"""

import time

import numpy as np
import pytest

pytest.importorskip("ipywidgets")
pytest.importorskip("meshcat")
pytest.importorskip("dynamixel_sdk")

from meiosis_lab import hardware as hw  # noqa: E402
from meiosis_lab.viz import Viewer, teach  # noqa: E402
from meiosis_lab.viz.waypoints import Waypoints  # noqa: E402

TICKS = np.radians(1.5)  # [rad] a servo counts as arrived within 2 ticks (up to 0.9° at joint 1)


@pytest.fixture(scope="module")
def viewer():
    with Viewer() as v:
        yield v


@pytest.fixture(scope="module")
def emu():
    with hw.EmulatedBus() as e:
        yield e


@pytest.fixture
def live(emu, viewer):
    arm = hw.RealArm(emu.port, retries=6, latency_ms=16)  # patient: the machine may be busy
    pendant = teach(arm, viewer=viewer)
    yield pendant, arm
    pendant.close()
    arm.close()


def truth(emu):
    state = emu.state()
    return state["time"], np.array(state["coords"][:6])


def watch(emu, seconds):
    """The emulated arm's true joints [rad] sampled for ``seconds`` (time [s], q (n, 6))."""
    samples, end = [], time.monotonic() + seconds
    while time.monotonic() < end:
        samples.append(truth(emu))
        time.sleep(0.02)
    return np.array([t for t, _ in samples]), np.array([q for _, q in samples])


def test_a_slider_drag_moves_the_arm_and_it_follows_within_the_servos_speed(live, emu):
    pendant, arm = live
    start = pendant.joints[0].value
    for k in range(1, 21):  # a drag: 20 values, one every 20 ms, 1° apart
        pendant.joints[0].value = start + k
        time.sleep(0.02)
    t, q = watch(emu, 4.0)  # a busy machine answers late: watch long enough to see it arrive
    goal = np.radians(start + 20)
    assert abs(q[-1, 0] - goal) < TICKS  # it got there
    speed = arm.path_bounds()[1][0]  # [rad/s] joint 1's limit
    later = np.searchsorted(t, t + 0.1)  # rates over at least 0.1 s: a late sample is no fast servo
    ok = later < len(t)
    rate = np.abs(q[later[ok], 0] - q[ok, 0]) / (t[later[ok]] - t[ok])
    assert rate.max() <= 1.25 * speed  # never (much) faster than the servo may go
    deadline = time.monotonic() + 5  # the view reads the arm on its own clock: let it catch up
    while time.monotonic() < deadline and np.abs(pendant.streamer.measured - q[-1]).max() >= np.radians(0.5):
        time.sleep(0.05)
    assert np.abs(pendant.streamer.measured - q[-1]).max() < np.radians(0.5)  # the view's arm
    assert pendant.message == ""


def test_three_waypoints_saved_reloaded_and_replayed_pass_through(live, emu, tmp_path):
    pendant, arm = live
    for q1 in (10.0, 30.0, -10.0):
        pendant.joints[0].value = q1
        assert pendant.streamer.wait(20, tolerance=TICKS)
        pendant.add_waypoint()
    pendant.save(tmp_path / "three.json")
    pendant.waypoints = Waypoints()
    pendant.load(tmp_path / "three.json")
    pendant.joints[0].value = 0.0
    assert pendant.streamer.wait(20)
    assert pendant.replay()
    _, q = watch(emu, 6.0)
    for point in pendant.waypoints:
        assert np.abs(q - point.q).max(axis=1).min() < TICKS  # it passed through each
    assert pendant.streamer.wait(20) and pendant.message == "", pendant.message


def test_taught_by_hand_then_replayed(live, emu):
    pendant, arm = live
    pendant.joints[0].value = 0.0
    assert pendant.streamer.wait(20, tolerance=TICKS)
    _, q0 = truth(emu)
    pendant.record_by_hand(True)
    assert pendant.streamer.wait(5) and pendant.streamer.torque is False
    hand = [q0 + np.radians([a, 0, 0, 0, -a / 2, 0]) for a in np.linspace(0, 25, 50)]
    for q in hand:  # the "hand": the emulator places the joints, 25° over a second
        emu.command("place", q=[*q, 0.0], hold=True)
        time.sleep(0.02)
    time.sleep(0.3)
    pendant.record_by_hand(False)
    emu.command("release")
    assert pendant.streamer.wait(5) and pendant.streamer.torque is True
    recorded = pendant.waypoints
    assert len(recorded) >= 5 and all(p.t is not None for p in recorded)
    np.testing.assert_allclose(recorded[-1].q, hand[-1], atol=TICKS)
    pendant.home()
    assert pendant.streamer.wait(20, tolerance=TICKS)
    assert pendant.replay(), pendant.message
    _, q = watch(emu, 4.0)
    for target in (hand[0], hand[25], hand[-1]):
        assert np.abs(q - target).max(axis=1).min() < 2 * TICKS
