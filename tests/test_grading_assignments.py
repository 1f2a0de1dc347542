"""Every assignment, graded: the reference answers score full points under nbval, a blank scores 0.

``make test`` also runs the blank assignments themselves under ``--nbval-lax`` (see
``assignments/conftest.py``); here the grader merges ``instructor/solutions/<assignment>.py`` into the
pristine notebook, so nbval compares the stored PASS verdicts with what the checks print.
"""

import nbformat
import pytest

from instructor.solutions import ASSIGNMENTS, pristine, submission
from meiosis_lab.grading import CHECKS
from meiosis_lab.grading.grader import Limits, grade_folder
from meiosis_lab.grading.merge import check_cells

STEMS = [
    "rotations",
    "forward_kinematics",
    "inverse_kinematics",
    "jacobian",
    "equations_of_motion",
    "servo_identification",
    "writing",
    "two_link_fk",
    "two_link_ik",
    "pose_vectors",
    "draw_a_shape",
]


def _limits(stem) -> Limits:
    """The run's limits: drawing a shape simulates the marker's ink (seconds per check, more on a
    busy machine)."""
    return Limits(cell_timeout=180, wall=600) if stem == "draw_a_shape" else Limits(cell_timeout=60, wall=300)


@pytest.fixture(autouse=True, scope="module")
def _needs_a_box():
    from meiosis_lab.grading import box

    try:
        box.detect("auto")
    except box.BackendError:
        pytest.skip("no box (bubblewrap, podman, docker) to grade in here")


# Half-right answers of the high-school assignments: (stem, check, answer cell), each a slip a
# student makes. Through the real grader each earns more than 0 and less than full points, and the
# reason names what is wrong with a hint (checks whose reference uses the slipped function may
# lose points too; only the slipped check is asserted).
HALF_RIGHT = [
    (
        "two_link_fk",
        "wrist_in_plane",
        "def wrist_in_plane(q2, q3):\n    return hand_point(q2, q3, upper_arm, forearm)\n",
    ),
    (
        "two_link_fk",
        "hand_point",
        "def hand_point(shoulder, elbow, a, b):\n    s, e = np.radians(shoulder), np.radians(elbow)\n"
        "    return np.array([a * np.cos(s) + b * np.cos(s + e), a * np.sin(s)])\n",
    ),
    (
        "two_link_ik",
        "two_link_ik",
        "def two_link_ik(x, y, a, b):\n    e = np.arccos((x**2 + y**2 - a**2 - b**2) / (2 * a * b))\n"
        "    s = np.arctan2(y, x) - np.arctan2(b * np.sin(e), a + b * np.cos(e))\n"
        "    return np.degrees([[s, e], [s, -e]])\n",
    ),
    (
        "pose_vectors",
        "pose_down_at",
        "def pose_down_at(x, y, z):\n    return np.array([x, y, z, -90.0, 0.0, 0.0])\n",
    ),
    (
        "draw_a_shape",
        "square",
        "def square(centre, side):\n    cx, cy = centre\n"
        "    return np.array([[cx, cy], [cx + side, cy], [cx + side, cy + side],\n"
        "                     [cx, cy + side], [cx, cy]])\n",
    ),
]


def _half(stem, name, answer):
    """The reference submission of ``stem`` with the answer cell that defines ``name`` replaced."""
    nb = submission(stem)
    cell = next(c for c in nb.cells if "answer" in c.metadata.get("tags", []) and f"def {name}(" in c.source)
    cell.source = answer
    return nb


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    """``graded(stem)``: the rows and notes of one grading of ``stem``'s class: the reference, the
    blank and each half-right answer of ``HALF_RIGHT`` (``half-<check>``); graded once per module,
    two boxes at a time."""
    done = {}

    def grade(stem):
        if stem not in done:
            folder = tmp_path_factory.mktemp(stem)
            nbformat.write(submission(stem), str(folder / "reference.ipynb"))
            nbformat.write(pristine(stem), str(folder / "blank.ipynb"))
            for s, name, answer in HALF_RIGHT:
                if s == stem:
                    nbformat.write(_half(stem, name, answer), str(folder / f"half-{name}.ipynb"))
            done[stem] = grade_folder(folder, ASSIGNMENTS / f"{stem}.ipynb", secret=99, limits=_limits(stem))
        return done[stem]

    return grade


@pytest.mark.parametrize("stem", STEMS)
def test_reference_scores_full_and_blank_scores_zero(graded, stem):
    rows, notes = graded(stem)
    full = sum(CHECKS[name].points for _, name in check_cells(pristine(stem)))
    reference = [r for r in rows if r.student == "reference"]
    assert [r.reason for r in reference] == ["PASS"] * len(reference)
    assert sum(r.points for r in reference) == full
    assert sum(r.points for r in rows if r.student == "blank") == 0
    assert {s: notes[s] for s in ("reference", "blank")} == {"reference": [], "blank": []}


@pytest.mark.parametrize("stem, name, answer", HALF_RIGHT, ids=[f"{s}-{n}" for s, n, _ in HALF_RIGHT])
def test_half_right_answer_earns_part_of_the_points(graded, stem, name, answer):
    rows, _ = graded(stem)
    row = next(r for r in rows if r.student == f"half-{name}" and r.check == name)
    assert 0 < row.points < row.max_points, row
    assert "Hint" in row.reason or "hint" in row.reason, row.reason


def test_forbidden_names_of_the_high_school_assignments_are_kit_callables_the_solutions_avoid():
    import re

    from instructor.solutions import answers
    from meiosis_lab.grading.forbidden import FORBIDDEN, resolve

    for stem in ("two_link_fk", "two_link_ik", "pose_vectors", "draw_a_shape"):
        assert FORBIDDEN[stem], stem
        for dotted in FORBIDDEN[stem]:
            owner, name = resolve(dotted)  # a module's function or a class's method
            assert callable(getattr(owner, name)), dotted
            short = re.escape(name)
            assert not any(re.search(rf"\b(ml|meiosis_lab)\.{short}\(", block) for block in answers(stem)), (
                dotted
            )
