"""The model loader reads every number from the MJCF and refuses a chain that is not the report's."""

import pathlib
import re

import numpy as np
import pytest

import meiosis_lab as ml
from meiosis_lab.kinematics import Kinematics
from meiosis_lab.model import load_model, model_path


def test_lengths_and_limits_are_the_reports(arm):
    mm = {k: v * 1e3 for k, v in arm.lengths.items()}
    assert mm["lb"] + mm["l1"] == pytest.approx(220.8, abs=1e-9)
    for key, value in (("l2", 250), ("l3", 200), ("l4", 80), ("l5", 52.5)):
        assert mm[key] == pytest.approx(value, abs=1e-9)
    degrees = [(-180, 180), (-9.7, 177.5), (-150.6, -19.3), (-180, 180), (-180, -1.6), (-180, 180)]
    np.testing.assert_allclose(arm.limits, np.radians(degrees), atol=1e-12)


def test_servo_facts_and_gripper_come_from_the_model(arm):
    assert arm.ax12a["gear_ratio"] == 254 and arm.ax12a["mass"] == pytest.approx(0.0546)
    assert arm.reductions.shape == (6,) and (arm.reductions > 0).all()
    closed, opened = arm.gripper_width_range
    assert closed < 0.018 < opened  # closes past the 18 mm marker (report 4.3.7.a)
    for width in (closed, 0.018, opened):
        assert arm.finger_to_width(arm.width_to_finger(width)) == pytest.approx(width)
    assert np.all(arm.home >= arm.limits[:, 0]) and np.all(arm.home <= arm.limits[:, 1])


def test_scene_includes_the_same_arm():
    scene = load_model(model_path("scene.xml"))
    assert scene.lengths == load_model().lengths
    assert scene.digest != load_model().digest  # the scene adds bodies, so other numbers


def _edited(tmp_path, pattern, replacement):
    source = model_path().read_text()
    text, count = re.subn(pattern, replacement, source, count=1)
    assert count == 1, pattern
    path = tmp_path / "meiosis.xml"
    path.write_text(text)
    return path


def test_an_edited_length_flows_into_the_kinematics(tmp_path, arm):
    l2 = arm.lengths["l2"]
    path = _edited(tmp_path, r'(<body name="link3"[^>]*pos=")0 ([0-9.]+) 0"', r'\g<1>0 0.3 0"')
    edited = load_model(path)
    assert edited.lengths["l2"] == pytest.approx(0.3) and l2 == pytest.approx(0.25)
    assert edited.digest != arm.digest
    p, _ = ml.fk(np.zeros(6), model=edited)
    np.testing.assert_allclose(p, [0, 0.6325, 0.2208], atol=1e-12)
    kin = Kinematics(edited)
    assert kin.np.__file__ != Kinematics(arm).np.__file__  # a new cache entry, never stale code


@pytest.mark.parametrize(
    "pattern, replacement, message",
    [
        (r'(<body name="link3"[^>]*pos=")0 ([0-9.]+) 0"', r'\g<1>0.01 \g<2> 0"', "link offset"),
        (r'(<body name="link4")', r'\1 quat="0.9 0.1 0 0"', "rotated"),
        (r'<key name="home"[^/]*/>', "", "home"),
    ],
)
def test_a_model_that_breaks_the_chain_is_refused(tmp_path, pattern, replacement, message):
    with pytest.raises(ml.ModelError, match=message):
        load_model(_edited(tmp_path, pattern, replacement))


def test_a_file_that_does_not_compile_is_a_model_error(tmp_path):
    bad = tmp_path / "bad.xml"
    bad.write_text("<mujoco><worldbody><body></mujoco>")
    with pytest.raises(ml.ModelError, match="cannot compile"):
        load_model(bad)


def test_the_wheel_ships_the_model(tmp_path):
    """``pip install .`` (a JupyterHub image) gets models/ inside the package (setup.py's hook)."""
    import subprocess
    import sys
    import zipfile

    root = pathlib.Path(__file__).parents[1]
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--quiet",
            "--no-deps",
            "--no-build-isolation",
            "-w",
            str(tmp_path),
            str(root),
        ],
        check=True,
        capture_output=True,
    )
    names = zipfile.ZipFile(next(tmp_path.glob("*.whl"))).namelist()
    assert {"meiosis_lab/models/meiosis/meiosis.xml", "meiosis_lab/models/meiosis/scene.xml"} <= set(names)
    assert pathlib.Path(model_path()).name == "meiosis.xml"


def test_one_checked_accessor_reads_custom_numbers(arm):
    import mujoco

    from meiosis_lab.errors import ModelError

    index = mujoco.mj_name2id(arm.mj_model, mujoco.mjtObj.mjOBJ_NUMERIC, "gripper_pinion_radius")
    assert arm.numeric("gripper_pinion_radius") == arm.mj_model.numeric_data[arm.mj_model.numeric_adr[index]]
    with pytest.raises(ModelError, match="no numeric 'gripper_pinion_radiu'"):
        arm.numeric("gripper_pinion_radiu")  # a typo is an error, never another number
    assert arm.numeric("not_there", default=1.5) == 1.5
