"""The MuJoCo model's own geoms as meshcat objects, one group per body.

Each geom becomes a meshcat object under its body's path, placed once in the body frame by
``geom_pos`` / ``geom_quat``; afterwards only the bodies' world transforms change. Every
primitive MuJoCo draws is covered (plane, sphere, capsule, ellipsoid, cylinder, box) and meshes,
with the colour MuJoCo renders (the material's rgba when the geom has a material).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Collection
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import mujoco

__all__ = [
    "GeomShape",
    "points_material",
    "body_shapes",
    "capsule_mesh",
    "floor_grid",
    "meshcat_object",
    "VISIBLE_GROUPS",
]

VISIBLE_GROUPS = (0, 1, 2)  # MuJoCo's default visible geom groups; collision geoms sit in 3
_PLANE_HALF = 1.0  # [m] half size drawn for an infinite plane
_PLANE_THICK = 1e-4  # [m] half thickness drawn for a plane
_RX90 = np.array([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1.0]])  # three.js y -> z


@dataclasses.dataclass(frozen=True)
class GeomShape:
    """One drawable geom: its meshcat object and its pose in the body frame.

    Attributes:
        geom_id: index into the MuJoCo model's geoms.
        name: path element under the body (the geom's name, or ``geom<id>``).
        obj: the meshcat ``Object`` (geometry and material).
        local: 4x4 transform of the object in the body frame [m].
    """

    geom_id: int
    name: str
    obj: object
    local: np.ndarray


def _quat_matrix(quat) -> np.ndarray:
    import mujoco

    R = np.empty(9)
    mujoco.mju_quat2Mat(R, np.asarray(quat, dtype=float))
    return R.reshape(3, 3)


def capsule_mesh(radius: float, half_length: float, n: int = 24, rings: int = 8):
    """Vertices (k, 3) [m] and triangles (m, 3) of a capsule along z: a cylinder of half length
    ``half_length`` [m] capped by hemispheres of ``radius`` [m]."""
    phis = np.concatenate([np.linspace(-np.pi / 2, 0, rings + 1), np.linspace(0, np.pi / 2, rings + 1)])
    offsets = np.r_[np.full(rings + 1, -half_length), np.full(rings + 1, half_length)]
    theta = np.linspace(0, 2 * np.pi, n, endpoint=False)
    rings_xyz = [
        np.c_[
            radius * np.cos(phi) * np.cos(theta),
            radius * np.cos(phi) * np.sin(theta),
            np.full(n, radius * np.sin(phi) + dz),
        ]
        for phi, dz in zip(phis, offsets)
    ]
    verts = np.vstack(rings_xyz)
    faces = []
    for r in range(len(phis) - 1):
        a, b = r * n, (r + 1) * n
        for i in range(n):
            j = (i + 1) % n
            faces += [(a + i, a + j, b + j), (a + i, b + j, b + i)]
    return verts, np.array(faces)


def _geometry(model, g):
    import meshcat.geometry as mg
    import mujoco

    kind, size = mujoco.mjtGeom(model.geom_type[g]), model.geom_size[g]
    if kind == mujoco.mjtGeom.mjGEOM_BOX:
        return mg.Box(2 * size), np.eye(4)
    if kind == mujoco.mjtGeom.mjGEOM_SPHERE:
        return mg.Sphere(size[0]), np.eye(4)
    if kind == mujoco.mjtGeom.mjGEOM_ELLIPSOID:
        return mg.Ellipsoid(size), np.eye(4)
    if kind == mujoco.mjtGeom.mjGEOM_CYLINDER:
        return mg.Cylinder(2 * size[1], size[0]), _RX90
    if kind == mujoco.mjtGeom.mjGEOM_CAPSULE:
        return mg.TriangularMeshGeometry(*capsule_mesh(size[0], size[1])), np.eye(4)
    if kind == mujoco.mjtGeom.mjGEOM_PLANE:
        half = [s if s > 0 else _PLANE_HALF for s in size[:2]]
        return mg.Box([2 * half[0], 2 * half[1], 2 * _PLANE_THICK]), np.eye(4)
    if kind == mujoco.mjtGeom.mjGEOM_MESH:
        m = model.geom_dataid[g]
        v0, nv = model.mesh_vertadr[m], model.mesh_vertnum[m]
        f0, nf = model.mesh_faceadr[m], model.mesh_facenum[m]
        mesh = mg.TriangularMeshGeometry(model.mesh_vert[v0 : v0 + nv], model.mesh_face[f0 : f0 + nf])
        return mesh, np.eye(4)
    return None, None  # height fields and SDFs are not drawn


def _rgba(model, g) -> np.ndarray:
    """The colour MuJoCo draws: the material's rgba (times its texture's mean colour), else the
    geom's rgba."""
    mat = model.geom_matid[g]
    if mat < 0:
        return model.geom_rgba[g]
    rgba = model.mat_rgba[mat].astype(float)
    texid = np.atleast_1d(model.mat_texid[mat])
    tex = texid[1] if texid.size > 1 else texid[0]  # mjTEXROLE_RGB in MuJoCo >= 3.2
    if tex >= 0:
        n, adr = model.tex_nchannel[tex], model.tex_adr[tex]
        texels = model.tex_data[adr : adr + model.tex_height[tex] * model.tex_width[tex] * n]
        rgba[:3] *= texels.reshape(-1, n)[:, :3].mean(axis=0) / 255.0
    return rgba


def meshcat_object(model, g):
    """The meshcat ``Object`` and its 4x4 offset for geom ``g``, or ``(None, None)``."""
    import meshcat.geometry as mg

    geometry, fix = _geometry(model, g)
    if geometry is None:
        return None, None
    r, gr, b, a = (float(c) for c in _rgba(model, g))
    color = (int(round(r * 255)) << 16) | (int(round(gr * 255)) << 8) | int(round(b * 255))
    material = mg.MeshPhongMaterial(color=color, opacity=a, shininess=30)
    return mg.Mesh(geometry, material), fix


def body_shapes(
    model: mujoco.MjModel, groups: Collection[int] = VISIBLE_GROUPS
) -> dict[int, list[GeomShape]]:
    """Drawable geoms of each body: ``{body_id: [GeomShape, ...]}``, only geoms whose group is
    in ``groups`` and whose alpha is not zero."""
    import mujoco

    shapes: dict[int, list[GeomShape]] = {}
    for g in range(model.ngeom):
        if model.geom_group[g] not in groups or _rgba(model, g)[3] == 0:
            continue
        obj, fix = meshcat_object(model, g)
        if obj is None:
            continue
        local = np.eye(4)
        local[:3, :3] = _quat_matrix(model.geom_quat[g])
        local[:3, 3] = model.geom_pos[g]
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g) or f"geom{g}"
        shapes.setdefault(int(model.geom_bodyid[g]), []).append(GeomShape(g, name, obj, local @ fix))
    return shapes


def floor_grid(half: float = 0.6, step: float = 0.1, color: int = 0x8090A0):
    """A grid of lines on the floor, z = 0, ``half`` [m] each way from the base, every ``step``
    [m]: meshcat ``LineSegments``."""
    import meshcat.geometry as mg

    ticks = np.arange(-half, half + step / 2, step)
    ends = []
    for t in ticks:
        ends += [(t, -half, 0), (t, half, 0), (-half, t, 0), (half, t, 0)]
    points = np.array(ends, dtype=np.float32).T
    return mg.LineSegments(mg.PointsGeometry(points), mg.LineBasicMaterial(color=color))


def points_material(size: float = 0.005, opacity: float = 1.0):
    """A three.js ``PointsMaterial`` of points ``size`` [m] across that can be see-through
    (``opacity`` 0 invisible ... 1 solid; meshcat's own has no opacity). Translucent points do
    not write depth, so what lies behind them (the arm inside a workspace cloud) still draws."""
    import meshcat.geometry as mg

    class _Translucent(mg.PointsMaterial):
        def lower(self, object_data):
            data = super().lower(object_data)
            data.update(transparent=opacity < 1, opacity=float(opacity), depthWrite=opacity >= 1)
            return data

    return _Translucent(size=size)
