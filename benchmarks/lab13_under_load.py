"""Lab 13 (the real arm, on the emulated bus) under load: how often it passes.

Runs ``pytest --nbval-lax notebooks/13_real_arm.ipynb`` N times with two CPU burners running
(plain ``while True`` loops, started here and stopped by their process IDs), then M times with
the notebook and the burners all pinned to one core (``taskset -c 0``), and prints the counts
and the load average (the machine's, burners and everyone else's) before and after each run.
Every process it starts (burners, pytest and the kernel and emulator under it) is stopped
before it returns, by an error or Ctrl-C too.

    python benchmarks/lab13_under_load.py [--runs 10] [--pinned 5]
"""

from __future__ import annotations

import argparse
import os
import pathlib
import shutil
import signal
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
NOTEBOOK = ROOT / "notebooks" / "13_real_arm.ipynb"
BURN = "while True: pass"


def burners(pin: bool, n: int = 2) -> list[subprocess.Popen]:
    prefix = ["taskset", "-c", "0"] if pin else []
    return [subprocess.Popen(prefix + [sys.executable, "-c", BURN]) for _ in range(n)]


def load() -> str:
    """The 1-minute load average, and the number of cores, for the log."""
    return f"load {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores"


def run_lab(pin: bool) -> tuple[bool, float, str]:
    """One nbval run of lab 13: (passed, seconds, last line of pytest's output)."""
    prefix = ["taskset", "-c", "0"] if pin else []
    env = dict(os.environ, MUJOCO_GL="egl")
    began = time.monotonic()
    command = [sys.executable, "-m", "pytest", "--nbval-lax", str(NOTEBOOK), "-p", "no:cacheprovider", "-q"]
    # its own session: on the way out, the kernel and the emulator under it go with it
    with subprocess.Popen(
        prefix + command, cwd=ROOT, env=env, stdout=subprocess.PIPE, text=True, start_new_session=True
    ) as child:
        try:
            out, _ = child.communicate()
        finally:
            _stop_group(child)
    lines = [x for x in out.splitlines() if x.strip()]
    if child.returncode:  # what failed, for the log: the failing cells and their assertions
        why = [x for x in lines if x.startswith(("FAILED", "E ")) or "Error" in x][:12]
        print("\n".join("      " + x[:300] for x in why), flush=True)
    return child.returncode == 0, time.monotonic() - began, lines[-1] if lines else ""


def _stop_group(child: subprocess.Popen) -> None:
    """Kill what is left of ``child``'s process group (its own session), by its ID."""
    try:
        os.killpg(child.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


def series(runs: int, pin: bool) -> int:
    passed = 0
    hogs = burners(pin)
    try:
        for k in range(runs):
            before = load()
            ok, took, last = run_lab(pin)
            passed += ok
            print(
                f"  run {k + 1}: {'pass' if ok else 'FAIL'} in {took:.0f} s ({last}); {before} "
                f"before, {load()} after",
                flush=True,
            )
    finally:
        for hog in hogs:
            hog.kill()
            hog.wait()
    return passed


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=10, help="runs with two burners")
    parser.add_argument("--pinned", type=int, default=5, help="runs pinned to core 0")
    args = parser.parse_args(argv)
    results = []
    if args.runs:
        print(f"lab 13, two CPU burners, {args.runs} runs:", flush=True)
        results.append(("two burners", series(args.runs, False), args.runs))
    if args.pinned:
        if shutil.which("taskset") is None:
            print("taskset is not installed: the pinned series is skipped")
        else:
            print(f"lab 13, pinned to core 0 with two burners, {args.pinned} runs:", flush=True)
            results.append(("one core, two burners", series(args.pinned, True), args.pinned))
    for name, passed, runs in results:
        print(f"{name}: {passed} of {runs} passed")
    return 0 if all(p == r for _, p, r in results) else 1


if __name__ == "__main__":
    sys.exit(main())
