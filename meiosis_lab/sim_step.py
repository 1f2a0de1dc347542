"""How ``SimArm`` drives MuJoCo: one physics step, a hold, a quintic travel.

One step (``_step``) sends the joint servos the goal ``g`` [rad] as the MuJoCo goal
``g - shift + trim`` (the calibration's boundary shift, the sag correction), plus, with the
``"offset"`` or ``"feedforward"`` compensation, the offset ``G(g) / kp`` (or the one given), the
whole kept inside the actuators' range and each clipped step counted in ``saturated``; with
``"torque"`` it applies ``G(q)`` as a joint torque instead. It then steps the physics once, runs
the observers (an ink recorder), counts a step with a servo at its force range, keeps the
``Record`` row and, in real time, sleeps out the rest of the step.

``SimStepping`` is a mixin of private methods; ``SimArm`` (``sim.py``) supplies the state they
use, declared on the class.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from .motion_profile import quintic
from .sim_compensation import SimCompensation

if TYPE_CHECKING:
    import mujoco

    from .sim import Record

__all__ = ["SimStepping"]


class SimStepping(SimCompensation):
    """``SimArm``'s ``_step``, ``_hold``, ``_travel`` and ``_at_limit`` (module doc)."""

    data: mujoco.MjData  # the simulation's state
    goal: np.ndarray  # [rad] (6,) the commanded joint angles
    compensation: str | None  # sim.COMPENSATIONS
    saturated: int  # steps with a servo at its force range or its goal clipped
    record: Record | None  # every step, when kept
    observers: list[Callable[[Any], None]]  # run with ``data`` after every step
    realtime: bool  # step in wall-clock time
    _mujoco: Any  # the mujoco module, imported when the arm is made
    _act: list[int]  # the joint servos' actuator ids
    _ctrl_range: np.ndarray  # [rad] (6, 2) the goals an actuator takes
    _force_range: np.ndarray  # [N m] (6, 2) the torques it gives
    _shift: np.ndarray  # [rad] (6,) q = MuJoCo angle + shift (the calibration's boundary)
    _trim: np.ndarray  # [rad] (6,) sag correction on top of the goal

    if TYPE_CHECKING:

        @property
        def q(self) -> np.ndarray:
            """Measured joint angles [rad] (6,) (``SimArm.q``)."""

    def _travel(self, q: np.ndarray, duration: float) -> np.ndarray:
        """The quintic from the present goal to ``q`` [rad] in ``duration`` [s], the last move's
        sag correction fading out on the way. Returns which joints saturated (6,) bool."""
        start, delta = self.goal.copy(), q - self.goal
        steps = max(1, int(np.ceil(duration / self.mj_model.opt.timestep)))
        trim, saturated = self._trim.copy(), np.zeros(6, bool)
        for k in range(1, steps + 1):
            s = k / steps
            self._trim = trim * (1 - s)
            self._step(start + delta * quintic(s))
            saturated |= self._at_limit
        return saturated

    def _hold(self, seconds: float) -> None:
        """Hold the goal for ``seconds`` [s] of simulated time."""
        for _ in range(int(round(seconds / self.mj_model.opt.timestep))):
            self._step(self.goal)

    def _step(self, goal: ArrayLike, offset: np.ndarray | None = None) -> None:
        """One physics step toward ``goal`` [rad] (6,), with the compensation's ``offset``
        [rad] (6,) (None: the gravity offset ``G(goal) / kp``) (module doc)."""
        self.goal = np.asarray(goal, dtype=float)
        ctrl = self.goal - self._shift + self._trim
        if self.compensation in ("offset", "feedforward"):
            if offset is None:
                offset = self._gravity(self.goal) / self.kp
            aimed = ctrl + offset
            ctrl = np.clip(aimed, *self._ctrl_range.T)
            self.saturated += int(np.any(ctrl != aimed))
        elif self.compensation == "torque":
            self.data.qfrc_applied[self.arm.dof_ids] = self._gravity(self.q)
        self.data.ctrl[self._act] = ctrl
        wall = time.perf_counter()
        self._mujoco.mj_step(self.mj_model, self.data)
        for observe in self.observers:
            observe(self.data)
        force = self.data.actuator_force[self._act]
        self.saturated += int(np.any(self._at_limit))
        if self.record is not None:
            self.record.time.append(self.data.time)
            self.record.q.append(self.q)
            self.record.goal.append(self.goal.copy())
            self.record.ctrl.append(np.array(ctrl, dtype=float))
            self.record.force.append(force.copy())
        if self.realtime:
            lag = self.mj_model.opt.timestep - (time.perf_counter() - wall)
            if lag > 0:
                time.sleep(lag)

    @property
    def _at_limit(self) -> np.ndarray:
        """Which joints' actuators are at their force range now (6,) bool."""
        force = self.data.actuator_force[self._act]
        return np.abs(force) >= np.abs(self._force_range[:, 1]) * (1 - 1e-6)
