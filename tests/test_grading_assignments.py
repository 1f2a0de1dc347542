"""Every assignment, graded: the reference answers score full points under nbval, a blank scores 0.

``make test`` also runs the blank assignments themselves under ``--nbval-lax`` (see
``assignments/conftest.py``); here the grader merges ``instructor/solutions/<assignment>.py`` into the
pristine notebook, so nbval compares the stored PASS verdicts with what the checks print.
"""

import nbformat
import pytest

from meiosis_lab.grading import CHECKS
from meiosis_lab.grading.grader import Limits, grade_folder
from meiosis_lab.grading.merge import check_cells
from instructor.solutions import ASSIGNMENTS, pristine, submission

STEMS = ["rotations", "forward_kinematics", "inverse_kinematics", "jacobian", "equations_of_motion",
         "servo_identification", "writing"]


@pytest.fixture(autouse=True, scope="module")
def _needs_a_box():
    from meiosis_lab.grading import box

    try:
        box.detect("auto")
    except box.BackendError:
        pytest.skip("no box (bubblewrap, podman, docker) to grade in here")


@pytest.mark.parametrize("stem", STEMS)
def test_reference_scores_full_and_blank_scores_zero(tmp_path, stem):
    nbformat.write(submission(stem), str(tmp_path / "reference.ipynb"))
    nbformat.write(pristine(stem), str(tmp_path / "blank.ipynb"))
    rows, notes = grade_folder(tmp_path, ASSIGNMENTS / f"{stem}.ipynb", secret=99,
                               limits=Limits(cell_timeout=60, wall=300))
    full = sum(CHECKS[name].points for _, name in check_cells(pristine(stem)))
    reference = [r for r in rows if r.student == "reference"]
    assert [r.reason for r in reference] == ["PASS"] * len(reference)
    assert sum(r.points for r in reference) == full
    assert sum(r.points for r in rows if r.student == "blank") == 0
    assert notes == {"reference": [], "blank": []}
