"""The dynamics' cache follows every number of the model; bad input gets a clear error."""

import pathlib

import mujoco
import numpy as np
import pytest

from meiosis_lab.codegen import cache_dir
from meiosis_lab.dynamics import Dynamics, dynamics_for
from meiosis_lab.errors import InputError
from meiosis_lab.model import load_model, model_path


def _generated():
    return set(pathlib.Path(cache_dir()).glob("meiosis_dynamics_*.py"))


def test_a_changed_mass_re_derives(tmp_path, arm):
    dyn = dynamics_for()
    before = _generated()
    xml = model_path().read_text()
    old = '<inertial mass="0.157015"'  # link3
    assert xml.count(old) == 1
    path = tmp_path / "meiosis.xml"
    path.write_text(xml.replace(old, '<inertial mass="0.257015"'))
    heavy = load_model(path)
    assert heavy.digest != arm.digest
    dyn2 = Dynamics(heavy)
    assert dyn2.numbers["m3"] == pytest.approx(0.257015) and dyn.numbers["m3"] == 0.157015
    new = _generated() - before
    assert len(new) == 2, new  # a numpy and a math module, never the stale ones
    q = heavy.home + 0.1
    data = mujoco.MjData(heavy.mj_model)
    data.qpos[:] = heavy.mj_model.key_qpos[0]
    data.qpos[heavy.qpos_ids] = q
    mujoco.mj_forward(heavy.mj_model, data)
    M = np.zeros((heavy.mj_model.nv,) * 2)
    mujoco.mj_fullM(heavy.mj_model, data, M)
    ix = np.ix_(heavy.dof_ids, heavy.dof_ids)
    np.testing.assert_allclose(dyn2.H(q), M[ix], rtol=0, atol=1e-15)
    assert np.abs(dyn.H(q) - M[ix]).max() > 1e-4
    # the same numbers again: the cached modules are reused
    assert Dynamics(heavy).math is dyn2.math and _generated() - before == new


def test_the_finger_opening_is_a_number_of_the_key():
    a, b = dynamics_for(), dynamics_for(fingers=0.0)
    assert a.math is not b.math
    assert a.numbers["Izz6"] > b.numbers["Izz6"]  # open fingers sit farther from the axis


@pytest.mark.parametrize(
    "bad",
    [np.zeros(5), np.zeros((2, 7)), 0.0, [np.nan] * 6, [0, 0, np.inf, 0, 0, 0], np.full((3, 6), np.nan)],
)
def test_bad_joint_angles_raise_input_error(bad):
    dyn = dynamics_for()
    with pytest.raises(InputError, match="joint angles"):
        dyn.H(bad)
    with pytest.raises(InputError):
        dyn.bias(bad, np.zeros(6))
    with pytest.raises(InputError):
        dyn.bias(np.zeros(6), bad)


def test_bad_fingers_raise_input_error():
    with pytest.raises(InputError, match="finger"):
        dynamics_for(fingers=np.nan)
