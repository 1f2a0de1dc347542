"""``teach(arm=None)``: the teach pendant, one state shown by sliders, boxes and the 3-D view.

**One source of truth.** The pendant's state is its goal ``goal`` [rad] (6,), gripper width
[mm], pose vector (as typed, or ``fk(goal)``), and message. Every change (a slider, a typed pose
vector, a preset, a jog, a replay, a call from code, a pose set on the viewer) goes through one
rule, ``_command``, and every widget is then *rendered from the state*. A value that comes back
from the browser within half a widget's step of what was rendered (the browser rounds a slider
to 0.1°) is the pendant's own echo and changes nothing: no extra motion, no lost message.

**Orientation** (issue 18): the read-out says where the gripper points in words
(``orientation_words``), a preset menu points it by name (``pointing``), and the view draws the
tool frame: the approach axis (tool y) as a yellow arrow, the jaws' axis labelled.

**A live arm** (``teach(arm=SimArm())`` or ``RealArm(port)``): goals stream from a worker thread
(``streamer.Streamer``, latest goal wins), so no callback waits for the arm; the view shows the
*measured* arm and the goal as a ghost where they differ; torque, stop, home; a refusal stays
shown until the next successful move. Waypoints (``waypoints.Waypoints``) are added, deleted,
reordered, saved and loaded as JSON and replayed as one checked path through ``Arm.follow``;
with the torque off the arm is taught by hand, its pose recorded every ``1 / rate`` seconds.
"""

from __future__ import annotations

import contextlib
import html
import threading

import numpy as np

from ..checks import as_array, as_choice, as_instance, as_integer, as_number, as_text
from ..errors import MeiosisError
from ..kinematics import fk, ik_nearest
from ..model import default_model
from ..orientation import pointing
from ..pose import pose_to_vector, vector_to_pose
from . import jog, panel
from .batch import batched
from .echo import Shown
from .live import LiveArm, take_over, warm_up
from .readout import readout_html
from .recording import WaypointList
from .streamer import Streamer
from .waypoints import Waypoints
from .widget_events import WidgetEvents

__all__ = ["Teach", "teach"]

_SHOWN = (
    "joints",
    "gripper",
    "pose",
    "preset",
    "jog_mode",
    "jog_step",
    "jog_minus",
    "jog_plus",
    "jog_labels",
    "keys",
    "torque",
    "readout",
    "status",
    "heartbeat",
)  # widgets as attributes


class Teach(LiveArm, WaypointList, WidgetEvents):
    """The teach pendant: widgets bound to a ``Viewer`` and, optionally, a live ``Arm``.

    Attributes:
        goal: the pendant's joint goal [rad] (6,); ``q`` is the same.
        width: the gripper goal [mm]; vector: the pose vector shown [mm, deg] (6,).
        message: the refusal or warning shown ("" when all is well).
        waypoints: the ``Waypoints`` list; viewer: the ``Viewer``; arm: the ``Arm`` or None;
        streamer: the worker driving ``arm`` (None without one); widget: the whole panel.
        joints, gripper, pose, preset, readout, status...: the widgets (``panel.build``).
    """

    def __init__(self, arm=None, viewer=None, model=None, rate: float = 10.0):
        from ..arm import Arm
        from ..model import ArmModel
        from .viewer import Viewer

        as_instance("arm", arm, Arm, "an Arm (ml.SimArm(), ml.RealArm(port)), or None", True)
        as_instance("viewer", viewer, Viewer, "a Viewer (ml.viz.Viewer()), or None", True)
        as_instance("model", model, ArmModel, "an ArmModel (ml.load_model(...)), or None", True)
        rate = as_number("rate", rate, "a recording rate [1/s]", 0.0, 1000.0, above=True)
        if model is None:
            model = viewer.model if viewer is not None else default_model()
        self.model, self.arm, self.rate = model, arm, float(rate)
        self.viewer = viewer if viewer is not None else Viewer(self.model)
        self._lock, self._busy, self._drawing = threading.RLock(), False, False
        self.message, self._arm_error, self._recording, self._last_readout = "", None, None, 0.0
        self.waypoints = Waypoints()
        q0 = np.asarray(arm.q if arm is not None else self.viewer.q, dtype=float)
        lo, hi = self.model.limits.T
        self.goal = np.clip(q0, lo, hi)
        self.width, self.measured = self.viewer.width * 1e3, q0.copy()
        self.vector = pose_to_vector(*fk(self.goal, model=self.model))
        self.ui = panel.build(
            self.model,
            np.degrees(self.goal),
            self.width,
            self.viewer.iframe(height=420),
            arm is not None,
            self.viewer.url,
        )
        for name in _SHOWN:
            setattr(self, name, getattr(self.ui, name))
        self.widget = self.ui.widget
        self._shown_joints = [Shown(panel.JOINT_STEP / 2, s.value) for s in self.joints]
        self._shown_pose = [Shown(0.5 * 10.0**-panel.POSE_DECIMALS, 0.0, window=0.0) for _ in self.pose]
        self._shown_width = Shown(panel.GRIP_STEP / 2, self.gripper.value)
        self._wire()
        self.viewer.listeners.append(self._on_viewer)
        self.streamer, self._drawn, self._ghost_shown = None, np.full(6, np.inf), None
        with self._lock:
            self._draw(self.goal)
            if arm is not None:  # send the ghost's geoms now, not in the first slider change
                self.viewer.set_ghost(self.goal)
                self.viewer.set_ghost(None)
            self._render()
        if arm is not None:  # from here on only the worker draws this pendant's view
            take_over(arm, self)
            warm_up(arm)
            self.streamer = Streamer(arm, self._on_arm)
        outside = [
            f"q{k + 1} reads {np.degrees(v):.1f}°, outside [{np.degrees(a):.1f}, {np.degrees(b):.1f}]°"
            for k, (v, a, b) in enumerate(zip(q0, lo, hi))
            if not a - 1e-8 <= v <= b + 1e-8
        ]
        if outside:
            self._say(
                "; ".join(outside) + ": its slider starts at the limit, and the arm goes "
                "there when you next move it.",
                error=True,
            )

    q = property(lambda self: self.goal.copy(), doc="The pendant's joint goal [rad] (6,).")

    # -- moves (from widgets and from code alike) ---------------------------------------------
    def move_joints(self, q) -> bool:
        """Make ``q`` [rad] (6,) the goal; returns False (and says why) if it is refused."""
        return self._command(as_array("q", q, (6,), "joint angles [rad]"))

    def move_to(self, pose_vector) -> bool:
        """Go to the pose vector ``[x, y, z, roll, pitch, yaw]`` [mm, deg] (the IK solution
        nearest the goal, as ``Arm.move_to``); the boxes keep it exactly as given."""
        vector = as_array(
            "pose_vector", pose_vector, (6,), "a pose vector [x, y, z (mm), roll, pitch, yaw (deg)]"
        ).copy()
        try:
            q = ik_nearest(*vector_to_pose(vector), self.goal, model=self.model)
        except (MeiosisError, ValueError) as exc:
            with self._lock:
                for shown, v in zip(self._shown_pose, vector):
                    shown.show(v)  # the boxes keep what was typed
            self._say(f"cannot go to {np.round(vector, 2).tolist()}: {exc}", error=True)
            return False
        return self._command(q, vector)

    def point(self, direction: str, jaw: float = 0.0) -> bool:
        """Keep the tool point, turn the gripper to point ``direction`` (``ml.pointing``)."""
        direction = as_text("direction", direction, "a direction in words ('down', 'forward')")
        jaw = as_number("jaw", jaw, "the jaws' angle [deg]", -360.0, 360.0)
        try:
            vector = pointing(direction, at=self.vector[:3], jaw=jaw)
        except MeiosisError as exc:
            self._say(str(exc), error=True)
            return False
        return self.move_to(vector)

    def jog(self, axis, step: float, frame: str = "joints") -> bool:
        """One jog step: ``frame="joints"`` turns joint ``axis`` (0..5) by ``step`` [deg];
        ``"base"`` or ``"tool"`` moves the tool along ``axis`` (x, y, z) by ``step`` [mm] or
        turns it about ``rx``, ``ry``, ``rz`` by ``step`` [deg], through ``ik_nearest``."""
        frame = as_choice("frame", frame, ("joints", "base", "tool"))
        axis = (
            as_integer("axis", axis, "a joint index", 0, 5)
            if frame == "joints"
            else as_choice("axis", axis, jog.AXES)
        )
        step = as_number("step", step, "a jog step [deg or mm]", -360.0, 360.0)
        try:
            if frame == "joints":
                q = jog.jog_joint(self.goal, int(axis), np.radians(step), self.model.limits)
            else:
                scale = 1e-3 if axis in ("x", "y", "z") else np.pi / 180
                q = jog.jog_cartesian(self.goal, axis, step * scale, frame, model=self.model)
        except (MeiosisError, ValueError) as exc:
            self._say(f"cannot jog {axis} by {step:g}: {exc}", error=True)
            return False
        return self._command(q)

    def grip(self, width_mm: float) -> bool:
        """Open or close the gripper to ``width_mm`` [mm]."""
        width_mm = as_number("width_mm", width_mm, "the finger gap [mm]")
        with self._lock:
            try:
                if self.arm is None:
                    self._draw(self.viewer.q, width_mm * 1e-3)
                else:
                    self.viewer._finger(width_mm * 1e-3)  # the range check, nothing drawn
                    self._worker.grip(width_mm)
            except MeiosisError as exc:
                self._say(str(exc), error=True)
                return False
            self.width = float(width_mm)
            self._render()
        return True

    def home(self) -> bool:
        """Go to the model's ``home`` keyframe."""
        return self._command(self.model.home.copy())

    def sync(self) -> None:
        """Adopt where the arm (or, without one, the viewer) is now as the goal."""
        q = self.streamer.measured if self.streamer is not None else self.viewer.q
        with self._lock:
            self.goal = np.clip(q, *self.model.limits.T)
            self.vector = pose_to_vector(*fk(self.goal, model=self.model))
            self._render()

    def close(self) -> None:
        """Stop the worker (the arm stays open: closing it is its owner's call)."""
        if self.streamer is not None:
            self.streamer.close()
        if self._on_viewer in self.viewer.listeners:
            self.viewer.listeners.remove(self._on_viewer)

    # -- the one rule -------------------------------------------------------------------------
    def _command(self, q, vector=None) -> bool:
        with self._lock:
            try:
                q = self.viewer._check(q)
                if self.arm is None:
                    self._draw(q)
                else:
                    self._worker.goal(q)
            except (MeiosisError, ValueError) as exc:
                self._say(f"{type(exc).__name__}: {exc}", error=True)
                self._render()
                return False
            self.goal = q
            self.vector = vector if vector is not None else pose_to_vector(*fk(q, model=self.model))
            self._render()
            self._say("")
        return True

    def _draw(self, q, width=None) -> None:
        self._drawing = True
        try:
            with batched(self.viewer):
                self.viewer.set_q(q, width)
        finally:
            self._drawing = False

    def _render(self) -> None:
        """Show the state: sliders, boxes, read-out (under the lock, quietly)."""
        with self._quiet():
            for slider, shown, v in zip(self.joints, self._shown_joints, np.degrees(self.goal)):
                slider.value = shown.show(round(float(v), 1))
            for box, shown, v in zip(self.pose, self._shown_pose, self.vector):
                box.value = shown.show(round(float(v), panel.POSE_DECIMALS) + 0.0)
            width = float(
                np.clip(
                    round(self.width / panel.GRIP_STEP) * panel.GRIP_STEP, self.gripper.min, self.gripper.max
                )
            )
            self.gripper.value = self._shown_width.show(width)
        if self.arm is None:  # a live arm's read-out is the measured arm's, from the worker
            self.readout.value = readout_html(self)

    def _say(self, text: str, error: bool = False) -> None:
        self.message = text
        color = "#b00020" if error else "inherit"
        self.status.value = f"<span style='color:{color}'>{html.escape(text)}</span>" if text else ""

    @contextlib.contextmanager
    def _quiet(self):
        busy, self._busy = self._busy, True
        try:
            yield
        finally:
            self._busy = busy

    # -- from the viewer and the arm (the worker thread) ---------------------------------------
    def _on_viewer(self, viewer) -> None:
        """A pose set on the viewer by code (``set_q``, ``animate``): the sliders follow it."""
        if self._drawing or self.arm is not None:
            return
        with self._lock:
            self.goal, self.width = np.clip(viewer.q, *self.model.limits.T), viewer.width * 1e3
            self.vector = pose_to_vector(*fk(self.goal, model=self.model))
            self._render()

    def _ipython_display_(self) -> None:
        from IPython.display import display

        display(self.widget)


def teach(arm=None, viewer=None, rate: float = 10.0) -> Teach:
    """The teach pendant (sliders in deg and mm, pose-vector boxes, presets, jogging, waypoints);
    given an ``Arm``, it drives it live. ``rate`` [1/s]: poses recorded when taught by hand.
    Display the result in a notebook cell."""
    return Teach(arm=arm, viewer=viewer, rate=rate)
