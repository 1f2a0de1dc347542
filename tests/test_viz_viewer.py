"""The viewer in a real browser: headless chromium screenshots show the arm and its motion."""

import shutil
import subprocess
import tempfile
import time

import numpy as np
import pytest

pytest.importorskip("meshcat")
Image = pytest.importorskip("PIL.Image")

import meiosis_lab as ml  # noqa: E402
from meiosis_lab import fk  # noqa: E402
from meiosis_lab.viz import Viewer, teach  # noqa: E402

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
needs_chromium = pytest.mark.skipif(CHROMIUM is None, reason="chromium is not installed")
SIZE = (800, 600)
ACCENT = np.array([0.96, 0.47, 0.12]) * 255  # the model's "accent" material (orange PLA)


OFFLINE = ["--proxy-server=127.0.0.1:9", "--host-resolver-rules=MAP * ~NOTFOUND"]  # no network


def screenshot(url, path, budget_ms=3000, extra=()):
    """Load ``url`` in headless chromium and return the screenshot as an (h, w, 3) array."""
    with tempfile.TemporaryDirectory() as profile:
        args = [
            CHROMIUM,
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--enable-unsafe-swiftshader",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            f"--user-data-dir={profile}",
            f"--screenshot={path}",
            f"--window-size={SIZE[0]},{SIZE[1]}",
            f"--virtual-time-budget={budget_ms}",
            *extra,
            url,
        ]
        subprocess.run(args, capture_output=True, timeout=60, check=True)
    return np.asarray(Image.open(path).convert("RGB"), dtype=float)


def accent_pixels(img):
    """Pixels within 40 of the accent orange; the background is a blue gradient and grid."""
    return np.linalg.norm(img - ACCENT, axis=-1) < 40


@pytest.fixture(scope="module")
def viewer():
    with Viewer() as v:
        yield v


@pytest.fixture(scope="module")
def shots(tmp_path_factory):
    return tmp_path_factory.mktemp("shots")


@needs_chromium
def test_screenshot_shows_the_arm(viewer, shots):
    viewer.vis["meiosis"].set_property("visible", False)
    empty = screenshot(viewer.url, shots / "background.png")
    viewer.vis["meiosis"].set_property("visible", True)
    img = screenshot(viewer.url, shots / "arm.png")
    differs = np.abs(img - empty).sum(axis=-1) > 30
    rows, cols = np.nonzero(differs)
    assert differs.sum() > 2000, f"only {differs.sum()} pixels differ from the background"
    # the arm stands in the middle of the view, not at the edges
    assert 0.2 * SIZE[0] < cols.mean() < 0.8 * SIZE[0] and 0.15 * SIZE[1] < rows.mean() < 0.85 * SIZE[1]
    assert accent_pixels(img).sum() > accent_pixels(empty).sum() + 300  # the orange PLA parts


@needs_chromium
def test_moving_a_slider_moves_the_arm_on_screen(viewer, shots):
    panel = teach(viewer=viewer)
    before = screenshot(viewer.url, shots / "before.png")
    panel.joints[0].value = 60.0  # q1 [deg]
    assert np.allclose(viewer.q[0], np.radians(60.0))
    after = screenshot(viewer.url, shots / "after.png")
    changed = np.abs(after - before).sum(axis=-1) > 30
    assert changed.sum() > 1000, f"only {changed.sum()} pixels changed"
    panel.joints[0].value = 0.0


@needs_chromium
def test_exported_html_shows_the_arm_offline(viewer, shots):
    path = viewer.export_html(shots / "arm.html")
    text = path.read_text()
    assert 'src="http' not in text and 'href="http' not in text  # three.js is inlined
    img = screenshot(path.as_uri(), shots / "offline.png", extra=OFFLINE)
    assert accent_pixels(img).sum() > 200


def page_shots(url, path, offline=False):
    """Screenshots [(h, w, 3) arrays] of ``url`` in a Playwright-driven chromium, one a call of
    the generator, each after two frames drawn: for waiting on what a page shows, not on a
    clock (``--screenshot --virtual-time-budget`` hung one CI run on an animated page)."""
    sync_api = pytest.importorskip("playwright.sync_api")
    args = ["--no-sandbox", "--disable-gpu", "--use-gl=swiftshader", "--enable-unsafe-swiftshader"]
    with sync_api.sync_playwright() as play:
        browser = play.chromium.launch(executable_path=CHROMIUM, args=args + (OFFLINE if offline else []))
        try:
            page = browser.new_page(viewport={"width": SIZE[0], "height": SIZE[1]})
            page.goto(url)
            page.wait_for_function("() => typeof viewer !== 'undefined' && viewer.scene_tree")
            while True:
                page.evaluate(
                    "() => new Promise(done => requestAnimationFrame(() => requestAnimationFrame(done)))"
                )
                page.screenshot(path=str(path))
                yield np.asarray(Image.open(path).convert("RGB"), dtype=float)
        finally:
            browser.close()


def settled(shots, timeout=60.0, until=lambda img: True):
    """The first of ``shots`` equal to the one before and passing ``until`` (within ``timeout``
    [s]: a busy machine draws slowly); else the last, for the caller's assert to judge."""
    previous, deadline = None, time.monotonic() + timeout
    for img in shots:
        if previous is not None and np.array_equal(img, previous) and until(img):
            return img
        if time.monotonic() > deadline:
            return img
        previous = img
        time.sleep(0.2)
    raise AssertionError("no screenshot")


@needs_chromium
def test_animation_plays_in_the_exported_page(viewer, shots):
    q0 = viewer.model.home
    q1 = q0 + np.radians([70, 0, 0, 0, 0, 0])
    still_page = viewer.export_html(shots / "still.html").as_uri()
    still = settled(
        page_shots(still_page, shots / "still.png"), until=lambda img: accent_pixels(img).sum() > 200
    )
    qs = np.linspace(q0, q1, 16)
    anim = viewer.animate(qs, fps=30)
    assert len(anim.clips) == len(viewer._moving) + 1  # the bodies and the tool frame
    path = viewer.export_html(shots / "animated.html")

    def moved(img):  # pixels the animation changed from the still pose
        return (np.abs(img - still).sum(axis=-1) > 30).sum()

    end = settled(
        page_shots(path.as_uri(), shots / "animated.png", offline=True), until=lambda img: moved(img) > 1000
    )
    assert moved(end) > 1000  # it ended elsewhere (offline: the page needs no network)
    viewer.set_q(q0)


def test_extras_are_drawn_and_deleted(viewer):
    before = viewer.static_html().count("fetch(")
    p, R = fk(viewer.model.home)
    viewer.frame("tool", p, R)
    viewer.target("goal", p + [0, 0, 0.05], R)
    viewer.tool_path(fk(np.linspace(viewer.model.home, viewer.model.home + 0.3, 20))[0])
    viewer.points("shell", np.random.default_rng(0).uniform(-0.3, 0.3, (500, 3)), fit=False)
    viewer.ink([[0, 0.3, 0], [0.02, 0.3, 0], [0.02, 0.32, 0]])
    assert viewer.static_html().count("fetch(") >= before + 6
    for what in ("frames", "targets", "paths", "clouds", "ink"):
        viewer.delete(what)
    assert viewer.static_html().count("fetch(") == before


def test_bad_input_names_the_value(viewer):
    with pytest.raises(ValueError, match=r"joint 3: .* outside its limits"):
        viewer.set_q(np.zeros(6))  # q3 = 0 is outside -150.6 ... -19.3 deg
    with pytest.raises(ValueError, match="gripper width"):
        viewer.set_q(viewer.model.home, width_mm=1000.0)
    with pytest.raises(
        ValueError,
        match=r"^an ink stroke must be points \[m\] of shape "
        r"\(n, 3\); got shape \(3,\)",
    ):
        viewer.ink([1, 2, 3])


def test_the_width_is_millimetres_as_the_arm_takes_it_and_metres_warn(viewer):
    home, (lo, hi) = viewer.model.home, viewer.model.gripper_width_range
    viewer.set_q(home, width_mm=hi * 1e3)
    assert viewer.width == pytest.approx(hi)  # [m]
    with pytest.warns(ml.MeiosisDeprecationWarning, match=r"Viewer.set_q\(width_mm=\.\.\. \[mm\]\)"):
        viewer.set_q(home, lo)  # the old spelling, metres
    assert viewer.width == pytest.approx(lo)
    with pytest.raises(ValueError, match="not both"):
        viewer.set_q(home, lo, width_mm=lo * 1e3)


def test_fingers_follow_the_width(viewer):
    lo, hi = np.asarray(viewer.model.gripper_width_range) * 1e3  # [mm]
    narrow = viewer.body_transforms(viewer.model.home, width_mm=lo)
    wide = viewer.body_transforms(viewer.model.home, width_mm=hi)

    def gap(T):
        left, right = T["meiosis/bodies/finger_left"], T["meiosis/bodies/finger_right"]
        return np.linalg.norm(left[:3, 3] - right[:3, 3])

    span = np.ptp(viewer.model.gripper_width_range)
    assert gap(wide) - gap(narrow) == pytest.approx(span, abs=1e-9)


def test_url_goes_through_the_proxy_on_jupyterhub(viewer, monkeypatch):
    monkeypatch.setenv("JUPYTERHUB_SERVICE_PREFIX", "/user/ada/")
    port = viewer._server.port
    assert viewer.url == f"/user/ada/proxy/{port}/viewer"
    assert "srcdoc=" in viewer.iframe(static=True) and 'src="/user/ada' in viewer.iframe()
    monkeypatch.setattr("meiosis_lab.viz.viewer._has_proxy", lambda: False)
    assert "srcdoc=" in viewer._repr_html_()  # no proxy on this hub: the embedded scene


def marker_trajectory(arm, heights):
    """Joint angles that sweep the marker tip along x at y = 0.3 m over ``heights`` [m]."""
    _p_home, R = fk(arm.home)
    xs = np.linspace(-0.05, 0.05, len(heights))
    q, out = arm.home, []
    for x, z in zip(xs, heights):
        tip = np.array([x, 0.3, z])
        q = ml.ik_nearest(tip - R @ arm.marker_tip, R, q)
        out.append(q)
    return np.array(out)


@pytest.fixture(scope="module")
def scene_viewer():
    from meiosis_lab.model import load_model, model_path

    with Viewer(load_model(model_path("scene.xml"))) as v:
        yield v


def test_the_marker_inks_where_it_touches_the_paper(scene_viewer, shots):
    viewer = scene_viewer
    z0 = viewer.surface()
    assert z0 == pytest.approx(0.0002)  # the scene's sheet is 0.2 mm thick on the table
    heights = np.r_[np.full(10, z0), np.full(10, z0 + 0.03), np.full(10, z0)]
    q = marker_trajectory(viewer.model, heights)
    strokes = viewer.ink_from(q)
    assert len(strokes) == 2
    viewer.set_q(q[-1])
    if CHROMIUM is not None:
        img = screenshot(viewer.url, shots / "scene_ink.png")
        assert accent_pixels(img).sum() > 300
    viewer.delete("ink")


def test_the_marker_is_drawn_held_and_follows_the_gripper(scene_viewer):
    import mujoco

    from meiosis_lab.marker.ink import hold_marker

    viewer, mj = scene_viewer, scene_viewer.model.mj_model
    data = mujoco.MjData(mj)
    rng = np.random.default_rng(3)
    lo, hi = viewer.model.limits.T
    for _ in range(3):
        q = rng.uniform(lo, hi)
        data.qpos[viewer.model.qpos_ids] = q
        hold_marker(mj, data, viewer.model)  # the simulation's own grip: the reference
        T = viewer.body_transforms(q)["meiosis/bodies/marker"]
        assert T[:3, 3] == pytest.approx(data.body("marker").xpos, abs=1e-9)
        assert T[:3, :3] == pytest.approx(data.body("marker").xmat.reshape(3, 3), abs=1e-9)
    viewer.marker_held = False  # in its stand: where the model puts it
    T = viewer.body_transforms(viewer.model.home)["meiosis/bodies/marker"]
    assert T[:3, 3] == pytest.approx(mj.qpos0[mj.jnt_qposadr[mj.joint("marker").id] :][:3])
    viewer.marker_held = True
