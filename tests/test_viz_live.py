"""The pendant driving the real driver on the emulated bus: streaming, replay, teaching by hand.

The emulated servos answer byte for byte as AX-12A do and move as MuJoCo says; the test reads
their true joint angles from the emulator's control channel, apart from the driver's own reads.
Every wait is for a condition (the arm there, the pendant idle), bounded by ``PATIENCE``: the
tests pass on a machine so busy that the pendant reads the arm a few times a second.
"""

import time

import numpy as np
import pytest

pytest.importorskip("ipywidgets")
pytest.importorskip("meshcat")
pytest.importorskip("dynamixel_sdk")

from meiosis_lab import hardware as hw
from meiosis_lab.viz import Viewer, teach
from meiosis_lab.viz.waypoints import Waypoints

TICKS = np.radians(1.5)  # [rad] a servo counts as arrived within 2 ticks (up to 0.9° at joint 1)
PATIENCE = 120.0  # [s] the longest any wait here may take: conditions are waited for, not times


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


def watch(emu, done, timeout=PATIENCE):
    """The emulated arm's true joints sampled until ``done(q)`` holds for the newest sample
    ``q`` [rad] (6,) or ``timeout`` [s] passes: (emulator time [s] (n,), q (n, 6)). The time
    is the simulation's own, so a machine too busy to keep the emulator in real time does not
    make the arm look fast or slow."""
    samples, end = [truth(emu)], time.monotonic() + timeout
    while not done(samples[-1][1]) and time.monotonic() < end:
        time.sleep(0.02)
        samples.append(truth(emu))
    return np.array([t for t, _ in samples]), np.array([q for _, q in samples])


def until(condition, timeout=PATIENCE):
    """Poll ``condition()`` every 20 ms until it holds or ``timeout`` [s] passes; its value."""
    end = time.monotonic() + timeout
    while not (value := condition()) and time.monotonic() < end:
        time.sleep(0.02)
    return value


def distance_to_path(q, point):
    """How close [rad] (largest joint difference) the path through the samples ``q`` (n, 6),
    straight between two samples, comes to ``point`` (6,): samples are 20 ms or more apart and
    the arm moves on between them."""
    if len(q) == 1:
        return float(np.abs(q[0] - point).max())
    a, d = q[:-1], np.diff(q, axis=0)
    u = np.clip(
        np.einsum("ij,ij->i", point - a, d) / np.maximum(np.einsum("ij,ij->i", d, d), 1e-12), 0.0, 1.0
    )
    return float(np.abs(a + u[:, None] * d - point).max(axis=1).min())


def test_a_slider_drag_moves_the_arm_and_it_follows_within_the_servos_speed(live, emu):
    pendant, arm = live
    start = pendant.joints[0].value
    for k in range(1, 21):  # a drag: 20 values, one every 20 ms, 1° apart
        pendant.joints[0].value = start + k
        time.sleep(0.02)
    goal = np.radians(start + 20)
    t, q = watch(emu, lambda q: not pendant.streamer.moving and abs(q[0] - goal) < TICKS)
    assert abs(q[-1, 0] - goal) < TICKS, pendant.message  # it got there
    speed = arm.path_bounds()[1][0]  # [rad/s] joint 1's limit
    later = np.searchsorted(t, t + 0.1)  # rates over at least 0.1 s: a late sample is no fast servo
    ok = later < len(t)
    rate = np.abs(q[later[ok], 0] - q[ok, 0]) / (t[later[ok]] - t[ok])
    assert rate.max() <= 1.25 * speed  # never (much) faster than the servo may go
    # the view reads the arm on its own clock: it catches up with where the arm now is
    assert until(lambda: np.abs(pendant.streamer.measured - truth(emu)[1]).max() < np.radians(0.5))
    assert pendant.message == ""


@pytest.mark.parametrize("every", [0.02, 0.002])  # [s] a drag at the bus's rate, and faster
def test_the_last_value_of_a_drag_is_always_sent_and_reached(live, emu, rng, every):
    """Latest goal wins, so values the worker had no tick for are dropped, but never the last:
    random drags (back and forth, values met before among them) end with the arm at it. (The
    sag correction after arriving may report another joint held short by friction: that is the
    emulated servos' friction band, not the drag.)"""
    pendant, _arm = live
    home = np.degrees(pendant.model.home[1])  # q2 near home: every pose holdable
    lo, hi = home - 20.0, home + 20.0
    for _ in range(3):
        walk = np.round(np.clip(np.cumsum(rng.uniform(-3.0, 3.0, 20)) + rng.uniform(lo, hi), lo, hi), 1)
        for value in walk:
            pendant.joints[1].value = float(value)
            time.sleep(every)
        goal = np.radians(walk[-1])
        _, q = watch(emu, lambda q: not pendant.streamer.moving and abs(q[1] - goal) < TICKS)  # noqa: B023 (called at once, in this turn of the loop)
        assert abs(q[-1, 1] - goal) < TICKS, (walk, pendant.message)
        assert pendant.goal[1] == pytest.approx(goal, abs=1e-9)
        assert pendant.streamer.commanded[1] == pytest.approx(goal, abs=1e-9)  # it was sent
        assert pendant.joints[1].value == pytest.approx(walk[-1])


def test_three_waypoints_saved_reloaded_and_replayed_pass_through(live, emu, tmp_path):
    pendant, _arm = live
    for q1 in (10.0, 30.0, -10.0):
        pendant.joints[0].value = q1
        assert pendant.streamer.wait(PATIENCE, tolerance=TICKS)
        pendant.add_waypoint()
    pendant.save(tmp_path / "three.json")
    pendant.waypoints = Waypoints()
    pendant.load(tmp_path / "three.json")
    pendant.joints[0].value = 0.0
    assert pendant.streamer.wait(PATIENCE)
    assert pendant.replay()
    last = np.asarray(pendant.waypoints[-1].q)
    _, q = watch(emu, lambda q: not pendant.streamer.moving and np.abs(q - last).max() < TICKS)
    for point in pendant.waypoints:
        assert distance_to_path(q, np.asarray(point.q)) < TICKS  # it passed through each
    assert pendant.streamer.wait(PATIENCE) and pendant.message == "", pendant.message


def test_taught_by_hand_then_replayed(live, emu):
    pendant, arm = live
    pendant.joints[0].value = 0.0
    assert pendant.streamer.wait(PATIENCE, tolerance=TICKS)
    _, q0 = truth(emu)
    pendant.record_by_hand(True)
    assert pendant.streamer.wait(PATIENCE) and pendant.streamer.torque is False
    hand = [q0 + np.radians([a, 0, 0, 0, -a / 2, 0]) for a in np.linspace(0, 25, 50)]
    for q in hand:  # the "hand": the emulator places the joints, 25° over a second or more
        emu.command("place", q=[*q, 0.0], hold=True)
        ticks = pendant.streamer.ticks  # a busy machine reads the arm less often: the hand
        time.sleep(0.02)  # moves on once the pendant has read it at least once
        assert until(lambda: pendant.streamer.ticks >= ticks + 2)  # noqa: B023 (the function is called at once, in this turn of the loop)
    # the hand holds the last pose until the pendant has recorded it, then stops
    assert until(lambda: len(pendant.waypoints) and np.abs(pendant.waypoints[-1].q - hand[-1]).max() < TICKS)
    pendant.record_by_hand(False)
    emu.command("release")
    assert pendant.streamer.wait(PATIENCE) and pendant.streamer.torque is True
    recorded = pendant.waypoints
    assert len(recorded) >= 5 and all(p.t is not None for p in recorded)
    lo, hi = arm.path_bounds()[0].T
    assert all(np.all((lo <= p.q) & (p.q <= hi)) for p in recorded)  # replayable: inside limits
    times = [p.t for p in recorded]
    assert times == sorted(times) and min(np.diff(times)) >= 1 / pendant.rate - 3e-3  # its rate
    pendant.home()
    assert pendant.streamer.wait(PATIENCE, tolerance=TICKS)
    assert pendant.replay(), pendant.message
    _, q = watch(emu, lambda q: not pendant.streamer.moving and np.abs(q - hand[-1]).max() < 2 * TICKS)
    for target in (hand[0], hand[25], hand[-1]):
        assert distance_to_path(q, target) < 2 * TICKS
