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
    found = [
        f"{path.relative_to(PACKAGE)}:{line}: {text}"
        for path in sorted(PACKAGE.rglob("*.py"))
        for line, text in _code_numbers(path)
        if re.fullmatch(r"[\d.]+", text) and round(float(text), 6) in facts | {round(x, 6) for x in facts}
    ]
    assert not found, "numbers of the arm typed in code (read them from ArmModel):\n" + "\n".join(found)


def test_the_chain_structure_is_written_once():
    pattern = re.compile(
        r"\(\s*2\s*,\s*0\s*,\s*0\s*,\s*1\s*,\s*0\s*,\s*1\s*\)|rotz\s*,\s*rotx\s*,\s*rotx\s*,\s*roty"
    )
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


def _code(path: pathlib.Path) -> str:
    """The code of ``path`` without its comments and string literals (docstrings included)."""
    skip = {tokenize.COMMENT, tokenize.STRING, getattr(tokenize, "FSTRING_MIDDLE", -1)}
    tokens = tokenize.generate_tokens(io.StringIO(path.read_text(encoding="utf-8")).readline)
    return " ".join(token.string for token in tokens if token.type not in skip)


_QUINTIC = re.compile(
    r"\b15\s*/\s*8\b|\b1\.875\b|\b10\s*\*\s*\w+\s*\*\*\s*3\b|\b10\s*-\s*15\s*\*\s*\w+"
    r"|\b6\s*\*\s*\w+\s*\*\*\s*5\b|\b30\s*\*\s*\w+\s*\*\*\s*2\s*-\s*60"
)


def test_the_quintic_and_its_peak_ratio_have_one_home():
    places = sorted(str(p.relative_to(PACKAGE)) for p in PACKAGE.rglob("*.py") if _QUINTIC.search(_code(p)))
    assert places == ["motion_profile.py"], places


def _messages(path: pathlib.Path):
    """The text of every string and f-string in ``path`` that is not a docstring."""
    import ast

    tree = ast.parse(path.read_text(encoding="utf-8"))
    docs = {
        id(node.body[0].value)
        for node in ast.walk(tree)
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef))
        and node.body
        and isinstance(node.body[0], ast.Expr)
    }
    inner = {id(v) for node in ast.walk(tree) if isinstance(node, ast.JoinedStr) for v in node.values}
    return [
        ast.unparse(node)
        for node in ast.walk(tree)
        if (
            isinstance(node, ast.JoinedStr)
            or (isinstance(node, ast.Constant) and isinstance(node.value, str))
        )
        and id(node) not in docs
        and id(node) not in inner
    ]


_LIMIT_MESSAGE = re.compile(r"deg\S*\s+is outside its limits")  # the refusal's wording


def test_the_joint_limit_message_has_one_home():
    places = sorted(
        str(p.relative_to(PACKAGE))
        for p in PACKAGE.rglob("*.py")
        if any(_LIMIT_MESSAGE.search(m) for m in _messages(p))
    )
    assert places == ["joint_limits.py"], places


def test_a_copy_of_the_quintic_or_the_message_is_found(tmp_path):
    """The two checks above fail on a second copy (they are not vacuous)."""
    copy = tmp_path / "copy.py"
    copy.write_text("def s(u):\n    return 10 * u**3 - 15 * u**4 + 6 * u**5  # 15 / 8\n")
    assert _QUINTIC.search(_code(copy))
    copy.write_text("PEAK = 15 / 8\n")
    assert _QUINTIC.search(_code(copy))
    copy.write_text('raise E(f"{name} = {v:.2f} deg is outside its limits {lo} to {hi}")\n')
    assert any(_LIMIT_MESSAGE.search(m) for m in _messages(copy))
    copy.write_text('def f():\n    """q = 1 deg is outside its limits: refused."""\n')
    assert not any(_LIMIT_MESSAGE.search(m) for m in _messages(copy))
    copy.write_text('"""s = 10 tau^3 - 15 tau^4 (15/8)"""  # a docstring only\n')
    assert not _QUINTIC.search(_code(copy))


_ONE_MESSAGE = (
    r"joint ?\d: -?\d+\.\d\d deg( at t = \d+\.\d{3} s)? is outside its limits -?\d+\.\d to "
    r"-?\d+\.\d deg by \d+\.\d\d deg; nothing moved \((sample \d+, |configuration "
    r"\(\d+,\), )?report 4\.3\.6\.a\)\."
)


def test_every_limit_refusal_speaks_the_one_message(arm):
    from meiosis_lab import trajectory
    from meiosis_lab.arm import check_path
    from meiosis_lab.hardware.driver.servo_mounting import ServoMounting

    bad = arm.home.copy()
    bad[2] = 0.0  # joint 3's range is all negative
    refusals = {
        "check_joint_limits": lambda: ml.check_joint_limits(bad),
        "a batch": lambda: ml.check_joint_limits(np.stack([arm.home, bad])),
        "check_path": lambda: check_path([0.0, 1.0], [arm.home, bad], arm.limits, 10.0),
        "joint_trajectory": lambda: trajectory.joint_trajectory(arm.home, bad, model=arm),
        "a servo goal": lambda: ServoMounting.default(arm).joints(arm)[2].check(0.0),
    }
    for name, refuse in refusals.items():
        with pytest.raises(ml.JointLimitError) as info:
            refuse()
        assert re.fullmatch(_ONE_MESSAGE, str(info.value).split(" These look")[0]), (name, str(info.value))
        assert "0.00 deg" in str(info.value), name
