"""Writing simulated in MuJoCo with the marker in the gripper: the ink is what the tip touched.

``simulate_writing`` puts the scene's marker between the pads, follows a ``WritingPlan`` with the
servos (gravity offsets on), and records every contact of the nib with the sheet. The ink is
then compared with the target strokes: the distance of each ink point from the nearest stroke
(is the ink where it belongs?) and of each stroke sample from the nearest ink (was every stroke
drawn?), in millimetres.

When the nib never touched the paper there is no ink to compare: ``inked`` is False, the two
distance arrays are empty (never infinite), ``covered`` is 0, and a ``MeiosisWarning`` and
``summary()`` say what to check.
"""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np

from ..checks import as_instance
from ..errors import MeiosisWarning
from ..sim import SimArm
from ..trajectory import Trajectory
from .ink import InkRecorder, distance_to_ink, distance_to_strokes, hold_marker
from .pick_place import HOLD_WIDTH
from .writing import WritingPlan

__all__ = ["WritingResult", "simulate_writing", "plot_ink"]

COVERED_WITHIN = 2.0  # [mm] a stroke sample this close to ink counts as inked
NO_INK = (
    "the nib never touched the paper, so there is no ink: aim the tip below the sheet "
    "(plan_writing(..., press=0.002)) or lower the sheet's height, and check that the marker "
    "is in the gripper"
)


@dataclasses.dataclass
class WritingResult:
    """The ink [m] (n, 3), the target strokes, and the distances between them [mm].

    Without ink (``inked`` False) ``ink_error`` and ``missed`` are empty, shape (0,).
    """

    ink: np.ndarray  # the middle of the inked line, one point per step in contact [m]
    band: np.ndarray  # every contact of the chisel nib with the paper [m]
    strokes: list
    ink_error: np.ndarray  # each ink point to the nearest target stroke [mm]
    missed: np.ndarray  # each target sample to the nearest ink point [mm]
    ink_times: np.ndarray  # when each ink point was made [s]
    q: np.ndarray  # the simulated joint angles [rad], one row per step
    t: np.ndarray  # [s]
    inked: bool = True  # the nib touched the paper at least once

    @property
    def covered(self) -> float:
        """The fraction of the target strokes' samples with ink within 2 mm, in [0, 1]."""
        return float(np.mean(self.missed < COVERED_WITHIN)) if self.inked and self.missed.size else 0.0

    def summary(self) -> str:
        """One line: mean and max ink error, and how much of the strokes got ink (within 2 mm)."""
        if not self.inked:
            return f"no ink: {NO_INK}."
        return (
            f"ink points {len(self.ink)}; distance to the target strokes: mean "
            f"{self.ink_error.mean():.2f} mm, max {self.ink_error.max():.2f} mm; "
            f"{self.covered:.0%} of the strokes inked within {COVERED_WITHIN:g} mm"
        )


def _resampled(plan, dt):
    t = np.arange(0.0, plan.t[-1] + 1e-12, dt)
    q = np.column_stack([np.interp(t, plan.t, plan.q[:, j]) for j in range(6)])
    qd = np.gradient(q, dt, axis=0)
    return Trajectory(t=t, q=q, qd=qd, qdd=np.gradient(qd, dt, axis=0))


def simulate_writing(plan, sim: SimArm | None = None) -> WritingResult:
    """Write ``plan`` (from ``plan_writing``, ideally with ``press`` > 0) in MuJoCo.

    Args:
        plan: a ``WritingPlan``.
        sim: a ``SimArm`` on the scene (default: a new one with gravity offsets).
    """
    plan = as_instance("plan", plan, WritingPlan, "a WritingPlan (from plan_writing)")
    sim = as_instance("sim", sim, SimArm, "a SimArm on the scene, or None", allow_none=True) or SimArm(
        compensation="offset", settle=0.2
    )
    sim.move_joints(plan.q[0])
    hold_marker(sim.mj_model, sim.data, sim.arm)
    sim.data.ctrl[sim.mj_model.actuator("gripper").id] = sim.arm.width_to_finger(HOLD_WIDTH * 1e-3)
    recorder = InkRecorder(sim.mj_model)
    sim.observers.append(recorder.sample)
    start = len(sim.record.time) if sim.record is not None else 0
    try:
        sim.track(_resampled(plan, sim.mj_model.opt.timestep), settle=0.2, lead_in=0.5)
    finally:
        sim.observers.remove(recorder.sample)
    ink = recorder.ink()
    targets = [s.points for s in plan.strokes]
    inked = len(ink) > 0
    if inked:
        ink_error = distance_to_strokes(ink, targets) * 1e3
        missed = distance_to_ink(targets, ink) * 1e3
    else:
        ink_error, missed = np.zeros(0), np.zeros(0)
        warnings.warn(f"simulate_writing: {NO_INK}.", MeiosisWarning, stacklevel=2)
    t, q, _ = sim.record.arrays() if sim.record is not None else (np.zeros(0), np.zeros((0, 6)), None)
    return WritingResult(
        ink=ink,
        band=recorder.band(),
        ink_times=np.array(recorder.times),
        strokes=targets,
        ink_error=ink_error,
        missed=missed,
        q=q[start:],
        t=t[start:],
        inked=inked,
    )


def plot_ink(result: WritingResult, ax=None):
    """Target strokes (grey) and the simulated ink (blue) on the sheet, in millimetres."""
    import matplotlib.pyplot as plt

    result = as_instance("result", result, WritingResult, "a WritingResult (from simulate_writing)")
    if ax is None:
        _, ax = plt.subplots(figsize=(8, 3))
    for s in result.strokes:
        ax.plot(s[:, 0] * 1e3, s[:, 1] * 1e3, color="0.6", lw=3, solid_capstyle="round", zorder=1)
    ax.scatter(
        result.band[:, 0] * 1e3, result.band[:, 1] * 1e3, s=1, color="#8fa0e0", zorder=2, label="chisel band"
    )
    ax.scatter(
        result.ink[:, 0] * 1e3,
        result.ink[:, 1] * 1e3,
        s=1,
        color="#1a2a80",
        zorder=3,
        label="ink (line centre)",
    )
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_title(result.summary(), fontsize=8)
    return ax
