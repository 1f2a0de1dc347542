"""Per-submission limits with Linux control groups: processes, memory (tmpfs included) and CPU.

``Group.create(name, pids, memory_bytes, cpus)`` makes one group per box, in cgroup v2 where
``/sys/fs/cgroup`` is the unified hierarchy with the ``memory`` and ``pids`` controllers, else in
the v1 hierarchies ``pids``, ``memory``, ``cpu`` and ``freezer`` (what many containers and older
distributions mount). It returns ``None`` where neither can be written (not root, no delegated
subtree): the grader then says so and falls back to per-process ``setrlimit`` limits.

A process joins with ``join()`` (in the child, before it execs the box), so everything the box
starts is counted; ``kill()`` stops the whole group at once (v2 ``cgroup.kill``; v1: freeze,
SIGKILL every member, thaw) and ``remove()`` deletes it.
"""

from __future__ import annotations

import os
import pathlib
import signal
import time

__all__ = ["Group", "ROOT", "available", "sweep"]

ROOT = pathlib.Path("/sys/fs/cgroup")
_V1 = ("pids", "memory", "cpu", "freezer")
_PERIOD = 100_000  # [us] CPU quota period


def _v2_ok() -> bool:
    controllers = ROOT / "cgroup.controllers"
    try:
        have = set(controllers.read_text().split())
    except OSError:
        return False
    return {"memory", "pids"} <= have and os.access(ROOT, os.W_OK)


def _v1_ok() -> bool:
    return all((ROOT / c / "cgroup.procs").exists() and os.access(ROOT / c, os.W_OK) for c in _V1)


def available() -> str:
    """``"v2"``, ``"v1"`` or ``""``: which hierarchy this process can make groups in."""
    return "v2" if _v2_ok() else "v1" if _v1_ok() else ""


def sweep(prefix: str = "meiosis-grading-") -> list:
    """Remove the groups ``<prefix><pid>-<n>`` of graders that are gone (killed before they could
    clean up), first killing what is still inside them (a box whose grader was killed can take a
    moment to die with it); the folders removed."""
    found: dict = {}
    for hierarchy in [ROOT, *(ROOT / c for c in _V1)]:
        try:
            folders = [f for f in hierarchy.iterdir() if f.name.startswith(prefix)]
        except OSError:
            continue
        for folder in folders:
            pid = folder.name[len(prefix) :].split("-")[0]
            if pid.isdigit() and not os.path.exists(f"/proc/{pid}"):
                key = hierarchy.name if hierarchy != ROOT else "all"
                found.setdefault(folder.name, {})[key] = folder
    removed = []
    for folders in found.values():
        group = Group("v2" if "all" in folders else "v1", folders)
        group.kill()
        group.remove()
        removed += [str(f) for f in folders.values() if not f.exists()]
    return removed


def _write(path: pathlib.Path, value) -> None:
    with open(path, "w") as stream:
        stream.write(f"{value}\n")


class Group:
    """One box's control group (in one v2 directory, or one directory per v1 controller)."""

    def __init__(self, version: str, folders: dict):
        self.version, self.folders = version, folders

    @classmethod
    def create(cls, name: str, pids: int, memory_bytes: int, cpus: float):
        """A new group with ``pids.max = pids``, memory ``memory_bytes`` [B] (swap none) and
        ``cpus`` cores of CPU time; ``None`` if this machine offers no writable hierarchy."""
        version = available()
        if not version:
            return None
        quota = f"{int(cpus * _PERIOD)} {_PERIOD}"
        if version == "v2":
            folder = ROOT / name
            folder.mkdir()
            _write(folder / "pids.max", pids)
            _write(folder / "memory.max", memory_bytes)
            if (folder / "memory.swap.max").exists():
                _write(folder / "memory.swap.max", 0)
            if (folder / "cpu.max").exists():
                _write(folder / "cpu.max", quota)
            return cls("v2", {"all": folder})
        folders = {c: ROOT / c / name for c in _V1}
        for folder in folders.values():
            folder.mkdir()
        _write(folders["pids"] / "pids.max", pids)
        _write(folders["memory"] / "memory.limit_in_bytes", memory_bytes)
        if (folders["memory"] / "memory.memsw.limit_in_bytes").exists():
            try:
                _write(folders["memory"] / "memory.memsw.limit_in_bytes", memory_bytes)
            except OSError:
                pass
        _write(folders["cpu"] / "cpu.cfs_period_us", _PERIOD)
        _write(folders["cpu"] / "cpu.cfs_quota_us", int(cpus * _PERIOD))
        return cls("v1", folders)

    def join(self) -> None:
        """Move the calling process into the group (call it in the child before exec)."""
        for folder in self.folders.values():
            _write(folder / "cgroup.procs", os.getpid())

    def members(self) -> list:
        """The pids in the group."""
        folder = self.folders.get("all") or self.folders.get("pids") or next(iter(self.folders.values()))
        try:
            return [int(p) for p in (folder / "cgroup.procs").read_text().split()]
        except OSError:
            return []

    def peak_memory(self) -> int:
        """The most memory the group used [B] (0 if unknown)."""
        folder = self.folders.get("all") or self.folders["memory"]
        for name in ("memory.peak", "memory.max_usage_in_bytes"):
            try:
                return int((folder / name).read_text())
            except (OSError, ValueError):
                continue
        return 0

    def kill(self, timeout: float = 10.0) -> bool:
        """Kill every process of the group as one; True when it is empty."""
        deadline = time.monotonic() + timeout
        while self.members() and time.monotonic() < deadline:
            if self.version == "v2" and (self.folders["all"] / "cgroup.kill").exists():
                _write(self.folders["all"] / "cgroup.kill", 1)
            else:
                freezer = self.folders.get("freezer")
                if freezer:
                    _write(freezer / "freezer.state", "FROZEN")
                for pid in self.members():
                    try:
                        os.kill(pid, signal.SIGKILL)
                    except OSError:
                        pass
                if freezer:
                    _write(freezer / "freezer.state", "THAWED")
            time.sleep(0.05)
        return not self.members()

    def remove(self) -> None:
        """Delete the group's folders (after ``kill``)."""
        for folder in self.folders.values():
            for _ in range(50):
                try:
                    folder.rmdir()
                    break
                except FileNotFoundError:
                    break
                except OSError:
                    time.sleep(0.05)
