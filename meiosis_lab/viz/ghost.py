"""The goal as a ghost: a translucent copy of the arm's moving bodies (issue 14, item 2).

When the pendant drives a live arm the view shows the *measured* arm; where the goal differs, a
translucent white copy of the moving bodies stands at the goal, under ``meiosis/ghost``, posed by
the same world transforms as the arm itself (``Viewer.body_transforms``).
"""

from __future__ import annotations

__all__ = ["GHOST", "OPACITY", "draw_ghost"]

GHOST = "meiosis/ghost"
OPACITY = 0.35  # how solid the ghost is drawn (0 invisible, 1 solid)


def draw_ghost(vis, shapes: dict, paths: dict, moving) -> None:
    """Send one translucent copy of each moving body's geoms under ``GHOST``.

    Args:
        vis: the meshcat ``Visualizer``.
        shapes: ``{body_id: [GeomShape, ...]}`` from ``geometry.body_shapes``.
        paths: ``{body_id: "meiosis/bodies/<name>"}``.
        moving: the body ids that move with the joints.
    """
    import meshcat.geometry as mg

    material = mg.MeshPhongMaterial(color=0xFFFFFF, opacity=OPACITY, transparent=True)
    for b in moving:
        for shape in shapes[b]:
            node = vis[ghost_path(paths[b]) + "/" + shape.name]
            node.set_object(mg.Mesh(shape.obj.geometry, material))
            node.set_transform(shape.local)
    vis[GHOST].set_property("visible", False)


def ghost_path(body_path: str) -> str:
    """The ghost's node for a body's path ``meiosis/bodies/<name>``."""
    return GHOST + body_path[len("meiosis") :]
