"""How the emulated bus asks the system to run it first, so its replies keep their timing when
the machine is busy.

A real AX-12A answers within its return delay whatever the laptop is doing; the emulator is one
process among many, and under load its replies wait for a CPU (with two CPU burners on two cores,
11 of 6,230 reads went unanswered at the ordinary priority). ``raise_priority`` asks, best first:

- ``"realtime"``: the round-robin real-time class (``SCHED_RR``, priority ``RT_PRIORITY``). A
  waking emulator then takes a CPU from any ordinary program at once. It needs root or
  CAP_SYS_NICE; the emulator sleeps between packets and physics steps, using a few percent of a
  core, and ``RealtimeGuard`` drops it back to ``"nice"`` should it ever use more than
  ``GUARD_SHARE`` of a core (a runaway real-time process would starve the machine);
- ``"nice"``: nice ``NICE`` (root or CAP_SYS_NICE too): a larger share of the CPU, a shorter wait;
- ``"none"``: what an ordinary user gets; the emulator shares the CPU as any program does.

The policy chosen is what ``Emulator.command({"cmd": "state"})`` reports as ``priority``.
"""

from __future__ import annotations

import os
import time

__all__ = [
    "raise_priority",
    "current_priority",
    "restore_priority",
    "RealtimeGuard",
    "POLICIES",
    "RT_PRIORITY",
    "NICE",
    "GUARD_SHARE",
]

POLICIES = ("auto", "realtime", "nice", "none")  # what the ``priority`` config key accepts
RT_PRIORITY = 10  # SCHED_RR priority, 1..99 (low: the kernel's own threads stay above it)
NICE = -10  # nice value asked for when real time is refused or not wanted
GUARD_SHARE = 0.8  # [fraction of a core] a real-time emulator above this drops to "nice" (it
# uses about 0.1 idle and 0.4 answering reads back to back: only a runaway loop gets here)
GUARD_PERIOD = 2.0  # [s] over which ``RealtimeGuard`` measures the share


def raise_priority(policy: str = "auto") -> str:
    """Ask for ``policy`` (``"auto"``: the best the system allows); returns what was granted.

    Never raises for want of permission: a policy refused falls back to the next one down.

    Args:
        policy: one of ``POLICIES``.

    Raises:
        ValueError: an unknown policy.
    """
    if policy not in POLICIES:
        raise ValueError(f"priority {policy!r} is not one of {', '.join(POLICIES)}.")
    if policy in ("auto", "realtime") and _realtime():
        return "realtime"
    if policy in ("auto", "realtime", "nice") and _nice():
        return "nice"
    return "none"


def current_priority() -> tuple:
    """This process's scheduling (policy, its priority, nice), for ``restore_priority``."""
    policy = os.sched_getscheduler(0) if hasattr(os, "sched_getscheduler") else None
    param = os.sched_getparam(0).sched_priority if policy is not None else 0
    try:
        nice = os.getpriority(os.PRIO_PROCESS, 0)
    except (OSError, AttributeError):
        nice = None
    return policy, param, nice


def restore_priority(saved: tuple) -> None:
    """Put back the scheduling ``current_priority`` returned (as far as it is allowed)."""
    policy, param, nice = saved
    if policy is not None:
        try:
            os.sched_setscheduler(0, policy, os.sched_param(param))
        except (PermissionError, OSError):
            pass
    if nice is not None:
        try:
            os.setpriority(os.PRIO_PROCESS, 0, nice)
        except (PermissionError, OSError):
            pass


def _realtime() -> bool:
    if not hasattr(os, "sched_setscheduler"):  # macOS, Windows
        return False
    try:
        os.sched_setscheduler(0, os.SCHED_RR, os.sched_param(RT_PRIORITY))
    except (PermissionError, OSError):
        return False
    return True


def _nice() -> bool:
    try:
        os.setpriority(os.PRIO_PROCESS, 0, NICE)
    except (PermissionError, OSError, AttributeError):
        return False
    return os.getpriority(os.PRIO_PROCESS, 0) == NICE


def _ordinary() -> None:
    """Back to the ordinary scheduler at nice ``NICE`` (or as near as allowed)."""
    try:
        os.sched_setscheduler(0, os.SCHED_OTHER, os.sched_param(0))
    except (PermissionError, OSError):
        pass
    _nice()


class RealtimeGuard:
    """Drops a real-time emulator to ``"nice"`` if it uses more than ``share`` of a core over
    ``period`` [s] (CPU time by ``time.process_time``). Call ``check()`` from the serving loop;
    ``demote`` (default: the ordinary scheduler at nice ``NICE``) is what tripping does.

    Attributes:
        policy: the policy in force (``"realtime"`` until the guard trips).
    """

    def __init__(self, policy: str, share: float = GUARD_SHARE, period: float = GUARD_PERIOD, demote=None):
        self.policy, self.share, self.period = policy, share, period
        self._demote = demote if demote is not None else _ordinary
        self._wall, self._cpu = time.monotonic(), time.process_time()

    def check(self) -> str:
        """Measure the share once ``period`` has passed; returns the policy in force."""
        if self.policy != "realtime":
            return self.policy
        wall = time.monotonic()
        if wall - self._wall >= self.period:
            cpu = time.process_time()
            if (cpu - self._cpu) / (wall - self._wall) > self.share:
                self._demote()
                self.policy = f"nice (real time dropped: the emulator used over {self.share:.0%} of a core)"
            self._wall, self._cpu = wall, cpu
        return self.policy
