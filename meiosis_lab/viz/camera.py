"""The viewer's camera: placed so that what matters (the arm, a point cloud) fills the view.

meshcat's default camera is a three.js ``PerspectiveCamera`` with a vertical field of view of
75 degrees. ``fit`` keeps a viewing direction (from the front right, above the table) and puts
the camera as close as it can while every given point stays inside the view: for a camera at
``c = t + d b`` (``t`` the point it looks at, ``b`` the unit vector back toward the camera) a
point ``p`` lies at depth ``d - (p - t)·b`` and across the view at ``(p - t)·r`` (right) and
``(p - t)·u`` (up), so it is in the view when

    |(p - t)·r| <= tan(fov_x / 2) (d - (p - t)·b)   and   |(p - t)·u| <= tan(fov_y / 2) (d - (p - t)·b),

with ``tan(fov_x / 2) = aspect tan(fov_y / 2)``. The smallest such ``d`` over all points, divided
by ``fill`` (the share of the half view the farthest point may take), is the distance.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError

__all__ = ["ASPECT", "DIRECTION", "FILL", "FOV", "arm_points", "fit", "place"]

FOV = np.radians(75.0)  # [rad] meshcat's vertical field of view (three.js PerspectiveCamera)
ASPECT = 4 / 3  # width / height of the narrowest view expected (a notebook's is wider)
DIRECTION = np.array([0.75, -0.45, 0.35])  # from the target toward the camera: front right, above
FILL = 0.85  # the farthest point takes this share of the half view
_UP = np.array([0.0, 0.0, 1.0])


def _axes(direction):
    back = np.asarray(direction, dtype=float)
    if back.shape != (3,) or not np.isfinite(back).all() or np.linalg.norm(back[:2]) < 1e-9:
        raise InputError(f"the camera direction must be 3 finite numbers, not vertical, got {back}.")
    back = back / np.linalg.norm(back)
    right = np.cross(-back, _UP)
    right /= np.linalg.norm(right)
    return back, right, np.cross(right, -back)


def fit(points, direction=DIRECTION, fov: float = FOV, aspect: float = ASPECT, fill: float = FILL):
    """The camera position and the point it looks at [m] that frame ``points`` (n, 3) [m].

    Args:
        points: what must be in the view, base frame [m].
        direction: from the look-at point toward the camera (any length).
        fov: vertical field of view [rad].
        aspect: the view's width over its height.
        fill: the share of the half view the farthest point takes, in (0, 1].

    Returns:
        ``(position, look_at)``, each (3,) [m].
    """
    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    if len(pts) == 0 or not np.isfinite(pts).all():
        raise InputError(f"the camera needs finite points (n, 3) [m] to frame, got {len(pts)}.")
    if not 0 < fill <= 1:
        raise InputError(f"fill must be in (0, 1], got {fill}.")
    back, right, up = _axes(direction)
    tan_y = np.tan(fov / 2) * fill
    tan_x = tan_y * aspect
    target = pts.mean(axis=0)
    for _ in range(12):  # centre the points on screen, then the distance again
        rel = pts - target
        across, height, depth = rel @ right, rel @ up, rel @ back
        d = max(np.max(np.abs(across) / tan_x + depth), np.max(np.abs(height) / tan_y + depth))
        x, y = across / (d - depth), height / (d - depth)  # where each point lands [tan]
        target = target + d * (right * (x.max() + x.min()) / 2 + up * (y.max() + y.min()) / 2)
    rel = pts - target
    d = max(np.max(np.abs(rel @ right) / tan_x + rel @ back), np.max(np.abs(rel @ up) / tan_y + rel @ back))
    return target + d * back, target


def arm_points(mj_model, data, bodies) -> np.ndarray:
    """Corners (8 k, 3) [m] of the bounding boxes of the geoms of ``bodies``, at the pose held
    in ``data`` (after ``mj_kinematics``): what the arm occupies on screen."""
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], float)
    out = []
    for g in np.flatnonzero(np.isin(mj_model.geom_bodyid, list(bodies))):
        centre, half = mj_model.geom_aabb[g, :3], mj_model.geom_aabb[g, 3:]
        local = centre + corners * half
        out.append(data.geom_xpos[g] + local @ data.geom_xmat[g].reshape(3, 3).T)
    return np.vstack(out)


def place(node, position, look_at) -> None:
    """Put meshcat's camera at ``position`` [m] (base frame, z up), looking at and orbiting about
    ``look_at`` [m]; ``node(path)`` is the viewer's meshcat node at a path.

    meshcat's orbit controls look at and turn about the origin of the three.js scene, whatever
    the camera's parent frame, so the drawing (``/meshcat``, and meshcat's ``/Axes`` with it) is
    shifted by ``-look_at`` and the camera put at ``position - look_at``, in its y-up frame."""
    target = np.asarray(look_at, dtype=float)
    shift = np.eye(4)
    shift[:3, 3] = -target
    node("/meshcat").set_transform(shift)
    node("/Axes").set_transform(shift)
    node("/Cameras/default").set_transform(np.eye(4))
    x, y, z = np.asarray(position, dtype=float) - target
    node("/Cameras/default/rotated/<object>").set_property("position", [x, z, -y])
