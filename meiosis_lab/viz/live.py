"""The pendant's live arm: what the worker thread reports, torque, stop, teaching by hand.

A mixin of ``teach.Teach`` (it uses the pendant's state, lock and widgets): ``_on_arm`` runs in
the worker thread (``streamer.Streamer``) after each tick, draws the *measured* arm and the goal
as a ghost where they differ by more than ``GHOST_AT``, keeps a refusal on screen until the next
successful move, and, with the torque off, lets the goal follow the arm moved by hand (recorded
every ``1 / rate`` seconds while teaching by hand; a pose pushed past a joint limit is recorded
at the limit and the pendant says so). Replays run as one ``Arm.follow`` job.
"""

from __future__ import annotations

import itertools
import time
import weakref
from typing import Any

import numpy as np

from ..checks import as_flag
from ..kinematics import fk
from ..pose import pose_to_vector
from .batch import batched
from .pendant_state import PendantState
from .readout import readout_html
from .waypoints import Waypoints

__all__ = ["GHOST_AT", "LiveArm", "take_over", "warm_up"]

GHOST_AT = np.radians(0.5)  # [rad] measured this far from the goal: the goal shows as a ghost
READOUT_PERIOD = 0.1  # [s] the live read-out is refreshed at most this often
_MOVED = 1e-6  # [rad] a measured change smaller than this is not drawn again
_DRIVERS: weakref.WeakKeyDictionary[Any, Any] = weakref.WeakKeyDictionary()  # arm -> the pendant driving it


def take_over(arm, pendant) -> None:
    """Make ``pendant`` the one driving ``arm``: a pendant made before (a cell run again) stops."""
    try:
        previous = _DRIVERS.get(arm)
        _DRIVERS[arm] = pendant
    except TypeError:  # an arm that cannot be weakly referenced: nothing to remember
        return
    if previous is not None and previous is not pendant:
        previous.close()


def warm_up(arm) -> None:
    """Build what ``arm``'s first streamed goal would otherwise build, before the worker starts:
    ``RealArm`` checks every goal with ``check_holdable``, whose generated dynamics take 0.35 s
    to make on first use (load 14, 2 cores) and several seconds on a busier machine; made in the
    first tick of a drag, they held the whole drag back that long."""
    from ..dynamics import dynamics_for

    model = getattr(arm, "arm_model", None)
    if model is not None:
        dynamics_for(model)


class LiveArm(PendantState):
    """The live-arm half of the pendant (see the module docstring)."""

    def stop(self) -> None:
        """Stop: the live arm holds where it is now and the goal becomes that pose."""
        if self.streamer is not None:
            self.streamer.stop()
            self.sync()

    def set_torque(self, on: bool) -> None:
        """Switch the live arm's torque on (holding where it is) or off (limp, moved by hand)."""
        on = as_flag("on", on)
        if self.arm is None or not hasattr(self.arm, "torque_off"):
            self._say("this arm has no torque switch (the simulated arm always holds its goal).", error=True)
            with self._quiet():
                self.torque.value = True
            return
        self._worker.call(self._torque_job, bool(on))

    def record_by_hand(self, on: bool = True) -> None:
        """Teach by hand: torque off and record the measured pose every ``1 / rate`` s into a
        fresh timed list; ``on=False`` stops, switches the torque back on and keeps the list."""
        on = as_flag("on", on)
        if on:
            if self.arm is None or not hasattr(self.arm, "torque_off"):
                self._say("teaching by hand needs an arm with a torque switch (RealArm).", error=True)
                return
            self.waypoints = Waypoints()
            self._render_waypoints()
            self._recording = [time.monotonic(), -np.inf, 0, 0.0]
            self.set_torque(False)
        else:
            recording, self._recording = self._recording, None
            self.set_torque(True)
            self._render_waypoints()
            if recording is not None and recording[2]:
                past = np.degrees(recording[3])
                self._say(
                    f"{recording[2]} recorded poses were up to {past:.2f}° past a joint "
                    "limit (the hand pushed the arm beyond it): they are recorded at the "
                    "limit, so the replay stays inside it."
                )

    def _on_arm(self, measured, commanded, error) -> None:
        """After a worker tick: draw the measured arm and the ghost (only the worker draws a
        live pendant's view), then update the state and widgets under the lock."""
        if self.streamer is None:
            return  # the worker's first ticks, before the pendant holds it
        goal, limits = self.goal, self.model.limits.T
        with batched(self.viewer):  # one request to the meshcat server per look
            if np.max(np.abs(measured - self._drawn)) > _MOVED:
                self._drawn = measured
                self.viewer.set_q(np.clip(measured, *limits))
            far = bool(np.max(np.abs(goal - measured)) > GHOST_AT)
            if far or far != self._ghost_shown:
                self.viewer.set_ghost(goal if far else None)
                self._ghost_shown = far
        with self._lock:
            self.measured = measured
            if self._recording is not None:
                self._record(measured)
            if not self.streamer.torque or (error is not None and error is not self._arm_error):
                self.goal = np.clip(measured if not self.streamer.torque else commanded, *limits)
                self.vector = pose_to_vector(*fk(self.goal, model=self.model))
                self._render()
            if error is not None and error is not self._arm_error:
                self._arm_error = error
                self._say(f"the arm refused: {type(error).__name__}: {error}", error=True)
                self._arm_message = self.message
                return
            if error is None and self._arm_error is not None:  # the arm answers again
                self._arm_error = None
                if self.message == getattr(self, "_arm_message", None):
                    self._say("")
        if time.monotonic() - self._last_readout > READOUT_PERIOD:
            self._last_readout = time.monotonic()
            self.readout.value = readout_html(self)  # computed outside the lock

    def _record(self, measured) -> None:
        """Record ``measured`` [rad] (6,) if ``1 / rate`` s have passed since the last pose; a
        pose a hand pushed past a joint limit is recorded at the limit, and counted."""
        recording = self._recording
        if recording is None:
            return
        start, last = recording[:2]
        now = time.monotonic()
        if now - last >= 1.0 / self.rate - 1e-3:
            inside = np.clip(measured, *self.model.limits.T)
            past = float(np.abs(inside - measured).max())
            if past > 0:
                recording[2] += 1
                recording[3] = max(recording[3], past)
            recording[1] = now
            self.waypoints.add(inside, self.width, t=round(now - start, 3))

    def _torque_job(self, on: bool) -> None:
        if on:
            self.arm.torque_on()
        else:
            self.arm.torque_off()
        self._worker.torque = on
        with self._quiet():
            self.torque.value = on
            self.torque.description = "torque on" if on else "torque off"

    def _replay_job(self, t, q, grips) -> None:
        """Follow the path on the arm, gripper changes between the segments; a ``SimArm``
        runs in real time meanwhile, and shows its measured pose in the view. The path's end
        becomes the goal."""
        observers = getattr(self.arm, "observers", None)
        realtime = getattr(self.arm, "realtime", None)
        show = _Every(1 / 30, lambda data: self._on_arm(np.asarray(self.arm.q), self.arm.q, None))
        if observers is not None:
            observers.append(show)
            self.arm.realtime = True
        try:
            cuts = (
                [0]
                + [
                    k
                    for k in range(1, len(q))
                    if self.waypoints[grips[k]].gripper != self.waypoints[grips[k - 1]].gripper
                ]
                + [len(q)]
            )
            for a, b in itertools.pairwise(cuts):
                if a:
                    self.arm.grip(self.waypoints[grips[a]].gripper)
                self.arm.follow(t[a:b] - t[a], q[a:b])
        finally:
            if observers is not None:
                observers.remove(show)
                self.arm.realtime = realtime
        with self._lock:
            self.goal = np.array(q[-1], dtype=float)
            self.vector = pose_to_vector(*fk(self.goal, model=self.model))
            self._render()
        return self.goal.copy()


class _Every:
    """A SimArm observer that calls ``action(data)`` at most every ``period`` [s] of wall time."""

    def __init__(self, period: float, action):
        self.period, self.action, self.last = period, action, 0.0

    def __call__(self, data) -> None:
        if time.monotonic() - self.last >= self.period:
            self.last = time.monotonic()
            self.action(data)
