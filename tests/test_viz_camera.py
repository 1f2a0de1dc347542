"""The camera frames what matters: checked against a pinhole projection, and on screen in Chromium
(the arm's bounding box, the gripper's width open and closed, a workspace cloud with the arm)."""

import os
import time

import numpy as np
import pytest

pytest.importorskip("meshcat")
sync_api = pytest.importorskip("playwright.sync_api")
Image = pytest.importorskip("PIL.Image")

from meiosis_lab.errors import InputError  # noqa: E402
from meiosis_lab.viz import Viewer, camera  # noqa: E402

CHROMIUM = "/usr/bin/chromium"
ARGS = ["--no-sandbox", "--disable-gpu", "--use-gl=swiftshader", "--enable-unsafe-swiftshader"]
SIZE = (800, 600)
needs_chromium = pytest.mark.skipif(not os.path.exists(CHROMIUM), reason="chromium is not installed")
ACCENT = np.array([0.96, 0.47, 0.12]) * 255  # the model's orange PLA parts


def project(points, position, look_at, fov=camera.FOV, aspect=camera.ASPECT):
    """Where a pinhole camera at ``position`` looking at ``look_at`` (z up) puts ``points``:
    normalised screen coordinates, -1 ... 1 across and up (the reference for ``fit``)."""
    forward = np.asarray(look_at, float) - position
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, [0, 0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    rel = np.asarray(points, float) - position
    depth = rel @ forward
    t = np.tan(fov / 2)
    return np.c_[rel @ right / depth / (t * aspect), rel @ up / depth / t], depth


@pytest.mark.parametrize("seed", range(5))
def test_fit_puts_every_point_in_view_and_the_farthest_at_the_fill(seed):
    rng = np.random.default_rng(seed)
    pts = rng.uniform(-0.5, 0.5, (200, 3)) * rng.uniform(0.1, 2, 3) + rng.uniform(-1, 1, 3)
    direction = rng.uniform(-1, 1, 3)
    fill = rng.uniform(0.5, 1.0)
    position, look_at = camera.fit(pts, direction=direction, fill=fill)
    xy, depth = project(pts, position, look_at)
    assert (depth > 0).all()
    assert np.abs(xy).max() == pytest.approx(fill, rel=1e-6)  # one point touches the fill...
    assert np.abs(xy).max(axis=0).max() <= fill * (1 + 1e-9)  # ...and none goes beyond
    back = (position - look_at) / np.linalg.norm(position - look_at)
    assert back == pytest.approx(direction / np.linalg.norm(direction))


def test_fit_centres_the_arm():
    """The arm's extents on screen balance to within 3 % of the view (the centring is iterated
    under perspective, not solved exactly: a point set deep along the view centres less well)."""
    with Viewer() as viewer:
        pts = viewer.arm_points()
    xy, _ = project(pts, *camera.fit(pts))
    assert xy[:, 0].max() + xy[:, 0].min() == pytest.approx(0, abs=0.06)
    assert xy[:, 1].max() + xy[:, 1].min() == pytest.approx(0, abs=0.06)


def test_fit_refuses_bad_input():
    with pytest.raises(InputError, match="finite points"):
        camera.fit(np.full((3, 3), np.nan))
    with pytest.raises(InputError, match="fill"):
        camera.fit(np.zeros((2, 3)), fill=1.5)
    with pytest.raises(InputError, match="vertical"):
        camera.fit(np.ones((2, 3)), direction=[0, 0, 1])


class Browser:
    """One Chromium page on a viewer's URL; ``shot()`` returns the view as an (h, w, 3) array."""

    def __init__(self, url, path):
        self._play = sync_api.sync_playwright().start()
        self._browser = self._play.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        self.page = self._browser.new_page(viewport={"width": SIZE[0], "height": SIZE[1]})
        self.page.goto(url)
        self.page.wait_for_function("() => typeof viewer !== 'undefined' && viewer.scene_tree")
        self.path = path

    def shot(self, name, quiet=0.5, timeout=30.0):
        """Shoot once the page has drawn what it was sent: no new message for ``quiet`` [s] (a
        busy machine delays them; at most ``timeout`` [s]), then two frames drawn."""
        count, still, deadline = -1, time.monotonic(), time.monotonic() + timeout
        while time.monotonic() < deadline:
            now = self.page.evaluate("() => viewer.num_messages_received")
            if now != count:
                count, still = now, time.monotonic()
            elif time.monotonic() - still >= quiet:
                break
            time.sleep(0.1)
        self.page.evaluate(
            "() => new Promise(done => { viewer.set_dirty(); "
            "requestAnimationFrame(() => requestAnimationFrame(done)); })"
        )
        file = self.path / f"{name}.png"
        self.page.screenshot(path=str(file))
        return np.asarray(Image.open(file).convert("RGB"), dtype=float)

    def close(self):
        self._browser.close()
        self._play.stop()


def box(mask):
    """Bounding box (left, top, right, bottom) [px] of the True pixels."""
    rows, cols = np.nonzero(mask)
    return cols.min(), rows.min(), cols.max() + 1, rows.max() + 1


@pytest.fixture(scope="module")
def viewer():
    with Viewer() as v:
        yield v


@pytest.fixture
def browser(viewer, tmp_path):
    b = Browser(viewer.url, tmp_path)
    yield b
    b.close()


def hide_all_but(viewer, keep):
    """Hide every body and extra except the bodies named in ``keep`` (and the floor)."""
    for path in viewer._paths.values():
        viewer.vis[path].set_property("visible", path.rsplit("/", 1)[1] in keep)
    for path in ("meiosis/tool_frame", "floor", "/Axes"):
        viewer.vis[path].set_property("visible", False)


def show_all(viewer):
    for path in [*viewer._paths.values(), "meiosis/tool_frame", "floor", "/Axes", "meiosis"]:
        viewer.vis[path].set_property("visible", True)


@needs_chromium
def test_the_arm_fills_at_least_a_third_of_the_view(viewer, browser):
    viewer.set_q(viewer.model.home)
    viewer.vis["meiosis"].set_property("visible", False)
    empty = browser.shot("empty")
    viewer.vis["meiosis"].set_property("visible", True)
    arm = browser.shot("arm")
    mask = np.abs(arm - empty).sum(axis=-1) > 30
    left, top, right, bottom = box(mask)
    width, height = (right - left) / SIZE[0], (bottom - top) / SIZE[1]
    print(f"arm box {width:.2f} x {height:.2f} of the view = {width * height:.2f} of its area")
    assert width * height >= 1 / 3
    assert left > 0 and top > 0 and right < SIZE[0] and bottom < SIZE[1]  # all of it in view
    # against the pinhole projection of the arm's boxes: the same height on screen
    xy, _ = project(viewer.arm_points(), *camera.fit(viewer.arm_points()), aspect=SIZE[0] / SIZE[1])
    assert height == pytest.approx(np.ptp(xy[:, 1]) / 2, abs=0.08)


@needs_chromium
def test_open_and_closed_gripper_differ_clearly_on_screen(viewer, browser):
    narrow, wide = viewer.model.gripper_width_range
    hide_all_but(viewer, {"finger_left", "finger_right"})
    try:
        viewer.vis["meiosis/bodies/finger_left"].set_property("visible", False)
        viewer.vis["meiosis/bodies/finger_right"].set_property("visible", False)
        empty = browser.shot("no_fingers")
        viewer.vis["meiosis/bodies/finger_left"].set_property("visible", True)
        viewer.vis["meiosis/bodies/finger_right"].set_property("visible", True)
        widths = {}
        for name, w in (("closed", narrow), ("open", wide)):
            viewer.set_q(viewer.model.home, width_mm=1e3 * w)
            img = browser.shot(name)
            left, _, right, _ = box(np.abs(img - empty).sum(axis=-1) > 30)
            widths[name] = right - left
    finally:
        show_all(viewer)
        viewer.set_q(viewer.model.home, width_mm=1e3 * (narrow + wide) / 2)
    print(f"gripper on screen: closed {widths['closed']} px, open {widths['open']} px")
    # the finger gap's change, projected at the gripper: the reference for the pixels
    T = {w: viewer.body_transforms(viewer.model.home, width_mm=1e3 * w) for w in (narrow, wide)}
    pads = [
        T[w][f"meiosis/bodies/{f}"][:3, 3] for w in (narrow, wide) for f in ("finger_left", "finger_right")
    ]
    xy, _ = project(np.array(pads), *camera.fit(viewer.arm_points()), aspect=SIZE[0] / SIZE[1])
    expected = (abs(xy[2, 0] - xy[3, 0]) - abs(xy[0, 0] - xy[1, 0])) / 2 * SIZE[0]
    assert widths["open"] - widths["closed"] >= 15  # pixels a person sees at once
    assert widths["open"] - widths["closed"] == pytest.approx(expected, rel=0.35)


@needs_chromium
def test_a_workspace_cloud_is_translucent_framed_and_shows_the_arm(tmp_path):
    rng = np.random.default_rng(1)
    u = rng.normal(size=(3000, 3))
    cloud = 0.45 * u / np.linalg.norm(u, axis=1, keepdims=True) * rng.uniform(0.45, 1, (3000, 1)) ** (1 / 3)
    cloud[:, 2] = np.abs(cloud[:, 2]) + 0.22  # a bowl about the shoulder, like lab 09's
    with Viewer() as viewer:
        b = Browser(viewer.url, tmp_path)
        try:
            arm_only = b.shot("arm_only")
            viewer.points("bowl", cloud, color=(0.2, 0.4, 0.9), size=0.008)
            both = b.shot("cloud")
            viewer.vis["meiosis"].set_property("visible", False)
            cloud_only = b.shot("cloud_only")
            viewer.delete("clouds")
            empty = b.shot("empty")
        finally:
            b.close()
    cloud_px = np.abs(cloud_only - empty).sum(axis=-1) > 30
    left, top, right, bottom = box(cloud_px)
    print(f"cloud box {left}..{right} x {top}..{bottom} px")
    assert left > 0 and top > 0 and right < SIZE[0] and bottom < SIZE[1]  # framed: none cut off
    assert (right - left) * (bottom - top) > 0.3 * SIZE[0] * SIZE[1]
    accent = lambda img: np.linalg.norm(img - ACCENT, axis=-1) < 60  # noqa: E731
    orange_alone = (np.abs(arm_only - empty).sum(axis=-1) > 30).sum()
    assert accent(both).sum() > 100, "the arm's orange parts do not show through the cloud"
    # translucent: where the cloud lies over the background, the background still shows
    over = cloud_px & (np.abs(cloud_only - empty).sum(axis=-1) < 600)
    assert over.sum() > 0.5 * cloud_px.sum() and orange_alone > 0
