"""Every pose vector in the README, the guide and the labs points the gripper where its text says
(issue 18.4).

A pose vector is six numbers in brackets, or an ``ml.pointing("...", at=[...])`` call. Its stated
direction is a "point(s/ing) down / up / forward / back / left / right / away from the base" on the
same line, in a code comment or in prose, outside quotation marks (a quoted phrase is what
someone expects, as in lab 00's predictions). ``orientation_words`` of the pose must say the same.
"""

import ast
import json
import pathlib
import re

import numpy as np
import pytest

import meiosis_lab as ml

ROOT = pathlib.Path(__file__).resolve().parent.parent
FILES = (
    [ROOT / "README.md"]
    + sorted((ROOT / "docs").glob("*.md"))
    + sorted((ROOT / "notebooks").glob("*.ipynb"))
    + sorted((ROOT / "assignments").glob("*.ipynb"))
)
NUMBER = r"-?\d+(?:\.\d+)?"
VECTOR = re.compile(r"\[\s*" + r"\s*,\s*".join([f"({NUMBER})"] * 6) + r"\s*\]")
POINTING = re.compile(r"pointing\(\s*\"(\w+)\"\s*,\s*at\s*=\s*(\[[^\]]*\])\s*\)")
STATED = re.compile(
    r"\bpoint(?:s|ing)?\s+(?:straight\s+)?(down|up|forward|back|left|right|"
    r"away from the base)\b"
)
# what orientation_words says for each stated direction
SAYS = {
    "down": "pointing straight down",
    "up": "pointing straight up",
    "forward": "pointing away from the base",
    "away from the base": "pointing away from the base",
    "back": "pointing back toward the base",
    "left": "pointing to the left",
    "right": "pointing to the right",
}


def _lines(path: pathlib.Path):
    if path.suffix == ".ipynb":
        for index, cell in enumerate(json.loads(path.read_text())["cells"]):
            for line in "".join(cell["source"]).splitlines():
                yield f"{path.name} cell {index}", line
    else:
        for number, line in enumerate(path.read_text().splitlines(), start=1):
            yield f"{path.name}:{number}", line


def stated_poses():
    """(where, pose vector, stated direction) for every line that has both."""
    found = []
    for path in FILES:
        for where, line in _lines(path):
            unquoted = re.sub(r"\"[^\"]*\"|“[^”]*”", "", line)
            stated = STATED.search(unquoted)
            if not stated:
                continue
            for match in VECTOR.finditer(line):
                found.append((where, [float(x) for x in match.groups()], stated.group(1)))
            for direction, at in POINTING.findall(line):
                found.append((where, list(ml.pointing(direction, at=ast.literal_eval(at))), stated.group(1)))
    return found


STATED_POSES = stated_poses()


def test_the_readme_and_the_labs_state_directions():
    """The checker finds what it is meant to check: the README's first example among them."""
    assert any(where.startswith("README.md") and stated == "down" for where, _, stated in STATED_POSES), (
        STATED_POSES
    )
    assert len(STATED_POSES) >= 2


@pytest.mark.parametrize("where, vector, stated", STATED_POSES, ids=[s[0] for s in STATED_POSES])
def test_every_stated_direction_is_where_the_pose_points(where, vector, stated):
    _p, R = ml.vector_to_pose(vector)
    words = ml.orientation_words(R, at=np.asarray(vector[:3]))
    assert words.startswith(SAYS[stated]), f"{where}: {vector} says {stated!r}, but is {words}"


def test_the_checker_catches_the_old_readme_example():
    _p, R = ml.vector_to_pose([0, 300, 100, 180, 0, 0])
    assert not ml.orientation_words(R, at=[0, 300, 100]).startswith(SAYS["down"])
