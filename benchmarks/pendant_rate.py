"""The teach pendant's latency: slider change to view update, and a drag on the emulated bus.

1. With a headless browser showing the view, a joint slider is changed 200 times; each change
   is timed from setting the value until the pendant's callback returns, which is after the
   meshcat server has answered every pose update (it answers once it has forwarded the update
   to the browser's websocket). Goal: <= 50 ms at the 95th percentile. One update is one request
   to the server (``viz/batch.py``): ten requests, one per body, were the slow tail.
2. On the emulated servo bus (``RealArm`` through the real driver), a 20-sample slider drag,
   one value every 20 ms, while the kernel's thread keeps a 5 ms heartbeat: the longest any
   slider callback takes and the longest the heartbeat is late while the arm moves. Goal: the
   kernel is never blocked for more than 50 ms. Then the drag back, and, with no fixed window,
   how long after its last value the emulated arm's true joint (the emulator's own) is within 0.5° of it,
   in wall time and on the emulator's clock (a busy machine slows the emulator's simulation),
   beside what the speed limit alone allows (the drag is slower than the servo, so that is one
   tick), and beside the pendant's sag correction (``streamer.SETTLE`` after arriving).
Every line prints the load average (1 min) it was measured at: the machine is shared.
Run: ``MUJOCO_GL=egl python benchmarks/pendant_rate.py`` (needs chromium for part 1).
"""

import contextlib
import importlib
import os
import pathlib
import shutil
import sys
import time

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).parent))
from viewer_rate import browser, websockets

from meiosis_lab import hardware as hw
from meiosis_lab.viz import Viewer, teach
from meiosis_lab.viz.batch import batched
from meiosis_lab.viz.streamer import PERIOD, SETTLE

GOAL_MS = 50.0  # [ms] both goals
CHANGES = 200
REACHED = np.radians(0.5)  # [rad] the arm counts as at the drag's end this close (under 2 servo ticks)
PATIENCE = 30.0  # [s] the longest the arm is waited for


def load() -> str:
    return f"load {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores"


def slider_to_view(viewer) -> tuple[np.ndarray, np.ndarray]:
    """Milliseconds from a slider change to the view's update being sent, ``CHANGES`` times;
    and, interleaved with them in blocks of ten, the same with one request per meshcat command
    (the pendant before ``viz/batch.py``): the reference, under the same load."""
    pendant_module = importlib.import_module("meiosis_lab.viz.teach")
    panel = teach(viewer=viewer)
    times, reference = [], []
    try:
        for k in range(2 * CHANGES):
            one_by_one = (k // 10) % 2 == 1
            pendant_module.batched = unbatched if one_by_one else batched
            start = time.perf_counter()
            panel.joints[0].value = float(-60 + 120 * (k % 40) / 40)
            (reference if one_by_one else times).append((time.perf_counter() - start) * 1e3)
    finally:
        pendant_module.batched = batched
        panel.close()
    return np.array(times), np.array(reference)


@contextlib.contextmanager
def unbatched(viewer):
    yield


def idle_lateness(seconds: float = 3.0) -> float:
    """How late [ms] a 5 ms sleep comes back at most with no pendant at all: the machine's own."""
    late, end = 0.0, time.perf_counter() + seconds
    while time.perf_counter() < end:
        before = time.perf_counter()
        time.sleep(0.005)
        late = max(late, (time.perf_counter() - before - 0.005) * 1e3)
    return late


def drag(panel, values, heartbeat: float = 0.0):
    """Set ``panel``'s q1 slider to ``values`` [deg], one every 20 ms, keeping a 5 ms heartbeat
    for ``heartbeat`` [s] from the start (0: none, just the drag): (callback times [ms], the
    heartbeat's worst lateness [ms])."""
    late, callbacks = 0.0, []
    t_end = time.perf_counter() + heartbeat
    k, next_drag = 0, time.perf_counter()
    while k < len(values) or time.perf_counter() < t_end:
        if k < len(values) and time.perf_counter() >= next_drag:
            tic = time.perf_counter()
            panel.joints[0].value = values[k]
            callbacks.append((time.perf_counter() - tic) * 1e3)
            k, next_drag = k + 1, next_drag + 0.02
        before = time.perf_counter()
        time.sleep(0.005)
        if heartbeat:
            late = max(late, (time.perf_counter() - before - 0.005) * 1e3)
    return callbacks, late


def drag_on_the_bus(viewer):
    """(longest callback [ms], longest heartbeat lateness [ms], (wall, emulator) seconds from
    the drag's last value until the arm is there (None: not in ``PATIENCE``), the speed limit's
    seconds). Two 20-sample drags: out with the heartbeat (3 s), back without it, timed until
    the arm is at the end of the second."""
    with hw.EmulatedBus() as emu:
        arm = hw.RealArm(emu.port, retries=6)  # patient: a busy machine delays the emulator
        panel = teach(arm, viewer=viewer)
        start_q = panel.joints[0].value
        callbacks, late = drag(panel, [start_q + k for k in range(1, 21)], heartbeat=3.0)
        drag(panel, [start_q + 20 - k for k in range(1, 21)])
        last, last_emu = time.perf_counter(), emu.state()["time"]
        end, reached = np.radians(start_q), None
        while reached is None and time.perf_counter() < last + PATIENCE:
            state = emu.state()
            if abs(state["coords"][0] - end) < REACHED:
                reached = (time.perf_counter() - last, state["time"] - last_emu)
            time.sleep(0.005)
        speed = arm.path_bounds()[1][0]  # [rad/s] joint 1's limit
        allowed = max(PERIOD, np.radians(1.0) / speed)  # the last 1° step
        panel.close()
        arm.close()
    return max(callbacks), late, reached, allowed


def main():
    with Viewer() as viewer:
        proc, profile = browser(viewer.url)
        try:
            connected = False
            if proc is not None:
                deadline = time.monotonic() + 30
                while not websockets(viewer._server) and time.monotonic() < deadline:
                    time.sleep(0.1)
                connected = bool(websockets(viewer._server))
                time.sleep(1.0)
            times, reference = slider_to_view(viewer)
            slider_load = load()
            baseline = idle_lateness()
            worst_callback, worst_late, reached, allowed = drag_on_the_bus(viewer)
            drag_load = load()
        finally:
            if proc is not None:
                proc.terminate()
                proc.wait(timeout=10)
                shutil.rmtree(profile, ignore_errors=True)
    p50, p95 = np.percentile(times, [50, 95])
    r50, r95 = np.percentile(reference, [50, 95])
    print(
        f"pendant_rate: slider change to view update {p50:.1f} ms median, {p95:.1f} ms p95 "
        f"over {CHANGES} changes, browser {'connected' if connected else 'NOT connected'}; "
        f"p95 / goal {GOAL_MS:.0f} ms = {p95 / GOAL_MS:.2f} "
        f"({'met' if connected and p95 <= GOAL_MS else 'NOT met'}); interleaved with them, one "
        f"request per command: {r50:.1f} ms median, {r95:.1f} ms p95 (p95 ratio "
        f"{p95 / r95:.2f}); {slider_load}"
    )
    worst = max(worst_callback, worst_late)
    print(
        f"pendant_rate: 20-sample drag on the emulated bus: longest callback {worst_callback:.1f} "
        f"ms, kernel heartbeat at most {worst_late:.1f} ms late; worst / goal {GOAL_MS:.0f} ms "
        f"= {worst / GOAL_MS:.2f} ({'met' if worst <= GOAL_MS else 'NOT met'}); the same "
        f"heartbeat with no pendant at all: {baseline:.1f} ms late; {drag_load}"
    )
    there = (
        f"{reached[0]:.2f} s ({reached[1]:.2f} s on the emulator's clock)"
        if reached is not None
        else f"NOT within {PATIENCE:.0f} s"
    )
    print(
        f"pendant_rate: the arm within {np.degrees(REACHED):.1f}° of the drag's end {there} after "
        f"its last value (the speed limit allows {allowed:.2f} s; the sag correction comes "
        f"{SETTLE:.1f} s after arriving); {drag_load}"
    )


if __name__ == "__main__":
    os.environ.setdefault("MUJOCO_GL", "egl")
    main()
