"""``meiosis-lab teach --emulated``: the pendant served by Voilà on 127.0.0.1, seen in Chromium.

Each page visit starts a kernel and, in it, an emulated bus; the processes are counted in the
tree under the command (kernels are ``ipykernel_launcher``, buses ``meiosis_lab.hardware.emulator``)
and, once seen, followed by their ids, so one orphaned by its kernel would still be found.
"""

import os
import pathlib
import signal
import socket
import subprocess
import sys
import time

import numpy as np
import pytest

pytest.importorskip("voila")
playwright = pytest.importorskip("playwright.sync_api")
psutil = pytest.importorskip("psutil")
Image = pytest.importorskip("PIL.Image")

from tests.test_viz_jupyterlab import wait_for_port  # noqa: E402

CHROMIUM = "/usr/bin/chromium"
ARGS = ["--no-sandbox", "--disable-gpu", "--use-gl=swiftshader", "--enable-unsafe-swiftshader"]
ACCENT = np.array([0.96, 0.47, 0.12]) * 255  # the model's orange PLA parts
CULL_AFTER = 8  # [s] the app's culler: a page gone this long without a goodbye loses its kernel
KERNEL, EMULATOR = "ipykernel_launcher", "meiosis_lab.hardware.emulator"
pytestmark = pytest.mark.skipif(not os.path.exists(CHROMIUM), reason="chromium is not installed")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def app(tmp_path):
    port = free_port()
    env = dict(os.environ, MUJOCO_GL="egl")
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "meiosis_lab",
            "teach",
            "--emulated",
            "--no-browser",
            "--http-port",
            str(port),
            "--cull-after",
            str(CULL_AFTER),
        ],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    wait_for_port(port, 300)  # a busy machine starts Voilà slowly
    yield proc, port
    os.killpg(proc.pid, signal.SIGTERM)
    proc.wait(timeout=30)


def listening(pid):
    """Addresses every process of the tree under ``pid`` listens on."""
    tree = [psutil.Process(pid)] + psutil.Process(pid).children(recursive=True)
    return {
        c.laddr.ip for p in tree for c in p.net_connections(kind="inet") if c.status == psutil.CONN_LISTEN
    }


def test_the_app_shows_the_arm_and_the_controls_on_loopback_only(app, tmp_path):
    proc, port = app
    shot = tmp_path / "teach_app.png"
    with playwright.sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        try:
            page = browser.new_page(viewport={"width": 1280, "height": 1100})
            page.goto(f"http://127.0.0.1:{port}/", timeout=180_000)
            page.wait_for_selector(".meiosis-pendant", timeout=120_000)
            assert page.locator(".meiosis-pendant .widget-slider").count() == 7  # 6 joints, grip
            assert page.get_by_role("button", name="replay").count() == 1
            assert page.get_by_text("torque on").count() >= 1
            page.wait_for_timeout(5000)  # the 3-D view loads its scene
            page.screenshot(path=str(shot), full_page=True)
            pendant_text = page.locator(".meiosis-pendant").inner_text()
        finally:
            browser.close()
        addresses = listening(proc.pid)
    assert addresses and addresses <= {"127.0.0.1"}, addresses
    assert "the gripper is pointing" in pendant_text
    img = np.asarray(Image.open(shot).convert("RGB"), dtype=float)
    view = img[:450]  # the 3-D view sits on top
    assert (np.linalg.norm(view - ACCENT, axis=-1) < 40).sum() > 100  # the orange arm is drawn
    if os.environ.get("MEIOSIS_SHOTS"):  # a folder to keep the screenshot in, to look at it
        pathlib.Path(os.environ["MEIOSIS_SHOTS"], shot.name).write_bytes(shot.read_bytes())


def descendants(pid, marker):
    """Ids of the processes under ``pid`` whose command line holds ``marker``."""
    found = set()
    for p in psutil.Process(pid).children(recursive=True):
        try:
            if marker in " ".join(p.cmdline()) and p.status() != psutil.STATUS_ZOMBIE:
                found.add(p.pid)
        except psutil.NoSuchProcess:
            pass
    return found


def alive(pids):
    """The ids of ``pids`` still running (a zombie has ended)."""
    running = set()
    for pid in pids:
        try:
            if psutil.Process(pid).status() != psutil.STATUS_ZOMBIE:
                running.add(pid)
        except psutil.NoSuchProcess:
            pass
    return running


def until(condition, timeout):
    """Poll ``condition()`` every 0.25 s until it is truthy or ``timeout`` [s] passes; its last value."""
    deadline = time.monotonic() + timeout
    while not (value := condition()) and time.monotonic() < deadline:
        time.sleep(0.25)
    return value


def test_a_closed_page_ends_its_kernel_and_its_emulator(app):
    """Three visits: two pages closed as a browser closes a tab (``beforeunload`` runs: Voilà's
    shutdown beacon), one whose renderer just goes (no goodbye: only the culler can end it)."""
    proc, port = app
    seen_kernels, seen_emulators = set(), set()
    with playwright.sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        try:
            for goodbye in (True, True, False):
                page = browser.new_page(viewport={"width": 1280, "height": 1100})
                page.goto(f"http://127.0.0.1:{port}/", timeout=180_000)
                page.wait_for_selector(".meiosis-pendant", timeout=180_000)
                kernels = until(lambda: descendants(proc.pid, KERNEL), 30)
                emulators = until(lambda: descendants(proc.pid, EMULATOR), 30)
                assert len(kernels) == 1 and len(emulators) == 1, (kernels, emulators)
                seen_kernels |= kernels
                seen_emulators |= emulators
                page.close(run_before_unload=goodbye)
                # the beacon ends it at once; the culler within CULL_AFTER + its interval
                gone = until(lambda: not alive(seen_kernels | seen_emulators), 4 * CULL_AFTER + 60)  # noqa: B023 (the function is called at once, in this turn of the loop)
                assert gone, (
                    f"still running after the page closed (goodbye={goodbye}): "
                    f"{alive(seen_kernels | seen_emulators)}"
                )
        finally:
            browser.close()
    assert len(seen_kernels) == 3 and len(seen_emulators) == 3  # one of each per visit
    assert not descendants(proc.pid, KERNEL) and not descendants(proc.pid, EMULATOR)
