"""Calibration (report 4.3.3.a): offsets and lengths injected into a simulated arm are recovered."""

import math

import numpy as np
import pytest

from meiosis_lab import calibration as cal
from meiosis_lab import fk
from meiosis_lab.errors import InputError
from meiosis_lab.model import LENGTHS
from tests.conftest import random_q

NOISE = 1e-4  # [m] 0.1 mm measurement noise


@pytest.fixture(scope="module")
def truth(arm):
    """A simulated arm: a model copy with other lengths and joint zero offsets."""
    lengths = dict(
        arm.lengths,
        l2=arm.lengths["l2"] + 0.0020,
        l3=arm.lengths["l3"] - 0.0015,
        l4=arm.lengths["l4"] + 0.0010,
        l5=arm.lengths["l5"] - 0.0008,
    )
    true = cal.Calibration(np.radians([0.8, -1.2, 1.5, -0.7, 1.0, 1.3]), lengths, float(arm.marker_tip[1]))
    return true, cal.apply_calibration(true)


def measure(truth, q, rng, rotations=False):
    """Marker-tip points (and tool rotations) of the simulated arm at reported angles q."""
    true, model = truth
    p, R = fk(q + true.offsets, tool="marker_tip", model=model)
    p = p + rng.normal(0.0, NOISE, p.shape)
    if rotations:
        from meiosis_lab.rotations import rotx, roty, rotz

        a = rng.normal(0.0, math.radians(0.1), (3, len(q)))
        R = rotz(a[0]) @ roty(a[1]) @ rotx(a[2]) @ R
    return (p, R) if rotations else p


def test_chain_and_its_jacobian(arm, rng):
    q = random_q(arm, rng, 20)
    L = np.array([arm.lengths[n] for n in LENGTHS])
    p, R, J = cal.tip_chain(q, L, arm.marker_tip[1])
    pf, Rf = fk(q, tool="marker_tip")
    assert np.abs(p - pf).max() < 1e-12 and np.abs(R - Rf).max() < 1e-12
    h, x0 = 1e-7, np.zeros(13)

    def f(x):
        return cal.tip_chain(q[0] + x[:6], L + x[6:12], arm.marker_tip[1] + x[12])[0]

    fd = np.stack([(f(x0 + h * e) - f(x0 - h * e)) / (2 * h) for e in np.eye(13)], -1)
    assert np.abs(fd - J[0]).max() < 1e-8


def test_calibrated_model_follows(truth, arm, rng):
    true, model = truth
    assert model.lengths["l2"] == pytest.approx(arm.lengths["l2"] + 0.002)
    q = random_q(arm, rng, 10)
    p, R = fk(q + true.offsets, tool="marker_tip", model=model)
    pc, Rc = true.tool(q)
    assert np.abs(p - pc).max() < 1e-12 and np.abs(R - Rc).max() < 1e-12


def test_recovers_offsets_from_points_and_names_what_it_cannot(truth, arm, rng):
    q = random_q(arm, rng, 40)
    c = cal.calibrate(q, measure(truth, q, rng))
    true = truth[0]
    assert c.residual < 2 * NOISE
    assert np.degrees(np.abs(c.offsets[:5] - true.offsets[:5])).max() < 0.05
    assert any(s.startswith("dq6") for s in c.unidentifiable)  # tip on axis 6
    assert "only dlb + dl1 is determined (dlb - dl1 is not)" in c.unidentifiable
    assert "only dl3 + dl4 is determined (dl3 - dl4 is not)" in c.unidentifiable
    assert c.rank == 9
    qt = random_q(arm, rng, 300)
    p, R = fk(qt + true.offsets, tool="marker_tip", model=truth[1])
    check = cal.validate(c, qt, p, R)
    assert check["max_position"] < 0.5e-3  # 4.3.3.a: 0.5 mm
    before = cal.validate(cal.Calibration(np.zeros(6), dict(arm.lengths), arm.marker_tip[1]), qt, p)
    assert before["max_position"] > 5 * check["max_position"]
    assert np.all(c.std[:5] < math.radians(0.02))


def test_with_rotations_reaches_half_a_millimetre_and_one_degree(truth, arm, rng):
    q = random_q(arm, rng, 40)
    p, R = measure(truth, q, rng, rotations=True)
    c = cal.calibrate(q, p, R)
    assert not any(s.startswith("dq6") for s in c.unidentifiable)
    qt = random_q(arm, rng, 300)
    pt, Rt = fk(qt + truth[0].offsets, tool="marker_tip", model=truth[1])
    check = cal.validate(c, qt, pt, Rt)
    assert check["max_position"] < 0.5e-3 and check["max_orientation"] < math.radians(1.0)


def test_detects_undeterminable_parameters(truth, arm, rng):
    q = random_q(arm, rng, 30)
    p = measure(truth, q, rng)
    c = cal.calibrate(q, p, params=("dq1", "dq2", "dq3", "base_yaw"))
    assert c.unidentifiable == ["only dq1 + base_yaw is determined (dq1 - base_yaw is not)"]
    one = np.repeat(q[:1], 10, axis=0)  # ten dots at one configuration
    c = cal.calibrate(one, measure(truth, one, rng), params=cal.PARAMETERS[:6])
    assert c.rank <= 3 and c.unidentifiable


def test_save_and_load_atomically(truth, tmp_path):
    path = cal.save(truth[0], tmp_path / "calibration.toml")
    back = cal.load(path)
    assert np.array_equal(back.offsets, truth[0].offsets) and back.lengths == truth[0].lengths
    assert sorted(p.name for p in tmp_path.iterdir()) == ["calibration.toml"]
    text = path.read_text()
    assert "[offsets]" in text and "joint1 =" in text and "[lengths]" in text


def test_bad_input(tmp_path, arm, rng):
    q = random_q(arm, rng, 5)
    with pytest.raises(InputError):
        cal.calibrate(q, np.zeros((4, 3)))
    with pytest.raises(InputError):
        cal.calibrate(q, np.full((5, 3), np.nan))
    with pytest.raises(InputError):
        cal.calibrate(q, np.zeros((5, 3)), params=("dq7",))
    with pytest.raises(InputError):
        cal.calibrate(q[:2], np.zeros((2, 3)))  # 6 equations for 13 parameters
    (tmp_path / "bad.toml").write_text("[offsets]\njoint1 = 0.0\n")
    with pytest.raises(InputError, match=r"joint2|lengths"):
        cal.load(tmp_path / "bad.toml")
    with pytest.raises(InputError):
        cal.load(tmp_path / "missing.toml")


def test_bad_arguments_name_what_is_wrong(tmp_path):
    good = cal.Calibration(np.zeros(6), dict.fromkeys(LENGTHS, 0.1), 0.05)
    q = np.zeros((1, 6))
    for call, message in [
        (lambda: cal.tip_chain(q, [0.1] * 5, 0.05), r"lengths must be link lengths .* \(6,\)"),
        (lambda: cal.tip_chain(q, [0.1] * 6, "0.05"), "tip must be the marker tip"),
        (lambda: cal.validate("cal", q, [[0.0, 0.3, 0.1]]), "calibration must be a Calibration"),
        (lambda: cal.validate(good, q, [[0.0, 0.3]]), r"points must be .* \(n, 3\)"),
        (lambda: cal.validate(good, q, np.zeros((2, 3))), "one measured point a configuration"),
        (lambda: cal.apply_calibration(None), "calibration must be a Calibration"),
        (lambda: cal.save(good, 3), "path must be the path of a file"),
        (lambda: cal.save({"offsets": 0}, tmp_path / "c.toml"), "must be a Calibration"),
        (lambda: cal.load(tmp_path), "is not a calibration file"),
        (lambda: cal.calibrate(q, [[0, 0.3, 0.1]], params="dq1"), "params must be a list"),
    ]:
        with pytest.raises(InputError, match=message):
            call()
    bad = cal.Calibration(np.full(6, np.nan), dict.fromkeys(LENGTHS, 0.1), 0.05)
    with pytest.raises(InputError, match="the calibration's offsets must be six"):
        cal.validate(bad, q, [[0.0, 0.3, 0.1]])


def _calibrated_folders(folder):
    return sorted(p.name for p in folder.glob("meiosis-calibrated-*"))


def test_apply_calibration_leaves_no_folder_once_the_model_is_gone(truth, tmp_path, monkeypatch):
    import gc
    import tempfile

    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    kept = cal.apply_calibration(truth[0])
    assert kept.path.parent.parent == tmp_path and kept.path.is_file()  # alive: its MJCF is there
    again = cal.apply_calibration(truth[0], kept)  # a calibrated model's path is read again
    assert again.lengths["l2"] == pytest.approx(truth[0].lengths["l2"])
    model = cal.apply_calibration(truth[0])
    folder = model.path.parent
    assert folder.is_dir() and len(_calibrated_folders(tmp_path)) == 3
    del model
    gc.collect()
    assert not folder.exists() and len(_calibrated_folders(tmp_path)) == 2


def test_apply_calibration_leaves_no_folder_when_the_interpreter_exits(tmp_path):
    import os
    import subprocess
    import sys

    script = (
        "import numpy as np\nfrom meiosis_lab import calibration as cal\n"
        "from meiosis_lab.model import default_model\n"
        "arm = default_model()\n"
        "keep = cal.apply_calibration(cal.Calibration(np.zeros(6), dict(arm.lengths), "
        "float(arm.marker_tip[1])))\nprint(keep.path.parent.exists())\n"
    )
    env = dict(os.environ, TMPDIR=str(tmp_path))
    out = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "True"  # it existed while the model lived
    assert _calibrated_folders(tmp_path) == []
