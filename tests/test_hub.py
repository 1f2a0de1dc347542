"""A real JupyterHub for a class: configurable-http-proxy, a dummy login, one local server per student.

Two students log in through headless Chromium and run lab 00 through the hub: each one's meshcat
view renders through the hub's proxy (jupyter-server-proxy under /user/<name>/proxy/<port>/), a
move in one student's kernel changes only that student's view, and stopping a student's server
leaves none of their processes (server, kernel, viewer) behind. The course reaches each home the
way the z2jh config does it: copied by a start hook, never over the student's edits.
"""

import json
import os
import pathlib
import re
import secrets
import shutil
import signal
import subprocess
import sys
import time
import urllib.request

import numpy as np
import pytest

pytest.importorskip("jupyterhub")
pytest.importorskip("jupyter_server_proxy")
playwright_api = pytest.importorskip("playwright.sync_api")
psutil = pytest.importorskip("psutil")

from tests.test_course_copy import _free_port  # noqa: E402
from tests.test_viz_viewer import CHROMIUM, accent_pixels  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "benchmarks"))
from classroom_sizing import pss_mb  # noqa: E402  (PSS [MiB], the sizing benchmark's measure)

ROOT = pathlib.Path(__file__).resolve().parents[1]
CHP = shutil.which("configurable-http-proxy")
STUDENTS = ("alice", "bob")
BROWSER_ARGS = ["--no-sandbox", "--disable-gpu", "--use-gl=swiftshader", "--enable-unsafe-swiftshader"]
LAB_00 = "meiosis-lab/notebooks/00_welcome.ipynb"
SHOTS = ROOT / "out" / "hub"

pytestmark = [
    pytest.mark.skipif(
        CHP is None,
        reason="configurable-http-proxy is not installed "
        "(npm install -g configurable-http-proxy; .ci/run does)",
    ),
    pytest.mark.skipif(CHROMIUM is None, reason="chromium is not installed"),
]

CONFIG = """
import pathlib, sys
from meiosis_lab.course import copy_course

c = get_config()  # noqa: F821
c.JupyterHub.ip = "127.0.0.1"
c.JupyterHub.port = {port}
c.JupyterHub.hub_ip = "127.0.0.1"
c.JupyterHub.hub_port = {hub_port}
c.ConfigurableHTTPProxy.api_url = "http://127.0.0.1:{proxy_api_port}"
c.ConfigurableHTTPProxy.command = [{chp!r}]
c.JupyterHub.db_url = "sqlite:///{folder}/hub.sqlite"
c.JupyterHub.cookie_secret_file = "{folder}/cookie_secret"
c.JupyterHub.pid_file = "{folder}/hub.pid"
c.JupyterHub.authenticator_class = "dummy"
c.DummyAuthenticator.password = {password!r}
c.Authenticator.allow_all = True
c.JupyterHub.spawner_class = "simple"
c.SimpleLocalProcessSpawner.home_dir_template = "{folder}/home/{{username}}"
c.Spawner.ip = "127.0.0.1"
c.Spawner.cmd = [{singleuser!r}]
c.Spawner.args = {args!r}
c.Spawner.default_url = "/lab/tree/{lab_00}"
c.Spawner.environment = {{"MUJOCO_GL": "egl"}}
c.Spawner.start_timeout = 180
c.Spawner.http_timeout = 180
c.JupyterHub.services = [{{"name": "teacher", "api_token": {token!r}}}]
c.JupyterHub.load_roles = [{{"name": "teacher", "scopes": ["admin:users", "admin:servers"],
                             "services": ["teacher"]}}]


def course_into_home(spawner):
    # what the z2jh config's postStart hook does: meiosis-lab lab --copy-only --folder ~/meiosis-lab
    home = pathlib.Path(spawner.home_dir_template.format(username=spawner.user.name))
    home.mkdir(parents=True, exist_ok=True)
    copy_course(home / "meiosis-lab")


c.Spawner.pre_spawn_hook = course_into_home
"""


def _hub_api(base, token, path, method="GET"):
    request = urllib.request.Request(
        f"{base}/hub/api/{path}", method=method, headers={"Authorization": f"token {token}"}
    )
    with urllib.request.urlopen(request, timeout=30) as reply:
        body = reply.read()
        return reply.status, (json.loads(body) if body else None)


def processes_of(student):
    """Every process whose environment says it serves ``student`` (server, kernel, viewer)."""
    found = []
    for proc in psutil.process_iter(["pid", "cmdline"]):
        try:
            if proc.environ().get("JUPYTERHUB_USER") == student:
                found.append(proc)
        except (psutil.NoSuchProcess, psutil.AccessDenied, psutil.ZombieProcess):
            continue
    return found


@pytest.fixture(scope="module")
def hub(tmp_path_factory):
    folder = tmp_path_factory.mktemp("hub")
    port, token, password = _free_port(), secrets.token_hex(16), secrets.token_hex(8)
    args = ["--FileContentsManager.pre_save_hook=meiosis_lab.course.forget_live_views"]
    if os.geteuid() == 0:
        args.append("--allow-root")  # CI runs as root
    config = CONFIG.format(
        port=port,
        hub_port=_free_port(),
        proxy_api_port=_free_port(),
        chp=CHP,
        folder=folder,
        password=password,
        token=token,
        args=args,
        lab_00=LAB_00,
        singleuser=str(pathlib.Path(sys.executable).with_name("jupyterhub-singleuser")),
    )
    (folder / "jupyterhub_config.py").write_text(config)
    log = open(folder / "hub.log", "w")
    proc = subprocess.Popen(
        [sys.executable, "-m", "jupyterhub", "-f", str(folder / "jupyterhub_config.py")],
        cwd=folder,
        stdout=log,
        stderr=subprocess.STDOUT,
        start_new_session=True,
        env={**os.environ, "MUJOCO_GL": "egl"},
    )
    base = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 90
        while True:
            try:
                _hub_api(base, token, "")
                break
            except OSError:
                if time.monotonic() > deadline or proc.poll() is not None:
                    pytest.fail(f"the hub did not start: {(folder / 'hub.log').read_text()[-2000:]}")
                time.sleep(0.5)
        yield {"base": base, "token": token, "password": password, "folder": folder}
    finally:
        os.killpg(proc.pid, signal.SIGTERM)  # the hub stops the servers it spawned (cleanup_servers)
        try:
            proc.wait(timeout=60)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
        log.close()
        for student in STUDENTS:
            for leftover in processes_of(student):
                leftover.kill()


def log_in(browser, hub, student):
    """Log ``student`` in (the hub starts their server); the page, not waited on."""
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    page = context.new_page()
    page.set_default_timeout(600_000)
    page.goto(f"{hub['base']}/hub/login")
    page.fill("#username_input", student)
    page.fill("#password_input", hub["password"])
    page.click("#login_submit")
    return page


def land_on_lab_00(page, student):
    """Wait until ``student``'s page shows lab 00 (the hub's default URL) with its kernel idle."""
    page.wait_for_url(f"**/user/{student}/lab/tree/{LAB_00}", timeout=900_000)
    page.wait_for_selector(".jp-Notebook .jp-Cell")
    page.wait_for_selector(".jp-Notebook-ExecutionIndicator[data-status='idle']", state="attached")


def log_in_and_run_lab_00(browser, hub, students):
    """Log every student in, land on lab 00, run all its cells; their pages. The hub spawns the
    servers and the kernels run the lab side by side: each step is started for every student
    before any is waited on."""
    pages = {s: log_in(browser, hub, s) for s in students}
    for s in students:
        land_on_lab_00(pages[s], s)
    for s in students:
        run_all(pages[s])
    for s in students:
        wait_idle(pages[s])
    return pages


def run_all(page, tries=5):
    """Run > Run All Cells, with the notebook focused; again until a cell starts (a busy page can
    swallow the first click)."""
    started = (
        "() => [...document.querySelectorAll('.jp-CodeCell .jp-InputArea-prompt')]"
        ".some(p => /\\[(\\*|\\d+)\\]/.test(p.textContent))"
    )
    for _ in range(tries):
        page.locator(".jp-Notebook .jp-Cell").first.click()
        page.locator(".lm-MenuBar-itemLabel", has_text="Run").first.click()
        page.locator(".lm-Menu-itemLabel", has_text="Run All Cells").first.click()
        try:
            page.wait_for_function(started, timeout=60_000, polling=500)
            return
        except playwright_api.TimeoutError:
            page.keyboard.press("Escape")
    page.screenshot(path=str(SHOTS / "run_all.png"))
    raise AssertionError(f"Run All Cells started no cell in {tries} tries")


def wait_idle(page, seconds=900):
    """Wait until every code cell has run (a number in its prompt); fail at once on a traceback."""
    deadline = time.monotonic() + seconds
    while True:
        prompts = page.eval_on_selector_all(
            ".jp-CodeCell .jp-InputArea-prompt", "els => els.map(e => e.textContent.trim())"
        )
        errors = page.locator(
            ".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr']", has_text="Traceback"
        )
        if errors.count():
            raise AssertionError(f"a cell failed: {errors.first.inner_text()[:1500]}")
        if prompts and all(re.fullmatch(r"\[\d+\]:", p) for p in prompts):
            return
        if time.monotonic() > deadline:
            page.screenshot(path=str(SHOTS / "busy_page.png"))
            raise AssertionError(f"cells still waiting after {seconds} s: prompts {prompts}")
        time.sleep(1)


def viewer_frame(page, student, seconds=300):
    """The live viewer's iframe element: its page must come through this student's hub proxy."""
    deadline = time.monotonic() + seconds
    while True:
        frames = [f for f in page.frames if f"/user/{student}/proxy/" in f.url]
        if frames:
            element = frames[0].frame_element()
            element.scroll_into_view_if_needed()
            return element
        if time.monotonic() > deadline:
            page.screenshot(path=str(SHOTS / f"{student}_page.png"))
            raise AssertionError(
                f"no viewer through /user/{student}/proxy/: frames {[f.url for f in page.frames]}"
            )
        time.sleep(1)


def shot(frame, path, seconds=60):
    """A screenshot of the viewer's iframe once the arm is drawn in it (the page may still paint)."""
    from PIL import Image

    deadline = time.monotonic() + seconds
    while True:
        frame.screenshot(path=str(path))
        img = np.asarray(Image.open(path).convert("RGB"), dtype=float)
        if accent_pixels(img).sum() > 100 or time.monotonic() > deadline:
            return img
        time.sleep(1)


def run_in_new_cell(page, code):
    """Type ``code`` into a new cell at the end of the notebook and run it."""
    page.locator(".jp-Notebook .jp-Cell").last.click()
    page.keyboard.press("Escape")
    page.keyboard.press("b")
    page.keyboard.press("Enter")
    page.keyboard.type(code)
    page.keyboard.press("Control+Enter")  # run in place (Shift+Enter would add an empty cell)
    wait_idle(page)


@pytest.mark.timeout(3600)
def test_two_students_two_arms_views_through_the_proxy_and_nothing_left_running(hub):
    SHOTS.mkdir(parents=True, exist_ok=True)
    sizes = {}
    with playwright_api.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=BROWSER_ARGS)
        try:
            pages = log_in_and_run_lab_00(browser, hub, STUDENTS)
            frames = {s: viewer_frame(pages[s], s) for s in STUDENTS}
            time.sleep(2)  # the last websocket frames reach the three.js scene
            before = {s: shot(frames[s], SHOTS / f"{s}_before.png") for s in STUDENTS}
            for s in STUDENTS:
                assert accent_pixels(before[s]).sum() > 100, f"{s}'s arm is not drawn through the proxy"
                assert (hub["folder"] / "home" / s / LAB_00).is_file()
                sizes[s] = round(pss_mb(processes_of(s)))
            run_in_new_cell(pages["alice"], "viewer.set_q(np.radians([-40, 60, -100, 0, -50, 0]))")
            time.sleep(2)
            after = {s: shot(frames[s], SHOTS / f"{s}_after.png") for s in STUDENTS}
            for s in STUDENTS:
                assert accent_pixels(after[s]).sum() > 100, f"{s}'s arm is gone from the view"
            # pixels of the arm that appeared or disappeared
            moved = {s: int((accent_pixels(after[s]) ^ accent_pixels(before[s])).sum()) for s in STUDENTS}
            assert moved["alice"] > 50, moved  # alice's view follows alice's kernel
            assert moved["bob"] < 10, moved  # bob's does not
        finally:
            browser.close()

    viewers = {s: [p for p in processes_of(s) if "_bridge.py" in " ".join(p.cmdline())] for s in STUDENTS}
    assert all(viewers.values()), viewers  # each student has a viewer process of their own
    status, _ = _hub_api(hub["base"], hub["token"], "users/alice/server", method="DELETE")
    assert status in (202, 204)
    deadline = time.monotonic() + 60
    while processes_of("alice") and time.monotonic() < deadline:
        time.sleep(0.5)
    assert processes_of("alice") == [], "alice's server, kernel or viewer is still running"
    assert all(p.is_running() for p in viewers["bob"]), "stopping alice stopped bob's viewer"
    print(f"memory per student with lab 00 run [MiB, PSS]: {sizes}")
