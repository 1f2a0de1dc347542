"""Waypoints: editing, the JSON file round trip, and the timed path ``Arm.follow`` accepts."""

import json

import numpy as np
import pytest

import meiosis_lab as ml
from meiosis_lab.arm import check_path
from meiosis_lab.viz.waypoints import FORMAT, Waypoints
from tests.conftest import random_q


@pytest.fixture
def three(arm, rng):
    w = Waypoints()
    for q in random_q(arm, rng, 3):
        w.add(q, 30.0)
    return w


def test_add_delete_and_reorder(three):
    first, second, third = (np.array(p.q) for p in three)
    three.move(2, 0)
    np.testing.assert_array_equal([p.q for p in three], [third, first, second])
    removed = three.delete(1)
    np.testing.assert_array_equal(removed.q, first)
    three.add(first, 20.0, at=0)
    assert len(three) == 3 and three[0].gripper == 20.0
    with pytest.raises(ml.InputError, match=r"outside 0\.\.2"):
        three.delete(3)


def test_the_file_round_trips_and_is_documented_json(three, tmp_path):
    path = three.save(tmp_path / "poses.json")
    data = json.loads(path.read_text())
    assert data["format"] == FORMAT and data["units"] == {"q": "deg", "gripper": "mm", "t": "s"}
    np.testing.assert_allclose(np.radians(data["waypoints"][1]["q"]), three[1].q, atol=1e-7)
    back = Waypoints.load(path)
    np.testing.assert_allclose([p.q for p in back], [p.q for p in three], atol=1e-7)
    assert [p.gripper for p in back] == [p.gripper for p in three]


def test_a_save_that_fails_halfway_leaves_the_old_file_whole(three, tmp_path, monkeypatch):
    """The file is written beside itself and renamed over the old one: a reader (the pendant's
    load, a test, another program) never sees half a file, and a failed save keeps the old one."""
    path = three.save(tmp_path / "poses.json")
    before = path.read_bytes()
    three.delete(0)

    def refuse(*_args):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr("meiosis_lab.atomic.os.replace", refuse)
    with pytest.raises(ml.InputError, match="No space left on device"):
        three.save(path)
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["poses.json"]  # no temporary file left


def test_bad_files_and_bad_waypoints_say_what_is_wrong(tmp_path):
    (tmp_path / "a.json").write_text('{"format": "something else"}')
    with pytest.raises(ml.InputError, match="not a waypoints file"):
        Waypoints.load(tmp_path / "a.json")
    (tmp_path / "b.json").write_text(json.dumps({"format": FORMAT, "waypoints": [{"q": [1, 2]}]}))
    with pytest.raises(ml.InputError, match="six"):
        Waypoints.load(tmp_path / "b.json")
    with pytest.raises(ml.InputError, match="cannot read"):
        Waypoints.load(tmp_path / "missing.json")
    with pytest.raises(
        ml.InputError,
        match=r"^q must be joint angles \[rad\] of shape \(6,\), "
        r"with no NaN or infinite values; got nan at",
    ):
        Waypoints().add([0, 0, np.nan, 0, 0, 0], 30.0)
    with pytest.raises(ml.InputError, match="at least two"):
        Waypoints([]).timed_path(np.ones(6))


def test_the_timed_path_passes_every_waypoint_within_the_speed_limit(three, arm):
    speed = arm.ax12a["no_load_speed"] / arm.reductions  # [rad/s]
    t, q, grips = three.timed_path(speed, fraction=0.5)
    check_path(t, q, arm.limits, speed)  # the arm's own check accepts it
    measured = np.abs(np.diff(q, axis=0)) / np.diff(t)[:, None]
    assert np.all(measured <= 0.5 * speed * (1 + 1e-9))  # the fraction asked for, at most
    for point in three:  # every waypoint is a sample of the path, at rest
        k = int(np.argmin(np.abs(q - np.array(point.q)).max(axis=1)))
        np.testing.assert_allclose(q[k], point.q, atol=1e-12)
    assert grips[0] == 0 and grips[-1] == 2


def test_a_recording_keeps_its_own_times(arm):
    w = Waypoints()
    for k in range(4):
        w.add(arm.home + np.radians([2.0 * k, 0, 0, 0, 0, 0]), 30.0, t=0.5 + 0.1 * k)
    t, _q, _ = w.timed_path(np.ones(6))
    np.testing.assert_allclose(t, [0, 0.1, 0.2, 0.3])
    w.add(arm.home, 30.0)  # no time: a mixed list is refused
    with pytest.raises(ml.InputError, match="all or none"):
        w.timed_path(np.ones(6))
