"""The pendant's list of waypoints: add, delete, reorder, save, load, replay (issue 14, item 3).

A mixin of ``teach.Teach``. The list is a ``waypoints.Waypoints``; the file is its JSON. A
replay is one timed path, checked as a whole (``arm.check_path``: limits and speed) before
anything moves, then run by the live arm's worker through ``Arm.follow`` (``live.LiveArm``), or
played as the viewer's animation when the pendant has no arm.
"""

from __future__ import annotations

import numpy as np

from ..arm import check_path
from ..checks import as_number
from ..errors import MeiosisError
from .waypoints import Waypoints

__all__ = ["WaypointList"]


class WaypointList:
    """The waypoint half of the pendant (see the module docstring)."""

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

    def save(self, path) -> None:
        """Save the waypoints as JSON (``waypoints`` module docstring)."""
        self._say(f"saved {len(self.waypoints)} waypoints to {self.waypoints.save(path)}")

    def load(self, path) -> None:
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
            speed = self.model.ax12a["no_load_speed"] / self.model.reductions
        try:
            t, q, grips = self.waypoints.timed_path(speed, fraction)
            check_path(t, q, limits, speed)
        except MeiosisError as exc:
            self._say(f"cannot replay: {exc}", error=True)
            return False
        if arm is None:
            self.viewer.animate(q, t, widths=np.array([self.waypoints[g].gripper for g in grips]) * 1e-3)
        else:
            self.streamer.call(self._replay_job, t, q, grips)
        self._say("")
        return True

    def _render_waypoints(self, selected=None) -> None:
        with self._quiet():
            labels = self.waypoints.labels()
            self.waypoints_list.options = labels
            if labels:
                self.waypoints_list.index = min(len(labels) - 1, selected or len(labels) - 1)
