"""Every number and structural fact of the arm has one home: the MJCF, read through ``ArmModel``.

Two checks: no module of the package types a number of the arm (they are read from the model),
and after an edit to a copy of the MJCF everything that reads the chain, the limits or the speed
limits sees the edited values.
"""

import io
import pathlib
import re
import tokenize

import numpy as np
import pytest

import meiosis_lab as ml
from meiosis_lab.model import model_path

PACKAGE = pathlib.Path(ml.__file__).resolve().parent


def _code_numbers(path: pathlib.Path):
    """(line, text) of every number literal in the code of ``path`` (not in comments or docstrings)."""
    for token in tokenize.generate_tokens(io.StringIO(path.read_text(encoding="utf-8")).readline):
        if token.type == tokenize.NUMBER:
            yield token.start[0], token.string


def _distinctive_facts(arm) -> set:
    """The model's numbers in the forms a copy would take (m, mm, degrees), if they are distinctive."""
    L = arm.lengths
    values = [*L.values(), L["lb"] + L["l1"], L["l2"] + L["l3"] + L["l4"] + L["l5"]]
    forms = set()
    for v in values:
        forms.update({round(v, 6), round(v * 1e3, 3)})
    forms.update(round(float(d), 3) for d in np.degrees(arm.limits).ravel() if d % 45)
    forms.add(round(float(arm.ax12a["no_load_speed"]), 3))
    common = {0.0, 0.2, 0.25, 0.08, 0.06, 200.0, 250.0, 80.0, 60.0}  # too common to mean the arm
    return forms - common


def test_no_module_types_a_number_of_the_arm(arm):
    facts = _distinctive_facts(arm)
    found = [f"{path.relative_to(PACKAGE)}:{line}: {text}"
             for path in sorted(PACKAGE.rglob("*.py")) for line, text in _code_numbers(path)
             if re.fullmatch(r"[\d.]+", text) and round(float(text), 6) in facts | {round(x, 6) for x in facts}]
    assert not found, "numbers of the arm typed in code (read them from ArmModel):\n" + "\n".join(found)


def test_the_chain_structure_is_written_once():
    pattern = re.compile(r"\(\s*2\s*,\s*0\s*,\s*0\s*,\s*1\s*,\s*0\s*,\s*1\s*\)|rotz\s*,\s*rotx\s*,\s*rotx\s*,\s*roty")
    places = [str(p.relative_to(PACKAGE)) for p in PACKAGE.rglob("*.py") if pattern.search(p.read_text())]
    assert places == ["chain_table.py"], places


@pytest.fixture(scope="module")
def edited(tmp_path_factory):
    """A copy of the MJCF with other lengths, a joint limit, a reduction and a servo speed."""
    folder = tmp_path_factory.mktemp("edited")
    text = model_path().read_text()
    text, n1 = re.subn(r'(<body name="link3" pos="0 )[\d.]+( 0")', r"\g<1>0.2731\2", text)
    text, n2 = re.subn(r'(<numeric name="reduction_joint1" data=")[\d.]+', r"\g<1>1.25", text)
    text, n3 = re.subn(r'(<numeric name="ax12a_no_load_speed" data=")[\d.]+', r"\g<1>5.5", text)
    assert (n1, n2, n3) == (1, 1, 1), "the MJCF's layout changed: update this fixture"
    (folder / "meiosis.xml").write_text(text)
    return ml.load_model(folder / "meiosis.xml")


def test_an_edited_model_flows_into_everything_that_reads_the_chain(edited, rng):
    from meiosis_lab import calibration, trajectory
    from meiosis_lab.hardware.driver.servo_map import servo_spans

    assert edited.lengths["l2"] == pytest.approx(0.2731)  # link3 sits at the end of l2
    q = rng.uniform(edited.limits[:, 0], edited.limits[:, 1], size=(50, 6))
    p, R = ml.fk(q, model=edited)
    lengths = [edited.lengths[n] for n in edited.chain.lengths]
    tip, R_cal, _ = calibration.tip_chain(q, lengths, 0.0)
    assert np.abs(tip - p).max() < 1e-12 and np.abs(R_cal - R).max() < 1e-12
    speed = edited.ax12a["no_load_speed"] / edited.reductions
    assert np.allclose(edited.joint_speed_limit, speed)
    assert np.allclose(trajectory.servo_speed(edited), speed)
    assert [s[0] for s in servo_spans(edited)[:6]] == pytest.approx(list(edited.reductions))
    assert edited.reductions[0] == 1.25 and edited.ax12a["no_load_speed"] == 5.5
