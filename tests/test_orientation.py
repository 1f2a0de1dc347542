"""Orientation in words, read back into a direction; named orientations reach what they name."""

import re

import numpy as np
import pytest

import meiosis_lab as ml
from meiosis_lab.errors import InputError
from meiosis_lab.rotations import rpy_to_matrix

UP = np.array([0.0, 0.0, 1.0])


def direction_from_words(words: str, radial: np.ndarray) -> np.ndarray:
    """An independent reading of the words: the approach direction they name (unit vector)."""
    if words.startswith("pointing straight down"):
        return -UP
    if words.startswith("pointing straight up"):
        return UP
    left = np.cross(UP, radial)
    match = re.match(
        r"pointing (away from the base|back toward the base|to the left|to the right)"
        r"(?:, turned (\d+)° (left|right))?, (level|(\d+)° (below|above) level)",
        words,
    )
    assert match, words
    base = {"away from the base": 0, "back toward the base": 180, "to the left": 90, "to the right": -90}
    azimuth = base[match[1]]
    if match[2]:
        turn = int(match[2]) * (1 if match[3] == "left" else -1)
        azimuth = turn if azimuth == 0 else 180 - turn if match[3] == "left" else -180 - turn
    elevation = 0 if match[4] == "level" else int(match[5]) * (-1 if match[6] == "below" else 1)
    a, e = np.radians(azimuth), np.radians(elevation)
    return np.cos(e) * (np.cos(a) * radial + np.sin(a) * left) + np.sin(e) * UP


def test_the_words_name_the_approach_direction_within_15_degrees(rng):
    worst = 0.0
    for _ in range(2000):
        R = rpy_to_matrix(*rng.uniform(-np.pi, np.pi, 3))
        at = rng.uniform([-400, -400, 0], [400, 400, 400])
        radial = np.array([at[0], at[1], 0.0]) / np.hypot(at[0], at[1])
        words = ml.orientation_words(R, at)
        named = direction_from_words(words, radial)
        worst = max(worst, np.degrees(np.arccos(np.clip(named @ R[:, 1], -1, 1))))
    assert worst < 15.0, worst


@pytest.mark.parametrize(
    "direction, expected",
    [
        ("down", [0, 0, -1]),
        ("up", [0, 0, 1]),
        ("forward", [0, 1, 0]),
        ("back", [0, -1, 0]),
        ("left", [-1, 0, 0]),
        ("right", [1, 0, 0]),
    ],
)
def test_named_orientations_reach_what_they_name(direction, expected):
    p, R = ml.vector_to_pose(ml.pointing(direction, at=[0, 300, 100]))
    assert np.allclose(p, [0, 0.3, 0.1], atol=1e-12)
    assert np.linalg.norm(R[:, 1] - expected) < 1e-9


def test_pointing_down_straight_ahead_is_the_pose_vector_the_kit_documents():
    assert np.allclose(ml.pointing("down", at=[0, 300, 100]), [0, 300, 100, -90, 0, 0], atol=1e-9)
    _p, R = ml.vector_to_pose([0, 300, 100, 180, 0, 0])  # the old README example: points back
    assert ml.orientation_words(R, [0, 300, 100]).startswith("pointing back toward the base")


def test_toward_a_point_and_the_jaw_angle(rng):
    for _ in range(200):
        at, target = rng.uniform(-300, 300, 3), rng.uniform(-300, 300, 3)
        jaw = rng.uniform(-180, 180)
        _p, R = ml.vector_to_pose(ml.pointing("toward", at=at, toward=target, jaw=jaw))
        aim = (target - at) / np.linalg.norm(target - at)
        assert np.linalg.norm(R[:, 1] - aim) < 1e-9
        level = np.cross(aim, UP) / np.linalg.norm(np.cross(aim, UP))
        assert np.isclose(R[:, 0] @ level, np.cos(np.radians(jaw)), atol=1e-9)


def test_bad_directions_and_points_name_what_is_allowed():
    with pytest.raises(InputError, match="down, up, forward"):
        ml.pointing("downward", at=[0, 300, 100])
    with pytest.raises(InputError, match="toward="):
        ml.pointing("toward", at=[0, 300, 100])
    with pytest.raises(InputError, match="at must be three finite numbers"):
        ml.pointing("down", at=[0, np.nan, 100])
