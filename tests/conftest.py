"""Shared fixtures: a private cache folder for generated code, the model, random configurations;
and the serial set, the tests ``make test`` runs alone after the others (``SERIAL``)."""

import os
import tempfile

import numpy as np
import pytest

os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("MEIOSIS_CACHE_DIR", tempfile.mkdtemp(prefix="meiosis-cache-"))

# The serial set: ``make test`` runs every other test on two workers (pytest-xdist, a file's items
# on one worker, in order: ``-n 2 --dist loadfile -m "not serial"``), then these alone
# (``-m serial``). A file (or one test, ``file::name``) is here when it judges the clock, starts a
# browser, a hub or a server it waits on, or runs grading boxes whose limits or leftovers it checks:
# beside another heavy test it would measure the neighbour. Why each is here:
SERIAL = {
    "tests/test_hub.py": "JupyterHub, its proxy, two spawned servers and Chromium, waited on by the clock",
    "tests/test_viz_app.py": "Voila, Chromium and an emulated bus; a closed page's kernel must end in time",
    "tests/test_viz_app_port.py": "Voila on a port, waited on by the clock",
    "tests/test_viz_camera.py": "Chromium's WebGL canvas, judged once its frames are still for a while",
    "tests/test_viz_ink_view.py": "Chromium drawing the ink",
    "tests/test_viz_jupyterlab.py": "JupyterLab and Chromium running a lab, readouts awaited by the clock",
    "tests/test_viz_jupyterlab_live.py": "JupyterLab, Chromium and the emulated servos' speed",
    "tests/test_viz_proxy.py": "jupyter-server-proxy, a server and Chromium",
    "tests/test_viz_viewer.py": "a kernel's viewer in Chromium",
    "tests/test_packaging.py": "a fresh venv and pip install, then JupyterLab opening lab 00",
    "tests/test_course_copy.py": "meiosis-lab lab's JupyterLab server, waited on by the clock",
    "tests/test_grading_box.py": "three boxes at once, a batch in bounded time, every nobody-process counted",
    "tests/test_grading_limits.py": "a fork, a memory hog and an unkillable loop against the box's limits",
    "tests/test_grading_batch.py": "a batch with a 15 s cell timeout, and no box process of this run left",
    "tests/test_grading_kit.py": "a grader killed mid-batch by the clock, and its boxes' timeouts",
    "tests/test_emulator_timing.py": "the guard's CPU share and the adapter latency, measured",
    "tests/test_hardware_emulator.py": "the emulated servos' speed and reply times, measured",
    "tests/test_hardware_real_arm.py": "a move's duration judged by the clock",
    "tests/test_hardware_stopping.py": "Ctrl-C and the slow park, sampled by the clock",
    "tests/test_follow.py": "a plan streamed at its pace, judged by the clock",
    "tests/test_docs.py::test_the_failure_drill_runs_and_prints_what_the_guide_shows": (
        "the drill's printed story changes when an overloaded machine makes a reply late"
    ),
}


@pytest.hookimpl(tryfirst=True)  # before ``-m`` selects by it
def pytest_collection_modifyitems(items):
    """Mark ``serial`` the items of ``SERIAL`` (the notebooks' too: this sees every item)."""
    for item in items:
        test = item.nodeid.split("[")[0]
        if test.split("::")[0] in SERIAL or test in SERIAL:
            item.add_marker(pytest.mark.serial)


@pytest.fixture(scope="session")
def arm():
    from meiosis_lab.model import default_model

    return default_model()


@pytest.fixture
def rng():
    return np.random.default_rng(20261212)


def random_q(arm, rng, n):
    """``n`` configurations drawn uniformly inside the joint limits [rad]."""
    lo, hi = arm.limits[:, 0], arm.limits[:, 1]
    return rng.uniform(lo, hi, size=(n, 6))
