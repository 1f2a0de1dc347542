"""The public API is the table in ``meiosis_lab/__init__.py`` (issue 11.2), and what students type
wrong gets an answer that teaches (issue 17.1, 18.1).

* A fresh interpreter reaches every name of ``__all__``, ``dir(ml)`` lists them, and ``import
  meiosis_lab`` loads none of the heavy libraries.
* Every ``ml.<name>`` and ``from meiosis_lab... import`` in the labs, the assignments and the README
  is in the table (or in the ``__all__`` of a module the table names): nothing private.
* Degree and millimetre slips warn or say so in the error; pose vectors print where they point.
"""

import json
import pathlib
import re
import subprocess
import sys
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import meiosis_lab as ml
from meiosis_lab import checks, errors

ROOT = pathlib.Path(__file__).resolve().parent.parent
SOURCES = (
    sorted((ROOT / "notebooks").glob("*.ipynb"))
    + sorted((ROOT / "assignments").glob("**/*.ipynb"))
    + [ROOT / "README.md"]
)
LIMITS = ml.load_model().limits
HEAVY = ("mujoco", "sympy", "scipy", "meshcat", "matplotlib", "dynamixel_sdk")


def test_a_fresh_interpreter_reaches_every_name_and_dir_lists_them():
    code = (
        "import sys, meiosis_lab as ml\n"
        f"heavy = [m for m in {HEAVY!r} if m in sys.modules]\n"
        "missing = [n for n in ml.__all__ if getattr(ml, n, None) is None]\n"
        "unlisted = sorted(set(ml.__all__) - set(dir(ml)))\n"
        "print(heavy, missing, unlisted)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        cwd=ROOT,
        check=True,
        env={"MUJOCO_GL": "egl", "PATH": ""},
    ).stdout
    assert out.split() == ["[]", "[]", "[]"], out


def test_the_table_drives_all_and_holds_every_exception():
    assert ml.__all__ == sorted(ml.API)
    for name in errors.__all__:
        assert name in ml.API and getattr(ml, name) is getattr(errors, name), name
    with pytest.raises(AttributeError, match=r"meiosis_lab\.API"):
        ml.dynamics_for  # noqa: B018 - a name of a module, not of the public API


def _code(path: pathlib.Path) -> str:
    """The code a reader is shown: notebook code cells, or the README's python blocks."""
    if path.suffix == ".ipynb":
        cells = json.loads(path.read_text())["cells"]
        return "\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "code")
    return "\n".join(re.findall(r"```python\n(.*?)```", path.read_text(), re.S))


def _public(module_name: str, name: str) -> bool:
    """``name`` is in the ``__all__`` of ``meiosis_lab.<module_name>``, or a public submodule."""
    import importlib

    module = importlib.import_module(f"meiosis_lab.{module_name}")
    if name in getattr(module, "__all__", ()):
        return True
    try:
        importlib.import_module(f"meiosis_lab.{module_name}.{name}")
    except ImportError:
        return False
    return not name.startswith("_")


def _uses(code: str):
    """(what the code wrote, whether it is public) for every use of the package in ``code``."""
    for top, sub in re.findall(r"\bml\.([A-Za-z_]\w*)(?:\.([A-Za-z_]\w*))?", code):
        ok = top in ml.API and (not sub or ml.API[top][1] is not None or _public(top, sub))
        yield f"ml.{top}" + (f".{sub}" if sub else ""), ok
    for module, names in re.findall(r"^\s*from meiosis_lab(\S*) import \(?([^)\n]*)", code, re.M):
        parts = module.lstrip(".").split(".") if module else []
        for name in (n.split(" as ")[0].strip() for n in names.split(",") if n.strip()):
            if not parts:
                ok = name in ml.API
            else:
                ok = (
                    parts[0] in ml.API
                    and ml.API[parts[0]][1] is None
                    and not any(p.startswith("_") for p in parts)
                    and _public(".".join(parts), name)
                )
            yield f"from meiosis_lab{module} import {name}", ok
    for module in re.findall(r"^\s*import meiosis_lab\.(\w+)", code, re.M):
        yield f"import meiosis_lab.{module}", module in ml.API


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: str(p.relative_to(ROOT)))
def test_labs_and_readme_use_only_names_of_the_table(path):
    bad = sorted({use for use, ok in _uses(_code(path)) if not ok})
    assert not bad, f"{path.name} uses names outside the API table: {bad}"


def test_the_usage_collector_catches_private_and_unlisted_names():
    code = (
        "from meiosis_lab.kinematics import _one_pose\nml.dynamics_for(model)\n"
        "from meiosis_lab import fk, nothing\nml.viz.Viewer()\nimport meiosis_lab.codegen\n"
    )
    verdict = dict(_uses(code))
    assert verdict == {
        "ml.dynamics_for": False,
        "ml.viz.Viewer": True,
        "from meiosis_lab.kinematics import _one_pose": False,
        "from meiosis_lab import fk": True,
        "from meiosis_lab import nothing": False,
        "import meiosis_lab.codegen": False,
    }


# -- unit slips (issue 17.1) --------------------------------------------------------------------
LAB00_DEGREES = np.array([30, 60, -100, 0, -50, 0])  # what a student types for 30, 60, ... deg


def test_degrees_typed_as_radians_warn():
    slip = r"these look like degrees: use np\.radians\(\.\.\.\)"
    with pytest.warns(ml.MeiosisWarning, match=slip):
        ml.fk(LAB00_DEGREES)
    with pytest.warns(ml.MeiosisWarning, match="look like degrees"):
        ml.jacobian(LAB00_DEGREES)
    with pytest.warns(ml.MeiosisWarning, match="look like degrees"):
        ml.equations().G(LAB00_DEGREES.astype(float))
    with pytest.raises(ml.JointLimitError, match="look like degrees"):
        ml.check_joint_limits(LAB00_DEGREES)


def test_the_limits_rule_catches_small_degrees_of_an_edited_arm():
    # Limits of +-30 deg: q = 20 (degrees) is within two turns but fits only as degrees.
    limits = np.radians([[-30.0, 30.0]] * 6)
    q = np.array([20.0, -10.0, 5.0, 0.0, 0.0, 12.0])
    assert "degrees" in checks.degrees_hint(q, limits)
    assert checks.degrees_hint(np.radians(q), limits) == ""


@settings(max_examples=200, deadline=None)
@given(hnp.arrays(np.float64, 6, elements=st.floats(0, 1)))
def test_angles_inside_the_limits_never_warn(u):
    q = LIMITS[:, 0] + u * (LIMITS[:, 1] - LIMITS[:, 0])
    with warnings.catch_warnings():
        warnings.simplefilter("error", ml.MeiosisWarning)
        ml.fk(q)
        ml.fk(np.zeros(6))  # outside q3's and q5's limits, but radians all the same


def test_millimetres_typed_as_metres_say_so():
    p_mm, R = np.array([0.0, 300.0, 100.0]), ml.rpy_to_matrix(-np.pi / 2, 0, 0)
    with pytest.raises(
        ml.UnreachableError,
        match="(?i)these look like millimetres: the library "
        r"takes metres \(the pose vector takes mm\)",
    ):
        ml.ik(p_mm, R)
    with pytest.warns(ml.MeiosisWarning, match="look like millimetres"):
        _q, ok = ml.ik_batch(p_mm, R)
    assert not ok.any()
    with pytest.raises(ml.UnreachableError) as info:
        ml.ik(np.array([0.0, 1.0, 0.2]), R)  # metres, just out of reach: no unit hint
    assert "millimetres" not in str(info.value)


def test_unreachable_and_limit_errors_say_where_the_asked_pose_points():
    with pytest.raises(ml.UnreachableError, match="pointing straight down at the table"):
        ml.ik(*ml.vector_to_pose(ml.pointing("down", at=[0, 900, 100])))
    p, R = ml.fk(np.array([0, 0.3, 0.0, 0, -0.5, 0]))  # q3 = 0: only outside its limits
    with pytest.raises(ml.JointLimitError, match="The asked pose has the gripper pointing away"):
        ml.ik(p, R)


# -- pose vectors that say where they point (issue 18.1, 18.2) ----------------------------------
def test_pose_vectors_print_where_the_gripper_points_and_compute_as_arrays():
    v = ml.pose_to_vector(*ml.vector_to_pose([0, 300, 100, -90, 0, 0]))
    assert "pointing straight down at the table, jaws along x" in repr(v)
    assert "pointing straight down at the table" in str(v) and "300" in str(v)
    for result in (v + 0.0, v * 2, np.round(v, 1), v - v, np.abs(v)):
        assert type(result) is np.ndarray
    np.testing.assert_allclose(v, [0, 300, 100, -90, 0, 0], atol=1e-9)
    assert isinstance(v.sum(), float) and v.tolist()[1] == pytest.approx(300)
    np.testing.assert_allclose(v[:3] * 1e-3, [0, 0.3, 0.1])
    batch = ml.pose_to_vector(*ml.fk(np.zeros((4, 6))))
    assert batch.shape == (4, 6) and "pointing" not in repr(batch) and "pointing" in str(batch[0])
    assert ml.describe_pose(v) == (
        "tool point at (0, 300, 100) mm, " + ml.orientation_words(ml.vector_to_pose(v)[1], at=v[:3])
    )


def test_named_orientations_are_accepted_wherever_a_pose_vector_is():
    v = ml.pointing("down", at=[0, 300, 100])
    assert "straight down" in repr(v)
    p, R = ml.vector_to_pose(v)
    for q in ml.ik(p, R):
        assert ml.orientation_words(ml.fk(q)[1], at=[0, 300, 100]).startswith("pointing straight down")
    np.testing.assert_allclose(ml.vector_to_pose(list(v))[1], R)


def test_simarm_takes_a_named_orientation_and_names_a_degrees_slip():
    with ml.SimArm(compensation="offset") as arm:  # gravity offset: the README's arm
        arm.move_to(ml.pointing("down", at=[0, 300, 100]))
        p, R = ml.fk(arm.q)
        with pytest.raises(ml.JointLimitError, match="look like degrees"), warnings.catch_warnings():
            warnings.simplefilter("error", ml.MeiosisWarning)  # the error says it: no second warning
            arm.move_joints(LAB00_DEGREES)
    words = ml.orientation_words(R, at=p * 1e3)
    assert words.startswith("pointing straight down at the table"), words
    assert np.linalg.norm(p - [0, 0.3, 0.1]) < 0.005, p  # measured 2.1 mm


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: ml.fk("0, 0, 0, 0, 0, 0"), "q must be joint angles .* got the text"),
        (lambda: ml.fk([[0] * 6, [0] * 5]), "not a rectangular block"),
        (lambda: ml.fk(np.zeros(6) + 0j), "complex"),
        (lambda: ml.eigen_angle(np.eye(3), np.full((3, 3), np.nan)), "R_b .* NaN"),
        (lambda: ml.ik(np.full(3, 1e300), np.eye(3)), "too large"),
        (lambda: ml.equations().d(np.full(6, 1e300), np.zeros(6)), "too large"),
        (lambda: ml.workspace.cross_section(resolution="fine"), "resolution"),
        (lambda: ml.workspace.cross_section(z_min=np.nan), "z_min"),
        (lambda: ml.workspace.cross_section(limits=[[0, 1]] * 5), "limits"),
        (lambda: ml.accuracy.monte_carlo(np.zeros(6), n=10**9), "n must be"),
    ],
)
def test_bad_input_gets_an_input_error_naming_the_argument(call, message):
    with pytest.raises(ml.InputError, match=message):
        call()
