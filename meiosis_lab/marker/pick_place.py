"""Pick the marker from its stand and place it in the holder (report 4.3.7).

The plan is a list of ``Arm`` calls — open, approach above the marker, descend, close, lift,
carry, lower into the holder, open, retreat — with every joint goal solved by IK (the marker held
vertically, the gripper pointing down, turned with the arm's azimuth) and checked against the
limits before anything moves. The same plan runs on ``SimArm`` and on ``RealArm``.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..arm import Arm
from ..checks import as_array, as_instance
from ..errors import InputError, MeiosisError
from ..kinematics import check_q, fk, ik_nearest
from ..model import ArmModel, load_model, model_path
from .writing import marker_orientation

__all__ = ["Step", "plan_pick_place", "run_plan", "scene_places"]

HOLD_WIDTH = 14.0  # [mm] command below the 18 mm barrel: the servo squeezes it
OPEN_WIDTH = 40.0  # [mm] clears the barrel with 11 mm a side
CLEARANCE = 0.08  # [m] approach and carry height above the grasp point
SAFE_HEIGHT = 0.22  # [m] the tool rises to this height above the table before it travels


@dataclasses.dataclass(frozen=True)
class Step:
    """One call on the arm: ``("grip", width_mm)`` or ``("move", q [rad], duration [s] or None)``."""

    kind: str
    value: object
    duration: float | None = None
    note: str = ""


def scene_places(scene=None):
    """Grasp point of the marker in its stand and the place point above the holder [m] (tool point).

    The tool point sits at the marker's ``marker_grasp`` site; placing puts the marker in the holder
    as deep as it stands in the stand.
    """
    import mujoco

    scene = as_instance(
        "scene",
        scene,
        ArmModel,
        "the scene's ArmModel (load_model(model_path('scene.xml'))) or None",
        allow_none=True,
    ) or load_model(model_path("scene.xml"))
    m, d = scene.mj_model, None
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    grasp = d.site("marker_grasp").xpos.copy()
    depth = grasp - d.body("stand").xpos
    return grasp, d.body("holder").xpos + depth


def plan_pick_place(q_start, grasp=None, place=None, model=None) -> list:
    """The steps that carry the marker from ``grasp`` to ``place`` (tool points [m]).

    Raises:
        MeiosisError (UnreachableError, JointLimitError): a waypoint cannot be reached; the
            message names the waypoint.
    """
    q_start = check_q(q_start, "q_start")
    if q_start.shape != (6,):
        raise InputError(f"q_start must be one configuration, shape (6,); got {q_start.shape}.")
    if grasp is not None:
        grasp = as_array("grasp", grasp, (3,), "a tool point [m]")
    if place is not None:
        place = as_array("place", place, (3,), "a tool point [m]")
    if grasp is None or place is None:
        g, p = scene_places()
        grasp = g if grasp is None else grasp
        place = p if place is None else place
    up = np.array([0.0, 0.0, CLEARANCE])
    start, _ = fk(q_start, model=model)
    risen = np.array([start[0], start[1], max(start[2], SAFE_HEIGHT)])
    waypoints = [
        ("risen from the start", risen),
        ("above the marker", grasp + up),
        ("at the marker", grasp),
        ("lifted", grasp + up),
        ("above the holder", place + up),
        ("in the holder", place),
        ("clear of the holder", place + up),
    ]
    q, solved = np.asarray(q_start, float), {}
    for name, point in waypoints:
        try:
            q = ik_nearest(point, marker_orientation(point), q, model=model)
        except MeiosisError as exc:
            raise type(exc)(
                f"pick and place: the waypoint {name} at {np.round(point * 1e3)} mm: {exc}"
            ) from None
        solved[name] = q
    return [
        Step("move", solved["risen from the start"], note="rise clear of the table"),
        Step("grip", OPEN_WIDTH, note="open"),
        Step("move", solved["above the marker"], note="approach"),
        Step("move", solved["at the marker"], 2.0, "descend"),
        Step("grip", HOLD_WIDTH, note="close on the barrel"),
        Step("move", solved["lifted"], 2.0, "lift"),
        Step("move", solved["above the holder"], note="carry"),
        Step("move", solved["in the holder"], 2.0, "lower"),
        Step("grip", OPEN_WIDTH, note="release"),
        Step("move", solved["clear of the holder"], 2.0, "retreat"),
    ]


def run_plan(arm, steps) -> None:
    """Carry out ``steps`` on an ``Arm`` (simulated or real)."""
    arm = as_instance("arm", arm, Arm, "an Arm (SimArm or RealArm)")
    if not isinstance(steps, (list, tuple)) or not all(isinstance(s, Step) for s in steps):
        raise InputError(f"steps must be the list of Step that plan_pick_place returns, got {steps!r:.60}.")
    for step in steps:
        if step.kind == "grip":
            arm.grip(step.value)
        else:
            arm.move_joints(step.value, step.duration)
