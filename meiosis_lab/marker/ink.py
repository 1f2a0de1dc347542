"""The ink a simulated marker leaves: where its nib really touches the sheet (report 4.3.8).

``hold_marker`` puts the scene's free marker between the gripper's pads, held as the arm model's
``marker_tip`` site assumes (axis along the tool's y, nib out), so the simulated writing starts
with the marker in hand. ``InkRecorder`` reads MuJoCo's contacts after each step and keeps the
points where the ``marker_nib`` geom touches the ``sheet`` geom: the ink is what the tip touched,
not what was planned.
"""

from __future__ import annotations

import numpy as np

from ..rotations import rotation_cs

__all__ = ["hold_marker", "InkRecorder"]


def hold_marker(model, data, arm, width: float = 0.018) -> None:
    """Place the scene's marker in the gripper at the present arm pose, the pads on its barrel.

    ``width`` [m] is the barrel's diameter: the fingers are set to it, so the marker does not
    fall while the servo closes on it.

    The marker's frame has +z from nib to cap; in the tool frame the nib points along +y, so the
    marker's rotation is ``R_tool Rx(+90 deg)`` and its ``marker_grasp`` site sits on the tool point.
    """
    import mujoco

    mujoco.mj_kinematics(model, data)
    tool = data.site("tool")
    R_tool = tool.xmat.reshape(3, 3)
    R_marker = R_tool @ rotation_cs(0, 0.0, 1.0)  # Rx(+90 deg), exactly
    grasp_local = model.site_pos[model.site("marker_grasp").id]
    centre = tool.xpos - R_marker @ grasp_local
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, R_marker.ravel())
    for name in ("finger_left", "finger_right"):
        data.qpos[model.joint(name).qposadr[0]] = arm.width_to_finger(width)
    joint = model.joint("marker")
    data.qpos[joint.qposadr[0]:joint.qposadr[0] + 7] = np.concatenate([centre, quat])
    data.qvel[joint.dofadr[0]:joint.dofadr[0] + 6] = 0.0
    mujoco.mj_forward(model, data)


class InkRecorder:
    """Collects where the marker's nib touches the sheet [m], after every step.

    A chisel nib touches the paper along its edge, and MuJoCo reports the contact at the corners
    of the nib's box: ``band`` keeps every contact point (the width of the inked line), ``ink``
    their centre per step (the line's middle, which is what the writing aims at).
    """

    def __init__(self, model, nib: str = "marker_nib", sheet: str = "sheet"):
        self.nib, self.sheet = model.geom(nib).id, model.geom(sheet).id
        self.points: list = []   # ink points on the sheet [m]
        self.centres: list = []  # contact centres [m]
        self.times: list = []    # [s]

    def sample(self, data) -> None:
        """Record the nib's contacts with the sheet in ``data`` (call after each ``mj_step``)."""
        touching = [c.pos.copy() for c in data.contact[:data.ncon]
                    if {c.geom1, c.geom2} == {self.nib, self.sheet}]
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
    """
    points = np.asarray(points, dtype=float)[:, :2]
    segments = [(s[:-1, :2], s[1:, :2]) for s in (np.asarray(s, dtype=float) for s in strokes) if len(s) > 1]
    a = np.concatenate([s[0] for s in segments])
    b = np.concatenate([s[1] for s in segments])
    ab = b - a
    t = np.einsum("nkd,kd->nk", points[:, None, :] - a[None], ab) / np.maximum(np.einsum("kd,kd->k", ab, ab), 1e-300)
    closest = a[None] + np.clip(t, 0.0, 1.0)[..., None] * ab[None]
    return np.linalg.norm(points[:, None, :] - closest, axis=-1).min(axis=1)
