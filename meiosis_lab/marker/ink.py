"""The ink a simulated marker leaves: where its nib really touches the sheet (report 4.3.8).

``hold_marker`` puts the scene's free marker between the gripper's pads, held as the arm model's
``marker_tip`` site assumes (axis along the tool's y, nib out), so the simulated writing starts
with the marker in hand. ``InkRecorder`` reads MuJoCo's contacts after each step and keeps the
points where the ``marker_nib`` geom touches the ``sheet`` geom: the ink is what the tip touched,
not what was planned.
"""

from __future__ import annotations

import itertools

import numpy as np

from ..checks import as_array, as_instance, as_items, as_number, as_text, check_samples
from ..errors import InputError
from ..rotations import rotation_cs

__all__ = ["hold_marker", "marker_in_tool", "InkRecorder", "distance_to_strokes", "distance_to_ink"]

_CHUNK = 10**6  # sample-to-ink distances computed at once


def _mujoco_pair(model, data=None):
    """``model`` (and ``data``) as MuJoCo's ``MjModel`` and ``MjData``, or ``InputError``."""
    import mujoco

    as_instance("model", model, mujoco.MjModel, "a mujoco.MjModel (SimArm().mj_model)")
    if data is not None:
        as_instance("data", data, mujoco.MjData, "a mujoco.MjData (SimArm().data)")


def _geom(model, label: str, name) -> int:
    """The id of the geom ``name`` of ``model``, or ``InputError`` naming ``label``."""
    name = as_text(label, name, "a geom's name in the model")
    try:
        return model.geom(name).id
    except KeyError:
        raise InputError(
            f"{label} = {name!r} is not a geom of this model; the scene's marker "
            f"nib is 'marker_nib' and its paper 'sheet' (SimArm(scene=True))."
        ) from None


def hold_marker(model, data, arm, width: float = 0.018) -> None:
    """Place the scene's marker in the gripper at the present arm pose, the pads on its barrel.

    ``width`` [m] is the barrel's diameter: the fingers are set to it, so the marker does not
    fall while the servo closes on it.

    The marker's frame has +z from nib to cap; in the tool frame the nib points along +y, so the
    marker's rotation is ``R_tool Rx(+90 deg)`` and its ``marker_grasp`` site sits on the tool point.

    Raises:
        InputError: ``model``/``data`` are not MuJoCo's, ``arm`` is not an ``ArmModel``, the
            model has no marker (the arm alone), or ``width`` is outside the gripper's range.
    """
    import mujoco

    from ..model import ArmModel

    _mujoco_pair(model, data)
    as_instance("arm", arm, ArmModel, "the ArmModel of the simulation (SimArm().arm)")
    lo, hi = sorted(arm.gripper_width_range)
    width = as_number("width", width, "the marker's diameter [m]", lo, hi)
    for kind, name in (("site", "tool"), ("site", "marker_grasp"), ("joint", "marker")):
        if mujoco.mj_name2id(model, getattr(mujoco.mjtObj, f"mjOBJ_{kind.upper()}"), name) < 0:
            raise InputError(
                f"this model has no {kind} {name!r}: hold_marker needs the scene "
                f"with its marker (SimArm(scene=True))."
            )

    mujoco.mj_kinematics(model, data)
    tool = data.site("tool")
    R_marker = tool.xmat.reshape(3, 3) @ marker_in_tool(model)[:3, :3]
    centre = tool.xpos - R_marker @ model.site_pos[model.site("marker_grasp").id]
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, R_marker.ravel())
    for name in ("finger_left", "finger_right"):
        data.qpos[model.joint(name).qposadr[0]] = arm.width_to_finger(width)
    joint = model.joint("marker")
    data.qpos[joint.qposadr[0] : joint.qposadr[0] + 7] = np.concatenate([centre, quat])
    data.qvel[joint.dofadr[0] : joint.dofadr[0] + 6] = 0.0
    mujoco.mj_forward(model, data)


def marker_in_tool(model) -> np.ndarray:
    """The held marker's frame in the tool frame (4x4, [m]): rotated ``Rx(+90 deg)`` (its +z, nib
    to cap, along the tool's -y) with its ``marker_grasp`` site on the tool point.

    Args:
        model: a ``mujoco.MjModel`` with the scene's marker (its ``marker_grasp`` site).

    Raises:
        InputError: ``model`` is not an ``MjModel``, or has no ``marker_grasp`` site.
    """
    import mujoco

    _mujoco_pair(model)
    if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, "marker_grasp") < 0:
        raise InputError(
            "this model has no site 'marker_grasp': marker_in_tool needs the scene "
            "with its marker (SimArm(scene=True))."
        )
    T = np.eye(4)
    T[:3, :3] = rotation_cs(0, 0.0, 1.0)  # Rx(+90 deg), exactly
    T[:3, 3] = -T[:3, :3] @ model.site_pos[model.site("marker_grasp").id]
    return T


class InkRecorder:
    """Collects where the marker's nib touches the sheet [m], after every step.

    A chisel nib touches the paper along its edge, and MuJoCo reports the contact at the corners
    of the nib's box: ``band`` keeps every contact point (the width of the inked line), ``ink``
    their centre per step (the line's middle, which is what the writing aims at).
    """

    def __init__(self, model, nib: str = "marker_nib", sheet: str = "sheet"):
        _mujoco_pair(model)
        self.nib, self.sheet = _geom(model, "nib", nib), _geom(model, "sheet", sheet)
        self.points: list = []  # ink points on the sheet [m]
        self.centres: list = []  # contact centres [m]
        self.times: list = []  # [s]

    def sample(self, data) -> None:
        """Record the nib's contacts with the sheet in ``data`` (call after each ``mj_step``)."""
        import mujoco

        as_instance("data", data, mujoco.MjData, "a mujoco.MjData (SimArm().data)")
        touching = [
            c.pos.copy() for c in data.contact[: data.ncon] if {c.geom1, c.geom2} == {self.nib, self.sheet}
        ]
        if touching:
            self.points.extend(touching)
            self.centres.append(np.mean(touching, axis=0))
            self.times.append(float(data.time))

    def band(self) -> np.ndarray:
        """Every contact point of the nib with the sheet [m], shape (n, 3)."""
        return np.array(self.points).reshape(-1, 3)

    def ink(self) -> np.ndarray:
        """The middle of the inked line [m], one point per step in contact, shape (n, 3)."""
        return np.array(self.centres).reshape(-1, 3)


def distance_to_strokes(points, strokes) -> np.ndarray:
    """Distance [m] in the sheet's plane from each point (n, 2 or 3) to the nearest stroke segment.

    ``strokes`` are polylines (k, 2 or 3) [m]; only x and y are compared.

    Raises:
        InputError: points or strokes not of those shapes, or no stroke of two points or more.
    """
    points = as_array("points", points, (None, None), "points [m]")
    if points.shape[1] not in (2, 3):
        raise InputError(f"points must have shape (n, 2) or (n, 3) [m], got {points.shape}.")
    points = points[:, :2]
    segments = [(s[:-1], s[1:]) for s in _polylines(strokes)]
    a = np.concatenate([s[0] for s in segments])
    b = np.concatenate([s[1] for s in segments])
    ab = b - a
    t = np.einsum("nkd,kd->nk", points[:, None, :] - a[None], ab) / np.maximum(
        np.einsum("kd,kd->k", ab, ab), 1e-300
    )
    closest = a[None] + np.clip(t, 0.0, 1.0)[..., None] * ab[None]
    return np.linalg.norm(points[:, None, :] - closest, axis=-1).min(axis=1)


def _polylines(strokes) -> list:
    """The polylines of ``strokes`` of two points or more, in the sheet's plane (k, 2) [m]."""
    lines = [
        as_array(f"strokes[{k}]", s, (None, None), "a polyline [m]")
        for k, s in enumerate(as_items("strokes", strokes, 10_000, "a list of polylines (k, 2 or 3)"))
    ]
    lines = [s[:, :2] for s in lines if len(s) > 1 and s.shape[1] in (2, 3)]
    if not lines:
        raise InputError(
            "strokes must hold at least one polyline of two points or more, shape (k, 2) or (k, 3) [m]."
        )
    return lines


def distance_to_ink(strokes, ink, step: float = 5e-4) -> np.ndarray:
    """Distance [m] in the sheet's plane from each sample of the strokes, every ``step`` [m]
    along each polyline (its corners included), to the nearest ink point: 0 where a stroke got
    ink, large where it was left undrawn (``distance_to_strokes`` asks the other way round).

    Raises:
        InputError: strokes as in ``distance_to_strokes``; no ink point (n, 2 or 3) [m]; a step
            outside [1e-5, 0.1] m or one that makes more than a million samples.
    """
    lines = _polylines(strokes)
    ink = as_array("ink", ink, (None, None), "ink points [m]")
    if ink.shape[1] not in (2, 3) or not len(ink):
        raise InputError(f"ink must be one or more points of shape (n, 2) or (n, 3) [m], got {ink.shape}.")
    step = as_number("step", step, "a sample spacing along the strokes [m]", 1e-5, 0.1)
    counts = [np.ceil(np.linalg.norm(np.diff(s, axis=0), axis=1) / step) for s in lines]
    total = sum(float(np.maximum(c, 1).sum()) + 1 for c in counts)
    check_samples(total, f"the strokes sampled every {step:g} m", "give a larger step")
    samples = np.concatenate([_samples(s, c) for s, c in zip(lines, counts)])
    ink, per = ink[:, :2], max(1, _CHUNK // len(ink))
    return np.concatenate(
        [
            np.linalg.norm(samples[i : i + per, None] - ink[None], axis=-1).min(axis=1)
            for i in range(0, len(samples), per)
        ]
    )


def _samples(line, counts) -> np.ndarray:
    """The points of ``line`` (k, 2) [m] with ``counts[j]`` evenly spaced ones on segment j."""
    out = [line[:1]]
    for (a, b), n in zip(itertools.pairwise(line), counts):
        n = max(1, int(n))
        out.append(a + (b - a) * (np.arange(1, n + 1) / n)[:, None])
    return np.concatenate(out)
