"""Which model numbers each of the seven servos turns through: reduction, resolution, range.

The six joint servos turn ``reduction_jointN`` times their joint (``ArmModel.reductions``)
across the joint's range (``ArmModel.limits``). The gripper servo turns a pinion (radius
``gripper_pinion_radius``, after a reduction ``reduction_gripper``) that drives both finger
racks, so its coordinate is the ``finger_left`` slide [m] and its reduction is
``reduction_gripper / gripper_pinion_radius`` [servo rad per metre of finger travel].
"""

from __future__ import annotations

import numpy as np

__all__ = ["servo_spans", "gripper_reduction", "servo_resolution", "model_numeric"]


def servo_resolution(model) -> float:
    """The AX-12A's angle a tick [rad] (model numeric ``ax12a_resolution``)."""
    return float(model.ax12a["resolution"])


def gripper_reduction(model) -> float:
    """Servo-horn angle per metre of finger travel [rad/m]."""
    return model_numeric(model, "reduction_gripper") / model_numeric(model, "gripper_pinion_radius")


def model_numeric(model, name: str, default: float | None = None) -> float:
    """The model's ``<numeric name=...>`` value; ``default`` (or ``ModelError``) if absent."""
    return float(model.numeric(name, default))


def servo_spans(model) -> list[tuple[float, float, float, float]]:
    """Per servo (joint1..joint6, gripper): (reduction, resolution [rad/tick], lower, upper).

    Joint bounds are radians; the gripper's are the finger slide's metres.
    """
    resolution = servo_resolution(model)
    limits = np.asarray(model.limits, dtype=float)
    spans = [(float(r), resolution, float(lo), float(hi)) for r, (lo, hi) in zip(model.reductions, limits)]
    lo, hi = model.mj_model.jnt_range[model.mj_model.joint("finger_left").id]
    spans.append((gripper_reduction(model), resolution, float(lo), float(hi)))
    return spans
