"""What the pendant's widgets send: slider, box, preset, jog, key and button events (issue 14).

A mixin of ``teach.Teach``: ``_wire`` connects every widget of ``panel.build`` to a handler, and
each handler turns a person's change into one of the pendant's moves (``_command``,
``move_to``, ``grip``, ``point``, ``jog``, the waypoint list's buttons). A value the browser sends
back within half a widget's step of what the pendant showed is an echo (``echo.Shown``) and
changes nothing; ``_busy`` (the pendant rendering its own state) silences every handler.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ..errors import MeiosisError
from . import jog, panel
from .echo import Shown
from .pendant_state import PendantState

__all__ = ["WidgetEvents"]


class WidgetEvents(PendantState):
    """The widget half of the pendant (see the module docstring)."""

    def _wire(self) -> None:
        self.waypoints_list = self.ui.waypoints
        for slider in self.joints:
            slider.observe(self._on_joint, names="value")
        self.gripper.observe(self._on_gripper, names="value")
        for box in self.pose:
            box.observe(self._on_pose, names="value")
        self.preset.observe(self._on_preset, names="value")
        self.jog_mode.observe(lambda _: self._label_jog(), names="value")
        self._label_jog()
        for row, (minus, plus) in enumerate(zip(self.jog_minus, self.jog_plus)):
            minus.on_click(lambda _, r=row: self._jog_row(r, -1))
            plus.on_click(lambda _, r=row: self._jog_row(r, +1))
        self.keys.observe(self._on_keys, names="value")
        self.ui.home.on_click(lambda _: self.home())
        self.ui.stop.on_click(lambda _: self.stop())
        self.torque.observe(lambda c: None if self._busy else self.set_torque(c["new"]), "value")
        self.ui.add.on_click(lambda _: self.add_waypoint())
        self.ui.delete.on_click(lambda _: self._on_selected(self.delete_waypoint))
        self.ui.up.on_click(lambda _: self._on_selected(lambda i: self.move_waypoint(i, max(0, i - 1))))
        self.ui.down.on_click(
            lambda _: self._on_selected(lambda i: self.move_waypoint(i, min(len(self.waypoints) - 1, i + 1)))
        )
        self.ui.save.on_click(lambda _: self._guard(lambda: self.save(self.ui.file.value)))
        self.ui.load.on_click(lambda _: self._guard(lambda: self.load(self.ui.file.value)))
        self.ui.replay.on_click(lambda _: self.replay())
        self.ui.record.observe(lambda c: None if self._busy else self.record_by_hand(c["new"]), "value")

    def _changed(self, widgets: Sequence[Any], shown: Sequence[Shown]) -> list[int]:
        """Indices of ``widgets`` whose value is a person's change; echoes change nothing, and
        a stale echo (a value shown before) gets the present value shown again."""
        moved: list[int] = []
        stale: list[int] = []
        for k, (widget, record) in enumerate(zip(widgets, shown)):
            if not record.is_current(widget.value):
                (stale if record.is_echo(widget.value) else moved).append(k)
        with self._quiet():
            for k in stale:
                widgets[k].value = shown[k].current
        for k in moved:
            shown[k].sent(widgets[k].value)
        return moved

    def _on_joint(self, change) -> None:
        self._on_row(self.joints, self._shown_joints, self.goal, np.radians, self._command)

    def _on_pose(self, change) -> None:
        self._on_row(self.pose, self._shown_pose, self.vector, np.asarray, self.move_to)

    def _on_row(self, widgets, shown, state, unit, move) -> None:
        """A person changed one of a row of six widgets (the joint sliders [deg] or the pose
        boxes [mm, deg]): the changed entries of ``state``, converted by ``unit`` to the state's
        units, go to ``move``; echoes change nothing."""
        if self._busy:
            return
        moved = self._changed(widgets, shown)
        if moved:
            target = np.array(state, dtype=float)
            target[moved] = unit([widgets[k].value for k in moved])
            move(target)

    def _on_gripper(self, change) -> None:
        if not self._busy and self._changed([self.gripper], [self._shown_width]):
            self.grip(self.gripper.value)

    def _on_preset(self, change) -> None:
        if self._busy or change["new"] == panel.PRESETS[0]:
            return
        self.point(change["new"])
        with self._quiet():
            self.preset.value = panel.PRESETS[0]

    def _label_jog(self) -> None:
        mode = self.jog_mode.value
        names = [f"q{k + 1}" for k in range(6)] if mode == "joints" else list(jog.AXES)
        unit = "°" if mode == "joints" else ""
        for label, name, pair in zip(self.jog_labels, names, panel.KEYS):
            up, down = pair[0], pair[1]
            label.value = f"{name}{unit}  [{up} / {down}]"

    def _jog_row(self, row: int, sign: int) -> None:
        mode = self.jog_mode.value
        self.jog(row if mode == "joints" else jog.AXES[row], sign * self.jog_step.value, mode)

    def _on_keys(self, change) -> None:
        if self._busy or not change["new"]:
            return
        for key in change["new"]:
            for row, pair in enumerate(panel.KEYS):
                up, down = pair[0], pair[1]
                if key.lower() in (up, down):
                    self._jog_row(row, +1 if key.lower() == up else -1)
        with self._quiet():
            self.keys.value = ""

    def _on_selected(self, action) -> None:
        index = self.waypoints_list.index
        if index is None:
            self._say("select a waypoint in the list first.", error=True)
        else:
            action(index)

    def _guard(self, action) -> None:
        try:
            action()
        except MeiosisError as exc:
            self._say(str(exc), error=True)
