"""Full-arm pose updates per second sent to meshcat, with a headless browser connected.

One update is MuJoCo's kinematics at a new ``q`` plus one ``set_transform`` per moving body
(six links, the gripper and two fingers) and the tool frame, sent to the kit's meshcat server
as one request (``viz/batch.py``). The reference, measured in the same run and interleaved
with it, is the same update sent one request a command (batching switched off). Goal: >= 60
updates/s on the course machine.
Run: ``MUJOCO_GL=egl python benchmarks/viewer_rate.py`` (needs chromium for the browser).
"""

import contextlib
import os
import shutil
import subprocess
import tempfile
import time

import numpy as np
import psutil

from meiosis_lab.viz import Viewer
from meiosis_lab.viz import viewer as viewer_module

GOAL = 60.0  # [updates / s]
SECONDS = 3.0  # [s] measured per case
ROUNDS = 3  # interleaved rounds of batched and one-request-a-command updates


def browser(url):
    """A headless chromium showing ``url``, or None without chromium."""
    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    if exe is None:
        return None, None
    profile = tempfile.mkdtemp(prefix="meiosis-bench-")
    args = [
        exe,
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
        "--window-size=800,600",
        url,
    ]
    return subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL), profile


def websockets(server):
    """Established connections to the server's web port (the browser's page and socket)."""
    return [
        c
        for c in psutil.Process(server.pid).net_connections(kind="inet")
        if c.status == psutil.CONN_ESTABLISHED and c.laddr.port == server.port
    ]


def rate(viewer, seconds=SECONDS, batched=True):
    """Pose updates per second along a sweep of joint 1 and the wrist (``batched``: as the kit
    sends them; else one request a command, the reference)."""
    if not batched:
        kit = viewer_module.batched
        viewer_module.batched = lambda viewer: contextlib.nullcontext()
        try:
            return rate(viewer, seconds)
        finally:
            viewer_module.batched = kit
    lo, hi = viewer.model.limits.T
    n, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        s = 0.5 + 0.4 * np.sin(n / 50)
        q = viewer.model.home.copy()
        q[[0, 3, 5]] = lo[[0, 3, 5]] + s * (hi - lo)[[0, 3, 5]]
        viewer.set_q(q)
        n += 1
    return n / (time.perf_counter() - start)


def main():
    with Viewer() as viewer:
        alone = rate(viewer)
        proc, profile = browser(viewer.url)
        if proc is None:
            print(f"viewer_rate: {alone:.0f} updates/s with no browser (chromium not found)")
            return
        try:
            deadline = time.monotonic() + 30
            while not websockets(viewer._server) and time.monotonic() < deadline:
                time.sleep(0.1)
            connected = bool(websockets(viewer._server))
            time.sleep(1.0)  # let the page load the scene
            runs = [(rate(viewer), rate(viewer, batched=False)) for _ in range(ROUNDS)]
        finally:
            proc.terminate()
            proc.wait(timeout=10)
            shutil.rmtree(profile, ignore_errors=True)
    bodies = len(viewer._moving)
    watched, reference = (float(np.median(r)) for r in zip(*runs))
    print(
        f"viewer_rate: {watched:.0f} full-arm updates/s ({bodies} bodies each, one request an "
        f"update) with a headless browser {'connected' if connected else 'NOT connected'}, "
        f"{alone:.0f}/s with none; one request a command in the same run: {reference:.0f}/s "
        f"(ratio {watched / reference:.2f}, rounds {[f'{a:.0f}/{b:.0f}' for a, b in runs]}); "
        f"goal >= {GOAL:.0f}/s: {'met' if connected and watched >= GOAL else 'NOT met'}"
    )


if __name__ == "__main__":
    os.environ.setdefault("MUJOCO_GL", "egl")
    main()
