"""Sizing a class: memory and CPU per student while lab 00, lab 11 (writing) and lab 13 (emulated bus) run.

A student on a hub is one Jupyter server, one kernel per open lab, and what the kernel starts (the
meshcat viewer, the servo-bus emulator). This script measures each part on this machine:

- the single-user server: a ``jupyter lab`` process, its proportional set size (PSS) once ready;
- each lab: run top to bottom in a fresh kernel (nbclient) while the kernel's process tree is
  sampled every 0.2 s: peak and final PSS, and CPU seconds used over the run (user + system);
- idle: the CPU a kernel with a live viewer uses in 10 s of doing nothing.

PSS splits shared pages (libraries loaded by several processes) between them, so the figures add up
across students. Prints a table (docs/jupyterhub.md holds the one measured here) and writes
out/bench/classroom_sizing.json. Run: ``make bench`` or ``.venv/bin/python benchmarks/classroom_sizing.py``.
"""

from __future__ import annotations

import json
import os
import pathlib
import platform
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request

import nbformat
import psutil
from nbclient import NotebookClient

ROOT = pathlib.Path(__file__).resolve().parents[1]
LABS = ("00_welcome", "11_writing", "13_real_arm")
OUT = ROOT / "out" / "bench" / "classroom_sizing.json"


def tree(pid: int) -> list[psutil.Process]:
    try:
        parent = psutil.Process(pid)
        return [parent, *parent.children(recursive=True)]
    except psutil.NoSuchProcess:
        return []


def pss_mb(procs) -> float:
    total = 0
    for proc in procs:
        try:
            total += proc.memory_full_info().pss
        except (psutil.NoSuchProcess, psutil.AccessDenied):
            pass
    return total / 2**20


def cpu_s(procs, seen: dict) -> float:
    """CPU seconds (user + system) of ``procs``, remembering processes that have exited."""
    for proc in procs:
        try:
            times = proc.cpu_times()
            seen[proc.pid] = times.user + times.system + times.children_user + times.children_system
        except (psutil.NoSuchProcess, psutil.AccessDenied):
            pass
    return sum(seen.values())


class Sampler(threading.Thread):
    """Samples the process tree under ``pid`` until stopped: peak PSS and CPU seconds."""

    def __init__(self, pid: int, period: float = 0.2):
        super().__init__(daemon=True)
        self.pid, self.period, self.peak, self.seen = pid, period, 0.0, {}
        self._stop_event = threading.Event()

    def run(self) -> None:
        while not self._stop_event.is_set():
            procs = tree(self.pid)
            self.peak = max(self.peak, pss_mb(procs))
            cpu_s(procs, self.seen)
            self._stop_event.wait(self.period)

    def stop(self) -> float:
        self._stop_event.set()
        self.join()
        return sum(self.seen.values())


def run_lab(stem: str, folder: pathlib.Path) -> dict:
    """Run one lab in a fresh kernel; its memory and CPU."""
    path = folder / f"{stem}.ipynb"
    nb = nbformat.read(path, as_version=4)
    client = NotebookClient(
        nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(folder)}}
    )
    with client.setup_kernel(env={**os.environ, "MUJOCO_GL": "egl"}, cwd=str(folder)):
        pid = client.km.provisioner.process.pid
        sampler = Sampler(pid)
        sampler.start()
        start = time.monotonic()
        for index, cell in enumerate(nb.cells):
            client.execute_cell(cell, index)
        wall = time.monotonic() - start
        used = sampler.stop()
        final = pss_mb(tree(pid))
        before_idle = cpu_s(tree(pid), {})
        time.sleep(10)
        idle = (cpu_s(tree(pid), {}) - before_idle) / 10
    return {
        "lab": stem,
        "wall_s": round(wall, 1),
        "cpu_s": round(used, 1),
        "peak_mb": round(sampler.peak),
        "final_mb": round(final),
        "idle_cpu_share": round(idle, 3),
    }


def server_mb(folder: pathlib.Path) -> float:
    """PSS [MiB] of an idle ``jupyter lab`` server, once it answers."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    args = [
        sys.executable,
        "-m",
        "jupyter",
        "lab",
        "--no-browser",
        "--ServerApp.ip=127.0.0.1",
        f"--ServerApp.port={port}",
        "--IdentityProvider.token=",
        f"--ServerApp.root_dir={folder}",
    ]
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        args.append("--allow-root")
    proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            try:
                urllib.request.urlopen(f"http://127.0.0.1:{port}/lab", timeout=5).read()
                break
            except OSError:
                time.sleep(0.5)
        time.sleep(2)
        return pss_mb(tree(proc.pid))
    finally:
        proc.terminate()
        proc.wait(timeout=30)


def main() -> int:
    from meiosis_lab.course import copy_course

    with tempfile.TemporaryDirectory() as tmp:
        copy_course(tmp)
        notebooks = pathlib.Path(tmp) / "notebooks"
        result = {
            "machine": f"{platform.machine()}, {psutil.cpu_count()} cores, "
            f"{psutil.virtual_memory().total / 2**30:.0f} GiB, Python {platform.python_version()}",
            "server_mb": round(server_mb(pathlib.Path(tmp))),
            "labs": [run_lab(stem, notebooks) for stem in LABS],
        }
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps(result, indent=1))
    print(f"machine: {result['machine']}")
    print(f"single-user server (jupyter lab, idle): {result['server_mb']} MiB PSS")
    print("| lab | run [s] | CPU [s] | peak memory [MiB] | after the run [MiB] | idle CPU [cores] |")
    print("| --- | --- | --- | --- | --- | --- |")
    for lab in result["labs"]:
        print(
            f"| {lab['lab']} | {lab['wall_s']} | {lab['cpu_s']} | {lab['peak_mb']} | {lab['final_mb']} "
            f"| {lab['idle_cpu_share']} |"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
