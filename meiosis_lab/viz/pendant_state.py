"""What the teach pendant's parts share, declared once: its state, its widgets, its moves.

``teach.Teach`` is put together from mixins, each in its own module (``live.LiveArm``: the live
arm; ``widget_events.WidgetEvents``: what the widgets send; ``recording.WaypointList``: the
waypoint list). Each uses state and moves that ``Teach`` owns; ``PendantState`` declares them
here, with their units, so that every mixin is type-checked against the same names. It holds
no behaviour but ``_worker``: ``Teach`` sets every attribute in ``__init__`` and defines every
method.
"""

from __future__ import annotations

import threading
from contextlib import AbstractContextManager
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import MeiosisError

if TYPE_CHECKING:
    from ..model import ArmModel
    from .echo import Shown
    from .streamer import Streamer
    from .viewer import Viewer
    from .waypoints import Waypoints

__all__ = ["PendantState"]


class PendantState:
    """The pendant's state and widgets (``Teach``'s attributes), and the moves its parts call."""

    # the state (one source of truth, ``teach`` module docstring)
    model: ArmModel
    arm: Any  # the live Arm, or None
    emulated_bus: Any  # the EmulatedBus the app started for ``arm`` (kept alive with the pendant)
    viewer: Viewer
    streamer: Streamer | None  # the worker driving ``arm`` (None without one)
    rate: float  # [1/s] poses recorded when taught by hand
    goal: np.ndarray  # [rad] (6,)
    measured: np.ndarray  # [rad] (6,) the live arm's measured joints (the goal without one)
    width: float  # [mm] the gripper goal
    vector: np.ndarray  # [mm, deg] (6,) the pose vector shown
    message: str  # the refusal or warning shown ("" when all is well)
    waypoints: Waypoints
    _lock: threading.RLock
    _busy: bool  # rendering the state: the widgets' handlers do nothing
    _drawing: bool  # the pendant is posing the viewer itself
    _arm_error: BaseException | None  # the live arm's refusal on screen
    _arm_message: str
    _recording: list[Any] | None  # teaching by hand: [start [s], last [s], past count, past [rad]]
    _last_readout: float  # [s] monotonic time of the last live read-out
    _drawn: np.ndarray  # [rad] (6,) the measured pose last drawn
    _ghost_shown: bool | None
    # the widgets (``panel.build``)
    ui: Any
    widget: Any
    joints: list[Any]
    gripper: Any
    pose: list[Any]
    preset: Any
    jog_mode: Any
    jog_step: Any
    jog_minus: list[Any]
    jog_plus: list[Any]
    jog_labels: list[Any]
    keys: Any
    torque: Any
    readout: Any
    status: Any
    heartbeat: Any
    waypoints_list: Any
    _shown_joints: list[Shown]
    _shown_pose: list[Shown]
    _shown_width: Shown

    @property
    def _worker(self) -> Streamer:
        """The worker driving the live arm; only the live arm's code paths ask for it."""
        if self.streamer is None:
            raise MeiosisError("this pendant drives no arm: teach(arm=ml.SimArm()) makes one that does.")
        return self.streamer

    if TYPE_CHECKING:  # defined by ``Teach`` and its mixins

        def _command(self, q: np.ndarray, vector: np.ndarray | None = None) -> bool: ...
        def _render(self) -> None: ...
        def _render_waypoints(self, selected: int | None = None) -> None: ...
        def _say(self, text: str, error: bool = False) -> None: ...
        def _quiet(self) -> AbstractContextManager[None]: ...
        def move_to(self, pose_vector: Any) -> bool: ...
        def point(self, direction: str, jaw: float = 0.0) -> bool: ...
        def jog(self, axis: Any, step: float, frame: str = "joints") -> bool: ...
        def grip(self, width_mm: float) -> bool: ...
        def home(self) -> bool: ...
        def sync(self) -> None: ...
        def close(self) -> None: ...
        def stop(self) -> None: ...
        def set_torque(self, on: bool) -> None: ...
        def record_by_hand(self, on: bool = True) -> None: ...
        def add_waypoint(self) -> None: ...
        def delete_waypoint(self, index: int) -> None: ...
        def move_waypoint(self, index: int, to: int) -> None: ...
        def save(self, path: Any) -> None: ...
        def load(self, path: Any) -> None: ...
        def replay(self, fraction: float = 0.5) -> bool: ...
