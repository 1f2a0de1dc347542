"""Tick, speed and load conversions, the calibration file, and its crash-proof saving."""

import math
import os
import signal
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from meiosis_lab.errors import InputError, JointLimitError
from meiosis_lab.hardware import ServoMounting, load_calibration, save_calibration
from meiosis_lab.hardware.driver.bringup import calibrate_direction, calibrate_offset
from meiosis_lab.hardware.driver.control_table import SPEED_UNIT_RPM
from meiosis_lab.hardware.driver.control_table import ControlTable as CT
from meiosis_lab.hardware.driver.servo_map import gripper_reduction, servo_spans
from meiosis_lab.hardware.driver.units import (
    ServoJoint,
    load_fraction,
    rpm_to_rad_s,
    signed_from_register,
    speed_to_units,
    units_to_speed,
)
from meiosis_lab.model import default_model


@pytest.fixture(scope="module")
def model():
    return default_model()


@pytest.fixture(scope="module")
def joints(model):
    return ServoMounting.default(model).joints(model)


def test_spans_come_from_the_model(model):
    spans = servo_spans(model)
    assert [s[0] for s in spans[:6]] == list(model.reductions)
    assert all(s[1] == model.ax12a["resolution"] for s in spans)
    assert np.allclose([s[2:] for s in spans[:6]], model.limits)
    assert gripper_reduction(model) > 0


def test_default_calibration_fits_every_range_in_the_servo(joints):
    for joint in joints:
        lo, hi = joint.tick_limits()
        assert 0 <= lo < hi <= CT.GOAL_POSITION.high, joint.name
        assert math.isclose(
            (joint.ticks_float(joint.lower) + joint.ticks_float(joint.upper)) / 2, 511.5, abs_tol=1e-2
        )


@settings(max_examples=300, deadline=None)
@given(st.integers(0, 6), st.floats(0, 1))
def test_ticks_round_trip_and_never_leave_the_limits(joints, k, fraction):
    joint = joints[k]
    q = joint.lower + fraction * (joint.upper - joint.lower)
    t = joint.ticks(q)
    assert joint.lower - 1e-9 <= joint.angle(t) <= joint.upper + 1e-9
    assert abs(joint.angle(t) - q) <= joint.resolution / joint.reduction + 1e-12


def test_direction_and_offset_map_ticks():
    j = ServoJoint("j", reduction=2.0, resolution=0.01, offset=600, direction=-1, lower=-1.0, upper=1.0)
    assert j.ticks(0.0) == 600 and j.ticks(0.1) == 580
    assert j.angle(580) == pytest.approx(0.1)


def test_out_of_range_angles_name_value_and_range(joints):
    lo, hi = np.degrees(joints[2].lower), np.degrees(joints[2].upper)
    with pytest.raises(JointLimitError, match=rf"joint3: 0\.00 deg .* {lo:.1f} to {hi:.1f} deg by"):
        joints[2].ticks(0.0)
    with pytest.raises(InputError, match="finite"):
        joints[0].ticks(float("nan"))
    off = ServoJoint("j", 1.0, 0.01, offset=1000, direction=1, lower=-1, upper=1)
    with pytest.raises(JointLimitError, match=r"tick 1050, outside the servo's 0\.\.1023.*recalib"):
        off.ticks(0.5)


def test_speed_and_load_units():
    assert speed_to_units(rpm_to_rad_s(SPEED_UNIT_RPM * 100)) == 100
    assert units_to_speed(0) == math.inf
    assert units_to_speed(100) == pytest.approx(rpm_to_rad_s(11.1))
    with pytest.raises(InputError, match=r"1\.\.1023"):
        speed_to_units(rpm_to_rad_s(200))
    with pytest.raises(InputError, match="positive"):
        speed_to_units(0.0)
    assert signed_from_register(1024 + 300) == -300 and signed_from_register(300) == 300
    assert load_fraction(1024 + 1000) == pytest.approx(-1.0)


def test_joint_speed_goes_through_the_reduction(joints):
    j = joints[1]
    units = j.speed_units(0.5)
    assert units_to_speed(units) / j.reduction >= 0.5
    assert j.joint_speed(units) == pytest.approx(units_to_speed(units) / j.reduction)


def test_calibration_steps():
    assert calibrate_direction(400, 450) == 1 and calibrate_direction(400, 350) == -1
    with pytest.raises(InputError, match="turn the joint at least 20 ticks"):
        calibrate_direction(400, 405)
    assert calibrate_offset(700, 0.5, 2.0, 0.01, -1) == pytest.approx(800)


def test_calibration_toml_round_trip(tmp_path, model):
    cal = ServoMounting.default(model).replace("joint4", direction=-1, offset=530.25)
    path = save_calibration(cal, tmp_path / "calibration.toml")
    assert load_calibration(path) == cal
    assert "joint4" in path.read_text() and path.read_text().startswith("#")


@pytest.mark.parametrize(
    "text, match",
    [
        ("version = 1\n", "lacks|needs id"),
        ("version = 9\n", "version 9"),
        ("not toml [", "not valid TOML"),
    ],
)
def test_bad_calibration_files_say_why(tmp_path, text, match):
    path = tmp_path / "c.toml"
    path.write_text(text)
    with pytest.raises(InputError, match=match):
        load_calibration(path)


def test_repeated_ids_are_refused(model):
    with pytest.raises(InputError, match="repeat"):
        ServoMounting.default(model, ids=(1, 2, 3, 4, 5, 6, 6))


_WRITER = textwrap.dedent("""
    import os, sys, time
    from meiosis_lab.hardware import calibration as c
    from meiosis_lab.model import default_model
    new = c.Calibration.default(default_model()).replace("joint1", offset=123.0)
    real_fsync = os.fsync
    def stall(fd):  # the new file is written but not yet in place: crash here
        print("saving", flush=True)
        time.sleep(60)
    os.fsync = stall
    c.save_calibration(new, sys.argv[1])
""")


def test_a_writer_killed_mid_save_leaves_the_old_file_whole(tmp_path, model):
    path = tmp_path / "calibration.toml"
    old = ServoMounting.default(model).replace("joint2", offset=400.5)
    save_calibration(old, path)
    before = path.read_bytes()
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    writer = subprocess.Popen(
        [sys.executable, "-c", _WRITER, str(path)], stdout=subprocess.PIPE, text=True, env=env
    )
    try:
        assert writer.stdout.readline().strip() == "saving"
        temps = [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]
        assert temps and temps[0].stat().st_size > 0  # the new text sits in the temporary
    finally:
        writer.send_signal(signal.SIGKILL)
        writer.wait()
        writer.stdout.close()
    assert path.read_bytes() == before
    assert load_calibration(path) == old
    save_calibration(old.replace("joint1", offset=1.0), path)  # the next save still works
    assert load_calibration(path)["joint1"].offset == 1.0
