"""Streaming goals to a live arm from a worker thread: the kernel never waits (issue 14, item 2).

The pendant's callbacks only leave the newest goal in one slot (``goal``: latest wins) and
return at once. A worker thread owns the arm and, every ``period`` [s] (the servo bus's rate,
20 ms), does one tick:

1. runs a queued job (``call``: torque on or off, a replay through ``Arm.follow``);
2. moves its commanded point ``c`` one step toward the goal ``g``, no joint faster than the
   arm's speed limit ``v`` [rad/s] (``arm.path_bounds()``): ``c += clip(g - c, -v dt, v dt)``,
   and sends it with the arm's own non-blocking command (``RealArm.move_joints(c, wait=False)``,
   ``SimArm.advance(c, dt)``, else a plain ``move_joints``);
3. reads the measured joints ``arm.q`` and leaves ``(measured, commanded, error)`` for
   ``on_state``.

``on_state`` (the pendant's view and widgets) runs in a second thread, on the newest state
(latest wins): drawing waits on the meshcat server and the browser (a round trip each, 0.2 s
and more on a busy machine), and the arm's loop must not wait on the view. No refusal is lost
between two looks: one cleared before the view thread looked is handed over first.

A goal reached and left alone for ``SETTLE`` seconds gets one blocking ``move_joints`` on an
arm that streams without waiting (``RealArm``): its arrival corrects the servos' compliance sag,
which streamed goals do not (an AX-12A has no integral action). It runs in the worker, so the
kernel still does not wait; a newer goal waits for it (at most about a second).

A refusal (a joint limit, a servo fault) stops the move and is kept in ``error`` until the
next command succeeds. With the torque off the arm is moved by hand: nothing is sent and the
commanded point follows the measured one, so torque back on holds the arm where it is.
"""

from __future__ import annotations

import inspect
import queue
import threading
import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from ..arm import Arm

__all__ = ["PERIOD", "Streamer"]

PERIOD = 0.02  # [s] one tick: the rate RealArm streams goals at
SETTLE = 0.3  # [s] a goal left alone this long gets one blocking move, which corrects sag
VIEW_PERIOD = 1 / 30  # [s] the view is drawn at most this often: the worker keeps the GIL

OnState = Callable[[np.ndarray, np.ndarray, "Exception | None"], Any]  # (measured, commanded, error)


class Streamer:
    """The worker thread that drives ``arm``; see the module docstring.

    Args:
        arm: an ``Arm`` (``SimArm``, ``RealArm``, or any other).
        on_state: ``callable(measured [rad] (6,), commanded [rad] (6,), error or None)``, run in
            the worker after every tick.
        period: the tick [s].
        speed: joint speed limits [rad/s] (6,) (default: ``arm.path_bounds()[1]``).
    """

    error: Exception | None  # the refusal shown (None when all is well)
    _goal: np.ndarray | None  # [rad] (6,) the newest goal not reached yet
    _grip: float | None  # [mm] the newest gripper goal not sent yet
    _reached: float | None  # [s] (time.monotonic) when a goal was reached, for the settle move
    _jobs: queue.Queue[tuple[Callable[..., Any], tuple[Any, ...]]]  # job, its arguments
    _state: tuple[np.ndarray, np.ndarray, Exception | None] | None  # the newest for the view
    _unseen: Exception | None  # a refusal cleared before the view thread looked

    def __init__(
        self,
        arm: Arm,
        on_state: OnState | None = None,
        period: float = PERIOD,
        speed: ArrayLike | None = None,
    ):
        self.arm, self.on_state, self.period = arm, on_state, float(period)
        self.speed = np.asarray(arm.path_bounds()[1] if speed is None else speed, dtype=float)
        self.measured = np.asarray(arm.q, dtype=float)
        self.commanded = self.measured.copy()
        self.error, self.torque, self.ticks, self._read_failed = None, True, 0, False
        self._goal, self._grip, self._halt, self._reached = None, None, False, None
        self._lock, self._jobs = threading.Lock(), queue.Queue()
        self._closed, self._idle = threading.Event(), threading.Event()
        self._state, self._unseen, self._fresh = None, None, threading.Event()
        self._reported = self._shown = 0  # states left for the view thread, and shown by it
        self._non_blocking = "wait" in inspect.signature(arm.move_joints).parameters
        self._thread = threading.Thread(target=self._run, name="meiosis-pendant", daemon=True)
        self._view = threading.Thread(target=self._show, name="meiosis-pendant-view", daemon=True)
        self._thread.start()
        self._view.start()

    # -- what the kernel calls (each returns at once) ---------------------------------------
    def goal(self, q: ArrayLike) -> None:
        """Make ``q`` [rad] (6,) the goal; a newer goal replaces one not reached yet."""
        with self._lock:
            self._goal, self._halt = np.array(q, dtype=float), False
            self._idle.clear()

    def grip(self, width_mm: float) -> None:
        """Open or close the gripper to ``width_mm`` [mm] at the next tick (latest wins)."""
        with self._lock:
            self._grip = float(width_mm)
            self._idle.clear()

    def stop(self) -> None:
        """Drop the goal and hold the arm where it is measured now."""
        with self._lock:
            self._goal, self._halt, self._reached = None, True, None

    def call(self, job: Callable[..., Any], *args: Any) -> None:
        """Run ``job(*args)`` in the worker at the next tick (e.g. ``arm.follow``, a torque
        switch); a job that returns joint angles [rad] (6,) leaves the commanded point there,
        else at the measured pose."""
        with self._lock:
            self._jobs.put((job, args))
            self._idle.clear()

    @property
    def moving(self) -> bool:
        """True while a goal is not reached or a job is queued or running."""
        return not self._idle.is_set()

    def wait(self, timeout: float = 30.0, tolerance: float | None = None) -> bool:
        """Block until the goal is sent and the jobs are done, (given ``tolerance`` [rad]) until
        every measured joint is within it of the commanded point, and until the view thread has
        shown the state of that moment; False on ``timeout`` [s].
        For scripts and tests: the pendant itself never waits."""
        deadline = time.monotonic() + timeout

        def busy():
            far = tolerance is not None and np.max(np.abs(self.measured - self.commanded)) > tolerance
            return self.moving or far

        while busy() and time.monotonic() < deadline:
            time.sleep(self.period)
        if busy():
            return False
        reported = self._reported  # and the view has shown the state of that moment
        while self._shown < reported and time.monotonic() < deadline:
            time.sleep(self.period)
        return self._shown >= reported

    def close(self) -> None:
        """Stop the worker (the arm is left as it is; ``arm.close()`` is the owner's call)."""
        self._closed.set()
        for thread in (self._thread, self._view):  # the worker first: the view shows its last
            if thread is not threading.current_thread():
                self._fresh.set()
                thread.join(timeout=5)

    # -- the worker -------------------------------------------------------------------------
    def _run(self) -> None:
        next_tick = time.monotonic()
        while not self._closed.is_set():
            self._tick()
            next_tick += self.period
            delay = next_tick - time.monotonic()
            if delay > 0:
                self._closed.wait(delay)
            else:
                next_tick = time.monotonic()  # late (a job ran): start counting again

    def _tick(self) -> None:
        busy = self._run_job()
        with self._lock:
            goal, width, halt = self._goal, self._grip, self._halt
            self._grip, self._halt = None, False
        if halt:
            self.commanded, goal = self.measured.copy(), self.measured.copy()
        if width is not None:
            self._attempt(lambda: self._send_grip(width))
        if not self.torque:
            self.commanded = self.measured.copy()
        elif goal is not None:
            step = self.speed * self.period
            target = self.commanded + np.clip(goal - self.commanded, -step, step)
            if self._attempt(lambda: self._send(target)):
                self.commanded = target
                if np.array_equal(target, goal):
                    self._clear_goal(goal)
                    self._reached = time.monotonic() if self._non_blocking else None
            else:
                self._clear_goal(goal)
        elif self._reached is not None and time.monotonic() - self._reached > SETTLE:
            self._reached = None
            target = self.commanded
            self._attempt(lambda: self.arm.move_joints(target))
        elif hasattr(self.arm, "advance"):
            self._attempt(lambda: self.arm.advance(self.commanded, self.period), report=False)
        self._measure()
        with self._lock:
            idle = (
                self._goal is None
                and self._grip is None
                and self._jobs.empty()
                and not busy
                and self._reached is None
            )
            self._idle.set() if idle else self._idle.clear()
        self.ticks += 1

    def _run_job(self) -> bool:
        try:
            job, args = self._jobs.get_nowait()
        except queue.Empty:
            return False
        self._idle.clear()
        result = []
        if self._attempt(lambda: result.append(job(*args))):
            self.measured = np.asarray(self.arm.q, dtype=float)
            last = result[0]  # a job may say where it left the arm's goal [rad] (6,)
            self.commanded = self.measured.copy() if last is None else np.array(last, dtype=float)
        return True

    def _clear_goal(self, goal) -> None:
        with self._lock:
            if self._goal is goal:
                self._goal = None

    def _send(self, q: np.ndarray) -> None:
        if hasattr(self.arm, "advance"):
            self.arm.advance(q, self.period)
        elif self._non_blocking:
            move: Callable[..., None] = self.arm.move_joints  # RealArm's, which takes ``wait``
            move(q, wait=False)
        else:
            self.arm.move_joints(q)

    def _send_grip(self, width_mm: float) -> None:
        grip: Callable[..., None] = self.arm.grip
        if "wait" in inspect.signature(grip).parameters:  # RealArm's
            grip(width_mm, wait=False)
        else:
            grip(width_mm)

    def _attempt(self, action, report: bool = True) -> bool:
        try:
            action()
        except Exception as exc:  # shown in the pendant, never raised in the worker
            self.error = exc
            self._report()
            return False
        if report:
            self.error = None
        return True

    def _measure(self) -> None:
        """Read the arm; a failed read is shown until a read succeeds (a refused move stays
        until the next command succeeds)."""
        try:
            self.measured = np.asarray(self.arm.q, dtype=float)
        except Exception as exc:
            self.error, self._read_failed = exc, True
        else:
            if self._read_failed:
                self.error, self._read_failed = None, False
        self._report()

    def _report(self) -> None:
        """Leave the newest state for the view thread (it never waits for the view)."""
        with self._lock:
            self._state = (self.measured.copy(), self.commanded.copy(), self.error)
            self._unseen = self.error if self.error is not None else self._unseen
            self._reported += 1
        self._fresh.set()

    def _show(self) -> None:
        """The view thread: ``on_state`` on the newest state, each time there is a new one."""
        while True:
            if not self._fresh.wait(0.1):
                if self._closed.is_set() and not self._thread.is_alive():
                    return  # closed, and the worker's last state shown
                continue
            self._fresh.clear()
            started = time.monotonic()
            with self._lock:
                state, unseen, self._unseen = self._state, self._unseen, None
                number = self._reported
            if self.on_state is not None and state is not None:
                measured, commanded, error = state
                try:
                    if unseen is not None and unseen is not error:  # refused, then cleared
                        self.on_state(measured, commanded, unseen)
                    self.on_state(measured, commanded, error)
                except Exception:  # a broken display must not stop the view's thread
                    pass
            self._shown = number
            self._closed.wait(max(0.0, VIEW_PERIOD - (time.monotonic() - started)))
