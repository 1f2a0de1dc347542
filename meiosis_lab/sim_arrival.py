"""How ``SimArm`` arrives: wait until still, correct the sag at rest, judge the result.

The ``Arm`` contract's arrival (``arm.py``) on the simulator. After a move's quintic the arm
holds its goal until every joint is slower than ``still_speed`` [rad/s] for ``STILL_WINDOW``
[s], or ``timeout`` [s] passes. Then each joint at rest still more than ``CORRECT_TICKS`` off
its goal is aimed past it by its remaining error, never further than its measured load over
the servo's stiffness ``kp`` plus one tick (what the sag and the friction band explain), along
a quintic over one natural period (a step would set the lightly damped base ringing); up to
``corrections`` rounds. A joint still more than ``ARRIVAL_TICKS`` off raises ``ArrivalError``
naming the joint, its error and the reason (saturated servo, friction band, timeout).

``SimArrival`` is a mixin of private methods on top of the stepping (``sim_step``); ``SimArm``
(``sim.py``) supplies the state they use, declared on the class.
"""

from __future__ import annotations

import numpy as np

from .arm import CORRECT_TICKS, STILL_WINDOW, MoveRecord, arrival_error
from .model import JOINTS
from .motion_profile import quintic
from .sim_step import SimStepping

__all__ = ["SimArrival", "PERIODS"]

PERIODS = 3.0  # a move takes at least this many natural periods of each joint it turns


class SimArrival(SimStepping):
    """``SimArm``'s arrival: the private methods ``_arrive``, ``_ramp_trim`` and ``_wait_still``
    (module doc)."""

    settle: float  # [s] held after the quintic, before the wait
    timeout: float  # [s] longest wait for the arm to be still
    corrections: int  # rounds of sag correction at rest
    tick: np.ndarray  # [rad] (6,) one servo tick at each joint
    still_speed: np.ndarray  # [rad/s] (6,) a joint slower than this is still
    _min_time: np.ndarray  # [s] (6,) PERIODS natural periods of each joint
    last_move: MoveRecord | None  # the last move's arrival

    def _arrive(self, duration: float, saturated: np.ndarray) -> None:
        """Hold the goal until every joint is still (or ``timeout``), correct the sag of joints at
        rest, and raise ``ArrivalError`` if one is still off (the ``Arm`` contract)."""
        if self.settle:
            self._hold(self.settle)
        still = self._wait_still()
        rounds = 0
        check = self.compensation is not None
        for _ in range(self.corrections if check else 0):
            error = self.goal - self.q
            off = np.abs(error) > CORRECT_TICKS * self.tick
            if not (still and off.any()):
                break
            load = np.abs(self.data.actuator_force[self._act])
            cap = load / self.kp + self.tick  # [rad] never aim further past than the load explains
            self._ramp_trim(np.where(off, np.clip(self._trim + error, -cap, cap), self._trim))
            rounds += 1
            still = self._wait_still()
        q = self.q
        at_limit = self._at_limit
        self.last_move = MoveRecord(
            goal=self.goal.copy(),
            q=q,
            error=q - self.goal,
            still=still,
            saturated=tuple(n for n, s in zip(JOINTS, saturated) if s),
            corrections=rounds,
            duration=duration,
        )
        if check:
            reasons = ["saturated servo" if a else "friction band" if still else "timeout" for a in at_limit]
            miss = arrival_error(JOINTS, q - self.goal, self.tick, reasons)
            if miss is not None:
                raise miss

    def _ramp_trim(self, trim: np.ndarray) -> None:
        """Change the sag correction to ``trim`` [rad] (6,) along a quintic over one natural
        period of the slowest joint: a step would set the lightly damped base ringing, and it
        would stop anywhere in its friction band."""
        start, delta = self._trim.copy(), trim - self._trim
        steps = max(1, int(np.ceil(self._min_time.max() / PERIODS / self.mj_model.opt.timestep)))
        for k in range(1, steps + 1):
            self._trim = start + delta * quintic(k / steps)
            self._step(self.goal)

    def _wait_still(self) -> bool:
        """Hold the goal until every joint has been slower than ``still_speed`` for
        ``STILL_WINDOW`` [s]; False if ``timeout`` passed first."""
        dt = self.mj_model.opt.timestep
        need, run = int(round(STILL_WINDOW / dt)), 0
        for _ in range(int(round(self.timeout / dt))):
            self._step(self.goal)
            slow = np.all(np.abs(self.data.qvel[self.arm.dof_ids]) <= self.still_speed)
            run = run + 1 if slow else 0
            if run >= need:
                return True
        return False
