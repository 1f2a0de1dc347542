"""The teach pendant's latency: slider change to view update, and a drag on the emulated bus.

1. With a headless browser showing the view, a joint slider is changed 200 times; each change
   is timed from setting the value until the pendant's callback returns, which is after the
   meshcat server has answered every pose update (it answers once it has forwarded the update
   to the browser's websocket). Goal: <= 50 ms at the 95th percentile.
2. On the emulated servo bus (``RealArm`` through the real driver), a 20-sample slider drag,
   one value every 20 ms, while the kernel's thread keeps a 5 ms heartbeat: the longest any
   slider callback takes and the longest the heartbeat is late while the arm moves. Goal: the
   kernel is never blocked for more than 50 ms.
Run: ``MUJOCO_GL=egl python benchmarks/pendant_rate.py`` (needs chromium for part 1).
"""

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

GOAL_MS = 50.0  # [ms] both goals
CHANGES = 200


def slider_to_view(viewer) -> np.ndarray:
    """Milliseconds from a slider change to the view's update being sent, ``CHANGES`` times."""
    panel = teach(viewer=viewer)
    times = []
    for k in range(CHANGES):
        start = time.perf_counter()
        panel.joints[0].value = float(-60 + 120 * (k % 40) / 40)
        times.append((time.perf_counter() - start) * 1e3)
    panel.close()
    return np.array(times)


def idle_lateness(seconds: float = 3.0) -> float:
    """How late [ms] a 5 ms sleep comes back at most with no pendant at all: the machine's own."""
    late, end = 0.0, time.perf_counter() + seconds
    while time.perf_counter() < end:
        before = time.perf_counter()
        time.sleep(0.005)
        late = max(late, (time.perf_counter() - before - 0.005) * 1e3)
    return late


def drag_on_the_bus(viewer):
    """(longest callback [ms], longest heartbeat lateness [ms]) of a 20-sample drag."""
    with hw.EmulatedBus() as emu:
        arm = hw.RealArm(emu.port)
        panel = teach(arm, viewer=viewer)
        late, callbacks = [0.0], []
        start_q = panel.joints[0].value
        t_end = time.perf_counter() + 3.0
        k, next_drag = 0, time.perf_counter()
        while time.perf_counter() < t_end:  # the kernel: drag values and a 5 ms heartbeat
            now = time.perf_counter()
            if k < 20 and now >= next_drag:
                tic = time.perf_counter()
                panel.joints[0].value = start_q + k + 1
                callbacks.append((time.perf_counter() - tic) * 1e3)
                k, next_drag = k + 1, next_drag + 0.02
            before = time.perf_counter()
            time.sleep(0.005)
            late[0] = max(late[0], (time.perf_counter() - before - 0.005) * 1e3)
        moved = abs(np.degrees(panel.streamer.measured[0]) - (start_q + 20)) < 1.5
        panel.close()
        arm.close()
    return max(callbacks), late[0], moved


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
            times = slider_to_view(viewer)
            baseline = idle_lateness()
            worst_callback, worst_late, moved = drag_on_the_bus(viewer)
        finally:
            if proc is not None:
                proc.terminate()
                proc.wait(timeout=10)
                shutil.rmtree(profile, ignore_errors=True)
    p50, p95 = np.percentile(times, [50, 95])
    print(
        f"pendant_rate: slider change to view update {p50:.1f} ms median, {p95:.1f} ms p95 "
        f"over {CHANGES} changes, browser {'connected' if connected else 'NOT connected'}; "
        f"p95 / goal {GOAL_MS:.0f} ms = {p95 / GOAL_MS:.2f} "
        f"({'met' if connected and p95 <= GOAL_MS else 'NOT met'})"
    )
    worst = max(worst_callback, worst_late)
    print(
        f"pendant_rate: 20-sample drag on the emulated bus: longest callback {worst_callback:.1f} "
        f"ms, kernel heartbeat at most {worst_late:.1f} ms late; worst / goal {GOAL_MS:.0f} ms "
        f"= {worst / GOAL_MS:.2f} ({'met' if worst <= GOAL_MS else 'NOT met'}); the arm "
        f"{'reached' if moved else 'did NOT reach'} the drag's end; the same heartbeat with no "
        f"pendant at all: {baseline:.1f} ms late"
    )


if __name__ == "__main__":
    os.environ.setdefault("MUJOCO_GL", "egl")
    main()
