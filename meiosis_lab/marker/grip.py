"""The grip the marker needs to write (report 4.3.8.a), against what the gripper gives.

Writing drags the chisel tip over the paper. With the marker pressed on the paper by its own
weight ``m g``, paper friction pulls the tip sideways with ``F = mu_paper m g``; a distance ``L``
from the pads this is a moment ``M = mu_paper m g L`` about the axis normal to the gripping
surfaces (the pads face +-x, so the axis is the tool's x). The report asks for 0.004 N m.

The two pads clamp the barrel with force ``N`` each; a cylinder on a flat pad touches along a line
of the pad's length ``l``, and uniform pressure along it resists twisting about the pad normal
with ``mu_pad N l / 4`` per pad (the friction integral over the line), so both pads hold
``M_grip = mu_pad N l / 2``. The clamp force comes from the gripper servo: pinion torque over the
pinion radius, split between the two racks, ``N = tau / (2 r)``.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np

from ..checks import as_instance, as_number
from ..model import ArmModel, default_model

__all__ = ["GripBudget", "grip_budget", "REQUIRED_MOMENT"]

REQUIRED_MOMENT = 0.004  # [N m] report 4.3.8.a


@dataclasses.dataclass(frozen=True)
class GripBudget:
    """The moment writing needs and the moment the gripper holds [N m], with their inputs."""

    writing_moment: float  # mu_paper m g L [N m]
    lever: float  # L, pads to marker tip [m]
    clamp_force: float  # N per pad [N]
    pad_length: float  # l, contact line along the barrel [m]
    grip_moment: float  # mu_pad N l / 2 [N m]
    required: float = REQUIRED_MOMENT

    @property
    def margin(self) -> float:
        """How many times the gripper's holding moment exceeds the larger of the two needs."""
        return self.grip_moment / max(self.writing_moment, self.required)


def grip_budget(
    mu_paper: float = 0.25,
    mu_pad: float = 0.8,
    load_fraction: float = 0.2,
    marker_mass: float | None = None,
    model: ArmModel | None = None,
) -> GripBudget:
    """The grip budget of 4.3.8.a from the model's gripper and marker.

    Args:
        mu_paper: marker tip on paper friction coefficient (assumed; dry-erase nib on paper).
        mu_pad: rubber pad on the marker's plastic barrel (assumed).
        load_fraction: share of the AX-12A's stall torque used to clamp (ROBOTIS advise <= 1/5).
        marker_mass: [kg]; default the scene's marker body, else 15 g.
        model: the arm (default: the kit's model).
    """
    mu_paper = as_number("mu_paper", mu_paper, "a friction coefficient", 0.0, 10.0)
    mu_pad = as_number("mu_pad", mu_pad, "a friction coefficient", 0.0, 10.0)
    load_fraction = as_number(
        "load_fraction", load_fraction, "a share of the stall torque", 0.0, 1.0, above=True
    )
    model = (
        as_instance("model", model, ArmModel, "an ArmModel (ml.load_model())", allow_none=True)
        or default_model()
    )
    mj = model.mj_model
    if marker_mass is None:
        marker_mass = _marker_mass()
    marker_mass = as_number("marker_mass", marker_mass, "a marker's mass [kg]", 0.0, 10.0, above=True)
    lever = float(np.linalg.norm(model.marker_tip))  # the tool point sits between the pads
    pad = mj.geom(_pad_geom(mj)).size
    pad_length = 2 * float(pad[1])  # the pad's extent along the marker (tool y)
    torque = load_fraction * model.ax12a["stall_torque"]
    radius = model.numeric("gripper_pinion_radius")  # [m of finger travel per rad]
    clamp = torque / (2 * radius)
    g = float(np.linalg.norm(mj.opt.gravity))  # [m/s^2] the model's gravity
    return GripBudget(
        writing_moment=mu_paper * marker_mass * g * lever,
        lever=lever,
        clamp_force=clamp,
        pad_length=pad_length,
        grip_moment=mu_pad * clamp * pad_length / 2,
    )


def _pad_geom(mj):
    import mujoco

    body = mj.body("finger_left").id
    for g in range(mj.ngeom):
        if (
            mj.geom_bodyid[g] == body
            and mj.geom_priority[g] > 0
            and mj.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX
        ):
            return g
    raise LookupError("finger_left has no pad geom (a box with contact priority)")


@functools.lru_cache(maxsize=1)
def _marker_mass():
    from ..model import load_model, model_path

    scene = load_model(model_path("scene.xml")).mj_model
    return float(scene.body_subtreemass[scene.body("marker").id])
