"""The pendant's list of waypoints: add, delete, reorder, save, load, replay (issue 14, item 3).

A mixin of ``teach.Teach``. The list is a ``waypoints.Waypoints``; the file is its JSON. A
replay is one timed path, checked as a whole (``arm.check_path``: limits and speed) before
anything moves, then run by the live arm's worker through ``Arm.follow`` (``live.LiveArm``), or
played as the viewer's animation when the pendant has no arm.
"""

from __future__ import annotations

import contextlib
import os
from typing import TYPE_CHECKING, Any

import numpy as np

from ..arm import check_path
from ..checks import as_number
from ..errors import MeiosisError
from .waypoints import Waypoints

if TYPE_CHECKING:
    from ..arm import Arm
    from ..model import ArmModel
    from .streamer import Streamer
    from .viewer import Viewer

__all__ = ["WaypointList"]


class WaypointList:
    """The waypoint half of the pendant (see the module docstring); ``Teach`` supplies the state
    it uses, declared here."""

    waypoints: Waypoints  # the list
    goal: np.ndarray  # [rad] (6,) the pendant's joint goal
    width: float  # [mm] its gripper goal
    arm: Arm | None  # the live arm, or None
    model: ArmModel  # the arm's model
    viewer: Viewer  # the 3-D view
    streamer: Streamer | None  # the worker driving ``arm`` (None without one)
    waypoints_list: Any  # the list's ``ipywidgets.Select``

    if TYPE_CHECKING:

        def _say(self, text: str, error: bool = False) -> None:
            """Show ``text`` in the status line (``Teach._say``)."""

        def _quiet(self) -> contextlib.AbstractContextManager[None]:
            """Widget changes made inside are not commands (``Teach._quiet``)."""

        def _replay_job(self, t: np.ndarray, q: np.ndarray, grips: np.ndarray) -> None:
            """Follow the path on the arm in the worker (``live.LiveArm._replay_job``)."""

    def add_waypoint(self) -> None:
        """Add the present goal and gripper width to the end of the list."""
        self.waypoints.add(self.goal, self.width)
        self._render_waypoints()

    def delete_waypoint(self, index: int) -> None:
        self.waypoints.delete(index)
        self._render_waypoints()

    def move_waypoint(self, index: int, to: int) -> None:
        self.waypoints.move(index, to)
        self._render_waypoints(selected=to)

    def save(self, path: str | os.PathLike) -> None:
        """Save the waypoints as JSON (``waypoints`` module docstring)."""
        self._say(f"saved {len(self.waypoints)} waypoints to {self.waypoints.save(path)}")

    def load(self, path: str | os.PathLike) -> None:
        """Replace the waypoints by those of a JSON file."""
        self.waypoints = Waypoints.load(path)
        self._render_waypoints()
        self._say(f"loaded {len(self.waypoints)} waypoints from {path}")

    def replay(self, fraction: float = 0.5) -> bool:
        """Replay the waypoints as one timed path, checked as a whole before anything moves
        (``Arm.follow``; without an arm, the viewer's animation). Returns False if refused."""
        fraction = as_number("fraction", fraction, "a share of the speed limit", 0.0, 1.0, True)
        arm = self.arm
        limits, speed = arm.path_bounds() if arm is not None else (self.model.limits, None)
        if speed is None:
            speed = self.model.joint_speed_limit
        try:
            t, q, grips = self.waypoints.timed_path(speed, fraction)
            check_path(t, q, limits, speed)
        except MeiosisError as exc:
            self._say(f"cannot replay: {exc}", error=True)
            return False
        if self.streamer is None:  # no arm
            self.viewer.animate(q, t, widths_mm=np.array([self.waypoints[g].gripper for g in grips]))
        else:
            self.streamer.call(self._replay_job, t, q, grips)
        self._say("")
        return True

    def _render_waypoints(self, selected: int | None = None) -> None:
        with self._quiet():
            labels = self.waypoints.labels()
            self.waypoints_list.options = labels
            if labels:
                self.waypoints_list.index = min(len(labels) - 1, selected or len(labels) - 1)
