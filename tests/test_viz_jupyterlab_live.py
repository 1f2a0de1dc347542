"""The pendant on the emulated bus, in JupyterLab in headless Chromium: a person's mouse and keys.

The test owns the emulated bus (so it reads the servos' true angles from the emulator's control
channel, apart from anything the kernel or the page says); the notebook opens ``RealArm`` on its
port and shows ``ml.viz.teach(arm)``. In the browser: a mouse drag of the q1 slider, then three
waypoints typed into the slider's read-out and added with the button, saved, deleted from the
list, loaded again and replayed, all with the pendant's own widgets.
"""

import contextlib
import json
import re
import threading

import numpy as np
import pytest

pytest.importorskip("dynamixel_sdk")
import tests.test_viz_jupyterlab as browser
from meiosis_lab import hardware as hw
from tests.test_viz_jupyterlab import nbformat, pendant, run_all_in_jupyterlab, run_last_cell
from tests.test_viz_live import PATIENCE, TICKS, distance_to_path, truth, until, watch

pytestmark = browser.pytestmark  # skipped where chromium is not installed

SETUP = (
    "import os\nos.environ.setdefault('MUJOCO_GL', 'egl')\nimport numpy as np\n"
    "import meiosis_lab as ml\nfrom meiosis_lab import hardware as hw"
)
STATE = (
    "print('LIVE', repr(float(np.degrees(panel.goal[0]))), len(panel.waypoints), "
    "repr(float(arm.path_bounds()[1][0])), repr(panel.message[:80]))"
)


@pytest.fixture(scope="module")
def live_lab(tmp_path_factory):
    root = tmp_path_factory.mktemp("jupyterlab-live")
    with hw.EmulatedBus() as emu:
        cells = [
            SETUP,
            f"arm = hw.RealArm({emu.port!r}, retries=6, latency_ms=16)\npanel = ml.viz.teach(arm)\npanel",
            STATE,
        ]
        nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(c) for c in cells])
        nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
        nbformat.write(nb, root / "live.ipynb")
        with run_all_in_jupyterlab(root, "live.ipynb") as page:
            yield page, emu, root


def live_state(page):
    """(goal q1 [deg], number of waypoints, joint 1's speed limit [rad/s], message)."""
    text = run_last_cell(page, "print('LIVE'")
    match = re.search(r"LIVE (\S+) (\d+) (\S+) '(.*)'", text)
    assert match, text
    goal, n, speed, message = match.groups()
    return float(goal), int(n), float(speed), message


def q1_readout(page):
    return pendant(page).locator(".widget-slider").first.locator(".widget-readout")


def shown_q1(page):
    """The q1 slider's read-out [deg], or None while the page has not drawn it."""
    text = q1_readout(page).inner_text().strip().replace("−", "-")
    return float(text) if text else None


def type_q1(page, degrees: float):
    """Type a value into q1's slider read-out, as a person does, and press Enter."""
    readout = q1_readout(page)
    readout.click()
    page.keyboard.press("Control+A")
    page.keyboard.type(f"{degrees:g}")
    page.keyboard.press("Enter")


def button(page, name: str):
    pendant(page).get_by_role("button", name=name).first.click()


def test_a_mouse_drag_of_a_slider_moves_the_arm_within_the_servos_speed(live_lab):
    page, emu, _ = live_lab
    start, _, speed, _ = live_state(page)
    handle = pendant(page).locator(".widget-slider").first.locator(".noUi-handle")
    box = handle.bounding_box()
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    with sampling(emu) as samples:  # the servos' truth, from before the drag on
        page.mouse.move(x, y)
        page.mouse.down()
        page.mouse.move(x + 30, y, steps=20)  # a drag of 30 px in 20 moves: a stream of values
        page.mouse.up()
        assert until(lambda: shown_q1(page) is not None and abs(shown_q1(page) - start) > 5)
        goal, _, _, message = live_state(page)
        assert until(lambda: abs(samples[-1][1][0] - np.radians(goal)) < TICKS)  # it got there
    assert message == ""
    assert shown_q1(page) == pytest.approx(goal, abs=0.05)  # the slider shows the goal
    t, q = np.array([s[0] for s in samples]), np.array([s[1] for s in samples])
    assert abs(q[0, 0] - np.radians(start)) < TICKS  # watched from the start of the motion
    later = np.searchsorted(t, t + 0.1)  # rates over at least 0.1 s of the emulator's time
    ok = later < len(t)
    rate = np.abs(q[later[ok], 0] - q[ok, 0]) / (t[later[ok]] - t[ok])
    assert rate.max() <= 1.25 * speed  # never (much) faster than the servo may go


@contextlib.contextmanager
def sampling(emu):
    """The emulated arm's true joints, sampled every 20 ms in a thread while the block runs:
    a list of (emulator time [s], q [rad] (6,)) that grows meanwhile."""
    samples, stop = [truth(emu)], threading.Event()

    def run():
        while not stop.wait(0.02):
            samples.append(truth(emu))

    thread = threading.Thread(target=run, daemon=True)
    thread.start()
    try:
        yield samples
    finally:
        stop.set()
        thread.join(timeout=30)


def test_three_waypoints_from_the_buttons_saved_loaded_and_replayed(live_lab):
    page, emu, root = live_lab
    points = (10.0, 30.0, -10.0)  # [deg] q1 at each waypoint
    for q1 in points:
        type_q1(page, q1)
        assert until(lambda: abs(truth(emu)[1][0] - np.radians(q1)) < TICKS), q1  # noqa: B023 (the function is called at once, in this turn of the loop)
        button(page, "add pose")
    file = pendant(page).locator(".widget-text", has_text="file").locator("input")
    file.fill("three.json")
    file.press("Enter")
    button(page, "save")
    saved = root / "three.json"
    assert until(lambda: saved.exists() and len(json.loads(saved.read_text())["waypoints"]) == 3)
    q_saved = np.radians([w["q"] for w in json.loads(saved.read_text())["waypoints"]])
    np.testing.assert_allclose(q_saved[:, 0], np.radians(points), atol=TICKS)
    listing = pendant(page).locator(".widget-select select")
    for _ in points:  # empty the list from the page: select the first, delete
        listing.select_option(index=0)
        button(page, "delete")
    assert until(lambda: listing.locator("option").count() == 0)
    button(page, "load")
    assert until(lambda: listing.locator("option").count() == 3)
    type_q1(page, 0.0)  # start the replay away from the first waypoint
    assert until(lambda: abs(truth(emu)[1][0]) < TICKS)
    button(page, "replay")
    closest, last = np.full(len(q_saved), np.inf), [truth(emu)[1]]

    def passed_all(q):  # the closest the path (straight between samples) came to each point
        for k, point in enumerate(q_saved):
            closest[k] = min(closest[k], distance_to_path(np.array([last[0], q]), point))
        last[0] = q
        return bool(np.all(closest < TICKS))

    watch(emu, passed_all, PATIENCE)
    assert np.all(closest < TICKS), np.degrees(closest)  # the arm passed through each
    _, n, _, message = live_state(page)
    assert n == 3 and message == "", message
