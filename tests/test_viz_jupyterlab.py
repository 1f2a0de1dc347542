"""Lab 00 in JupyterLab in headless Chromium: what a hobbyist sees, not what the kernel says.

A copy of lab 00 (outside the repository, so no output lands in it) with two cells added at the
end: one counts the view's updates, one prints the kernel's state. The test runs it all from the
Run menu, then types into the pendant's boxes as a person would.
"""

import contextlib
import os
import pathlib
import re
import signal
import socket
import subprocess
import sys
import time

import numpy as np
import pytest

nbformat = pytest.importorskip("nbformat")
playwright = pytest.importorskip("playwright.sync_api")
Image = pytest.importorskip("PIL.Image")

CHROMIUM = "/usr/bin/chromium"
ARGS = ["--no-sandbox", "--disable-gpu", "--use-gl=swiftshader", "--enable-unsafe-swiftshader"]
LAB = pathlib.Path(__file__).resolve().parents[1] / "notebooks" / "00_welcome.ipynb"
TOKEN = "meiosis-browser-test"
YELLOW = np.array([0xF0, 0xC0, 0x00], dtype=float)  # the approach arrow (viz/tool_frame.py)
pytestmark = pytest.mark.skipif(not os.path.exists(CHROMIUM), reason="chromium is not installed")

COUNT = "draws = []\nviewer.listeners.append(lambda v: draws.append(v.q.copy()))"
STATE = (
    "print('STATE', len(draws), repr(panel.pose[2].value), repr(float(panel.vector[2])), "
    "repr(panel.message[:40]), list(np.degrees(viewer.q).round(1)))"
)


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for_port(port: int, timeout: float) -> None:
    """Wait up to ``timeout`` [s] until something listens on 127.0.0.1:``port``."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            socket.create_connection(("127.0.0.1", port), 1).close()
            return
        except OSError:
            time.sleep(0.5)


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    root = tmp_path_factory.mktemp("jupyterlab")
    nb = nbformat.read(LAB, as_version=4)
    nb.cells += [nbformat.v4.new_code_cell(COUNT), nbformat.v4.new_code_cell(STATE)]
    nbformat.write(nb, root / LAB.name)
    with run_all_in_jupyterlab(root, LAB.name) as page:
        yield page, root


@contextlib.contextmanager
def run_all_in_jupyterlab(root, name):
    """JupyterLab on 127.0.0.1 serving ``root``, notebook ``name`` open in headless Chromium
    and run from the Run menu (Run All Cells); yields the page, stops both after."""
    port = free_port()
    env = dict(
        os.environ,
        MUJOCO_GL="egl",
        JUPYTER_CONFIG_DIR=str(root / ".config"),
        JUPYTER_RUNTIME_DIR=str(root / ".runtime"),
    )
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "jupyter",
            "lab",
            "--no-browser",
            "--ServerApp.ip=127.0.0.1",
            f"--ServerApp.port={port}",
            "--ServerApp.port_retries=0",
            f"--ServerApp.root_dir={root}",
            f"--IdentityProvider.token={TOKEN}",
            "--LabApp.news_url=",
            "--allow-root",
        ],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    try:
        wait_for_port(port, 300)  # a busy machine imports JupyterLab slowly
        with playwright.sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=CHROMIUM, args=ARGS)
            try:
                page = browser.new_page(viewport={"width": 1400, "height": 1000})
                page.goto(f"http://127.0.0.1:{port}/lab/tree/{name}?token={TOKEN}", timeout=300_000)
                page.wait_for_selector(".jp-Notebook", timeout=300_000)
                time.sleep(2)
                dialog = page.locator(".jp-Dialog button.jp-mod-accept")
                if dialog.count():
                    dialog.first.click()
                page.locator(".lm-MenuBar-itemLabel", has_text="Run").first.click()
                page.locator(".lm-Menu-itemLabel", has_text="Run All Cells").first.click()
                wait_idle(page)
                yield page
            finally:
                browser.close()
    finally:
        os.killpg(proc.pid, signal.SIGTERM)
        proc.wait(timeout=30)


def wait_idle(page, timeout=600):
    time.sleep(2)
    page.wait_for_selector(".jp-Notebook-ExecutionIndicator[data-status='idle']", timeout=timeout * 1000)
    time.sleep(1)


def pendant(page):
    box = page.locator(".meiosis-pendant").first
    box.scroll_into_view_if_needed()
    time.sleep(1.5)  # JupyterLab renders what is on screen: let the widgets catch up
    return box


def run_last_cell(page, marker: str) -> str:
    """Run the last cell holding ``marker`` (at the notebook's end) and return its text."""
    page.locator(".jp-WindowedPanel-outer").first.evaluate("e => e.scrollTop = e.scrollHeight")
    time.sleep(1.5)  # the notebook draws the cells now on screen
    cell = page.locator(".jp-CodeCell", has_text=marker).last
    cell.scroll_into_view_if_needed()
    cell.locator(".jp-InputArea-editor").click()
    page.keyboard.press("Shift+Enter")
    wait_idle(page)
    time.sleep(1)
    return cell.inner_text()


def state(page):
    """Run the last cell (the kernel's state) and parse its output."""
    text = run_last_cell(page, "print('STATE'")
    match = re.search(r"STATE (\d+) (\S+) (\S+) '(.*)' \[(.*)\]", text)
    assert match, text
    n, box, vector, message, q = match.groups()
    q = [float(re.sub(r"np\.float64\((.*)\)", r"\1", v)) for v in q.split(", ")]
    return int(n), float(box), float(vector), message, np.array(q)


def type_into(page, label: str, value: str):
    box = pendant(page).locator(".widget-text", has_text=label).locator("input")
    box.fill(value)
    box.press("Enter")
    time.sleep(1.5)


def arrow_centroid(page, path):
    frame = pendant(page).locator("iframe").first
    frame.screenshot(path=str(path))
    if os.environ.get("MEIOSIS_SHOTS"):  # a folder to keep the screenshots in, to look at them
        pathlib.Path(os.environ["MEIOSIS_SHOTS"], path.name).write_bytes(path.read_bytes())
    img = np.asarray(Image.open(path).convert("RGB"), dtype=float)
    rows, cols = np.nonzero(np.linalg.norm(img - YELLOW, axis=-1) < 70)
    assert rows.size > 5, f"the approach arrow is not on screen ({rows.size} yellow pixels)"
    return np.array([rows.mean(), cols.mean()])


def test_run_all_keeps_the_out_of_reach_message_and_the_sliders_match_the_view(lab):
    page, _ = lab
    box = pendant(page)
    assert "out of reach" in box.inner_text()  # lab 00's unreachable pose, after Run All
    _n, _, _, message, q = state(page)
    assert "cannot go to" in message
    box.scroll_into_view_if_needed()  # state() scrolled to the end: JupyterLab draws only what is on screen
    readouts = box.locator(".widget-slider .widget-readout")
    deadline = time.monotonic() + 30  # a busy machine draws the readouts late
    while time.monotonic() < deadline and not all(t.strip() for t in readouts.all_inner_texts()[:6]):
        time.sleep(0.2)
    shown = [float(s.replace("−", "-")) for s in readouts.all_inner_texts()[:6]]
    np.testing.assert_allclose(shown, q, atol=0.051)  # after animate: the sliders show the view


def test_a_typed_pose_stays_as_typed_and_the_view_moves_once(lab):
    page, _ = lab
    before, *_ = state(page)
    type_into(page, "z (mm)", "150")
    n, box, vector, message, _ = state(page)
    assert (box, vector) == (150.0, 150.0)  # exactly as typed, in the widget and the state
    assert n == before + 1  # one view update for one Enter: no echo
    assert message == ""  # the successful move cleared the old refusal
    assert pendant(page).locator(".widget-text", has_text="z (mm)").locator("input").input_value() == "150"


def test_the_arrow_and_the_words_follow_the_roll_box(lab, tmp_path):
    page, _ = lab
    type_into(page, "roll (°)", "-90")
    down_words = pendant(page).inner_text()
    down = arrow_centroid(page, tmp_path / "roll_-90.png")
    type_into(page, "roll (°)", "0")
    level_words = pendant(page).inner_text()
    level = arrow_centroid(page, tmp_path / "roll_0.png")
    assert "pointing straight down at the table" in down_words
    assert "pointing away from the base" in level_words and "straight down" not in level_words
    assert np.linalg.norm(level - down) > 10  # [px] the arrow moved on screen
