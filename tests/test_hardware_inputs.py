"""The bring-up functions of ``ml.hardware`` check their arguments through the one input check:
a bad one gets an ``InputError`` naming it, what it got and what it expects, and nothing
reaches the bus (the loopback double's packet log stays empty; ``scan`` never opens its port).
"""

import math
import re

import numpy as np
import pytest

import meiosis_lab as ml
from meiosis_lab.errors import InputError
from meiosis_lab.hardware import (
    Calibrator,
    ServoMounting,
    calibrate_direction,
    calibrate_offset,
    describe_errors,
    guided_calibration,
    load_calibration,
    save_calibration,
    scan,
    set_id,
)
from meiosis_lab.hardware.driver import bringup
from meiosis_lab.hardware.driver.bus import Bus
from meiosis_lab.hardware.emulator.emulated_servo import EmulatedServo
from tests.loopback import LoopbackHandler

BAD_IDS = [-1, 254, 3.5, "3", None, True, float("nan"), [1, 2], 1e300]


@pytest.fixture
def handler():
    return LoopbackHandler([EmulatedServo(i) for i in (1, 2)])


@pytest.fixture
def bus(handler):
    with Bus("loopback", handler=handler) as b:
        yield b


@pytest.mark.parametrize("old, new", [(1, bad) for bad in BAD_IDS] + [(bad, 3) for bad in BAD_IDS])
def test_set_id_with_a_bad_id_sends_nothing(bus, handler, old, new):
    with pytest.raises(InputError, match=r"^(old|new) must be the servo's (present|new) ID"):
        set_id(bus, old, new)
    assert handler.sent == []


def test_set_id_still_renumbers_a_servo(bus, handler):
    set_id(bus, 2, 9)
    assert sorted(s.id for s in handler.servos) == [1, 9]


def test_set_id_needs_a_bus():
    with pytest.raises(InputError, match=r"^bus must be an open Bus"):
        set_id("/dev/ttyUSB0", 1, 2)


@pytest.mark.parametrize(
    "kwargs, named",
    [
        (dict(port=""), "port"),
        (dict(port=3), "port"),
        (dict(port=None), "port"),
        (dict(baudrates=[300_000]), "an AX-12A cannot run"),
        (dict(baudrates="1000000"), "baudrates"),
        (dict(baudrates=[1e300]), "baudrates[0]"),
        (dict(baudrates=[]), "scan needs"),
        (dict(ids=[0, 254]), "ids[1]"),
        (dict(ids=range(10**12)), "ids"),
        (dict(ids=[2.5]), "ids[0]"),
        (dict(progress="print"), "progress"),
        (dict(latency_ms=0), "latency_ms"),
        (dict(latency_ms=float("inf")), "latency_ms"),
    ],
)
def test_scan_refuses_bad_input_before_it_opens_the_port(monkeypatch, kwargs, named):
    def no_bus(*args, **kw):
        raise AssertionError("scan opened the port for a bad input")

    monkeypatch.setattr(bringup, "Bus", no_bus)
    args = {"port": "/dev/ttyUSB0", "baudrates": [1_000_000], **kwargs}
    with pytest.raises(InputError, match=rf"^{re.escape(named)}"):
        scan(**args)


def test_calibrate_offset_is_finite_or_refused_at_random_inputs():
    """At random inputs in and far outside the ranges: a finite offset that matches the formula
    computed independently, or an ``InputError`` naming the argument."""
    rng = np.random.default_rng(17)
    answered = refused = 0
    for _ in range(2000):
        ticks = int(rng.integers(-50, 1100))
        q_ref = float(rng.choice([rng.uniform(-15, 15), np.nan, np.inf, 1e300], p=[0.7, 0.1, 0.1, 0.1]))
        reduction = float(rng.choice([rng.uniform(-2, 1200), 0.0, np.nan], p=[0.8, 0.1, 0.1]))
        resolution = float(rng.choice([rng.uniform(0, 0.01), 1e-300, 7.0, np.inf], p=[0.7, 0.1, 0.1, 0.1]))
        direction = int(rng.choice([1, -1, 0, 2], p=[0.4, 0.4, 0.1, 0.1]))
        try:
            offset = calibrate_offset(ticks, q_ref, reduction, resolution, direction)
        except InputError as exc:
            refused += 1
            assert str(exc).split(" must be")[0] in ("ticks", "q_ref", "reduction", "resolution", "direction")
            continue
        answered += 1
        assert math.isfinite(offset)
        assert offset == pytest.approx(ticks - direction * reduction * q_ref / resolution)
        assert 0 <= ticks <= 1023 and abs(q_ref) <= 4 * math.pi and direction in (1, -1)
    assert answered > 100 and refused > 100


@pytest.mark.parametrize(
    "args, named",
    [
        ((100, "200"), "after"),
        ((-1, 200), "before"),
        ((100, 200, 0), "min_ticks"),
        ((100.5, 200), "before"),
    ],
)
def test_calibrate_direction_names_a_bad_reading(args, named):
    with pytest.raises(InputError, match=rf"^{named} must be"):
        calibrate_direction(*args)


@pytest.mark.parametrize("bits", [-1, 256, "overload", 2.5, None, float("nan")])
def test_describe_errors_takes_a_byte(bits):
    with pytest.raises(InputError, match=r"^bits must be a status packet's error byte"):
        describe_errors(bits)
    assert describe_errors(0x24) == "overheating, overload"


def test_guided_calibration_refuses_bad_input_before_anything_is_sent(bus, handler):
    model = ml.load_model()
    calibrator = Calibrator(bus, model, ServoMounting.default(model, ids=(1, 2, 3, 4, 5, 6, 7)))
    for kwargs, named in (
        (dict(ask="yes"), "ask"),
        (dict(names=["joint7"]), "names[0]"),
        (dict(names="joint1"), "names"),
        (dict(calibrator=bus), "calibrator"),
    ):
        args = {"calibrator": calibrator, "ask": lambda *a: None, **kwargs}
        with pytest.raises(InputError, match=rf"^{re.escape(named)} must be"):
            guided_calibration(**args)
    for call in (lambda: calibrator.read_ticks("elbow"), lambda: calibrator.record_zero(3)):
        with pytest.raises(InputError, match=r"^name must be one of"):
            call()
    assert handler.sent == []


def test_calibration_files_that_cannot_be_read_or_written(tmp_path):
    model = ml.load_model()
    (tmp_path / "binary.toml").write_bytes(b"\xff\xfe\x00")
    for path in (tmp_path / "missing.toml", tmp_path, tmp_path / "binary.toml"):
        with pytest.raises(InputError, match=r"cannot read the calibration"):
            load_calibration(path)
    for path in (3, None, ""):
        with pytest.raises(InputError, match=r"^path must be the path of a file"):
            load_calibration(path)
    with pytest.raises(InputError, match=r"cannot write the calibration"):
        save_calibration(ServoMounting.default(model), tmp_path / "no" / "such" / "folder.toml")
    with pytest.raises(InputError, match=r"^calibration must be a ServoMounting"):
        save_calibration({"joint1": 1}, tmp_path / "c.toml")
    written = save_calibration(ServoMounting.default(model), tmp_path / "c.toml")
    assert load_calibration(written) == ServoMounting.default(model)


def test_emulate_takes_a_config_dict():
    with pytest.raises(InputError, match=r"^config must be a dict"):
        ml.hardware.emulate(["--ids", "1"])
