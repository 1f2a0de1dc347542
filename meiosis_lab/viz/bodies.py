"""The arm's bodies in meshcat, posed by MuJoCo's own kinematics.

Each geom is sent once, under its body's path, placed in the body frame (``geometry``); a body
is then posed by its world transform ``T = [xmat xpos; 0 1]`` after ``mj_kinematics``, so every
body, the fingers included, sits exactly where the simulation puts it. The bodies that never
move (the scene's table and sheet) are placed once when they are sent.

A scene's marker (a free body named ``marker``) is posed held in the gripper, as the arm model's
``marker_tip`` site assumes (``T_tool @ marker_in_tool``, as ``marker.ink.hold_marker`` puts it),
or, not held, where the model puts it (``qpos0``: in its stand).
"""

from __future__ import annotations

from collections.abc import Callable, Collection, Mapping
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from ..marker.ink import marker_in_tool

if TYPE_CHECKING:
    import mujoco

    from .geometry import GeomShape

__all__ = ["sort_bodies", "transform", "world_transforms", "send_bodies", "place_marker"]


def sort_bodies(
    mj: mujoco.MjModel, shapes: Mapping[int, list[GeomShape]]
) -> tuple[dict[int, str], list[int], int | None, set[int]]:
    """The drawn bodies (the keys of ``shapes``) sorted by their part in the view.

    Returns:
        ``(paths, moving, marker, arm)``: each body's meshcat path ``{body_id:
        "meiosis/bodies/<name>"}``; the bodies that move (not welded to the world); the
        scene's marker body (a moving body named ``marker``; None: there is none); the arm's
        bodies (those on the ``tool`` site's root), which the camera frames.
    """
    import mujoco

    names = [mujoco.mj_id2name(mj, mujoco.mjtObj.mjOBJ_BODY, b) or f"body{b}" for b in range(mj.nbody)]
    paths = {b: f"meiosis/bodies/{names[b]}" for b in shapes}
    moving = [b for b in shapes if mj.body_weldid[b] != 0]
    marker = mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_BODY, "marker")
    root = mj.body_rootid[mj.site_bodyid[mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_SITE, "tool")]]
    arm = {b for b in shapes if mj.body_rootid[b] == root}
    return paths, moving, marker if marker in moving else None, arm


def transform(p: ArrayLike | None = None, R: ArrayLike | None = None) -> np.ndarray:
    """The 4x4 transform with rotation ``R`` (3, 3) (None: identity) at ``p`` [m] (None: 0)."""
    T = np.eye(4)
    if R is not None:
        T[:3, :3] = np.asarray(R, dtype=float).reshape(3, 3)
    if p is not None:
        T[:3, 3] = np.asarray(p, dtype=float).reshape(3)
    return T


def world_transforms(
    data: mujoco.MjData, bodies: Collection[int], paths: Mapping[int, str]
) -> dict[str, np.ndarray]:
    """``{meshcat path: T}``: each body's world transform (4x4) [m] from ``data`` (after
    ``mj_kinematics``)."""
    return {paths[b]: transform(data.xpos[b], data.xmat[b]) for b in bodies}


def send_bodies(
    node: Callable[[str], Any],
    mj: mujoco.MjModel,
    data: mujoco.MjData,
    shapes: Mapping[int, list[GeomShape]],
    paths: Mapping[int, str],
    moving: Collection[int],
) -> None:
    """Send every geom once, under ``paths[body]/<geom name>`` in the body frame, and place the
    bodies not in ``moving`` at their world pose in ``data`` (after ``mj_kinematics``).

    Args:
        node: ``path -> meshcat node`` (the viewer's ``_node``).
        shapes: ``{body_id: [GeomShape, ...]}`` (``geometry.body_shapes``).
        paths: ``{body_id: "meiosis/bodies/<name>"}``.
    """
    for b, body_shapes in shapes.items():
        for shape in body_shapes:
            geom = node(f"{paths[b]}/{shape.name}")
            geom.set_object(shape.obj)
            geom.set_transform(shape.local)
        if b not in moving:
            node(paths[b]).set_transform(transform(data.xpos[b], data.xmat[b]))


def place_marker(mj: mujoco.MjModel, data: mujoco.MjData, marker: int, held: bool) -> None:
    """Write the free joint of body ``marker`` in ``data.qpos``: held in the gripper (at the
    ``tool`` site's pose in ``data`` times ``marker_in_tool``), else as ``qpos0``."""
    import mujoco

    adr = mj.jnt_qposadr[mj.body_jntadr[marker]]
    if not held:
        data.qpos[adr : adr + 7] = mj.qpos0[adr : adr + 7]
        return
    T = transform(data.site("tool").xpos, data.site("tool").xmat) @ marker_in_tool(mj)
    mujoco.mju_mat2Quat(data.qpos[adr + 3 : adr + 7], T[:3, :3].ravel())
    data.qpos[adr : adr + 3] = T[:3, 3]
