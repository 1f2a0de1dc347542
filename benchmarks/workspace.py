"""Dexterous-workspace analysis time (issue 7): the quarter cross-section, >= 1,000 orientations.

Run: ``.venv/bin/python benchmarks/workspace.py``. Prints the wall time of ``cross_section`` at
the resolution lab 09 uses (5 mm) and at the goal's 2 mm with 1,000 orientations a point
(goal: <= 10 s), the IK poses it solved, the rate, and what an exhaustive grid would have cost
at the same rate.
"""

from __future__ import annotations

import os
import time

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np

from meiosis_lab import ik_batch, workspace

GOAL = 10.0  # [s] issue 7: 2 mm, >= 1,000 orientations a point


def ik_rate(n: int = 200_000) -> float:
    """Poses per second of ik_batch alone, in chunks of the size the analysis uses."""
    R = workspace.orientations(1000)
    p = np.broadcast_to([0.0, 0.3, 0.5], (32, 1000, 3))
    R = np.broadcast_to(R, (32, 1000, 3, 3))
    ik_batch(p, R)
    t0 = time.perf_counter()
    for _ in range(n // 32_000):
        ik_batch(p, R)
    return (n // 32_000) * 32_000 / (time.perf_counter() - t0)


def main() -> None:
    workspace.cross_section(0.02, 100, progress=False)  # warm the caches
    rate = ik_rate()
    print(f"ik_batch alone: {rate / 1e6:.2f} M poses/s")
    for label, res, tol in (
        ("lab 09 (5 mm), wrist tolerance", 0.005, True),
        ("lab 09 (5 mm), strict", 0.005, False),
        ("goal (2 mm), wrist tolerance", 0.002, True),
        ("goal (2 mm), strict", 0.002, False),
    ):
        s = workspace.cross_section(res, 1000, wrist_tolerance=tol, progress=False)
        shell = workspace.shell_of(s)
        grid = s.dexterous.size * (s.n_orientations + 2)
        print(
            f"{label:32s} {s.seconds:6.2f} s  {s.poses / 1e6:5.2f} M poses "
            f"({s.poses / s.seconds / 1e6:.2f} M/s; exhaustive grid {grid / 1e6:.0f} M poses "
            f"~ {grid / rate:.0f} s)  shell {shell.inner * 1e3:.1f}-{shell.outer * 1e3:.1f} mm, "
            f"{shell.thickness * 1e3:.1f} mm"
            + (f"  goal <= {GOAL:.0f} s: {'met' if s.seconds <= GOAL else 'MISSED'}" if res == 0.002 else "")
        )


if __name__ == "__main__":
    main()
