"""The tool frame drawn at the gripper: where it points and how its jaws lie (issue 18, 3).

The tool frame of the report (5.2): its **y** axis is the *approach* axis, the way the jaws reach
out and the marker's nib points, drawn as a yellow arrow; its **x** axis is the *jaw* axis, along
which the fingers close, drawn as a thin red bar labelled "jaws". The drawing is one meshcat node,
``meiosis/tool_frame``, placed by the tool's pose ``(p, R) = fk(q)`` [m]; the arrow is built along
the node's own y axis (three.js cylinders are), so the node's transform is the tool frame itself.
"""

from __future__ import annotations

import numpy as np

__all__ = ["ARROW", "PATH", "draw_tool_frame", "tool_transform"]

PATH = "meiosis/tool_frame"
ARROW = 0xF0C000  # the approach arrow's colour (yellow: it reads on the orange arm and blue sky)
JAWS = 0xD02020  # the jaw axis's colour (red, as meshcat draws x)
SHAFT = (0.12, 0.008)  # [m] the arrow's shaft: length, radius
HEAD = (0.05, 0.02)  # [m] the arrow's head: length, radius
BAR = (0.09, 0.0025)  # [m] the jaw bar: length, radius


def _plane(width: float, height: float):
    """A flat rectangle ``width`` x ``height`` [m] (three.js ``PlaneGeometry``, which meshcat
    0.3.2's Python side lacks)."""
    import meshcat.geometry as mg

    class Plane(mg.Geometry):
        def lower(self, object_data):
            return {"uuid": self.uuid, "type": "PlaneGeometry", "width": width, "height": height}

    return Plane()


def _label(text: str):
    """A label plane [m] whose texture is ``text`` (meshcat's ``_text`` canvas texture)."""
    import meshcat.geometry as mg

    texture = mg.GenericTexture({"type": "_text", "text": text, "font_size": 96, "font_face": "sans-serif"})
    return mg.Mesh(_plane(0.06, 0.06), mg.MeshBasicMaterial(map=texture, transparent=True))


def draw_tool_frame(node) -> None:
    """Send the arrow, the jaw bar and its label once under ``node`` (a meshcat node)."""
    import meshcat.geometry as mg
    import meshcat.transformations as tf

    arrow = mg.MeshPhongMaterial(color=ARROW, shininess=60)
    node["approach/shaft"].set_object(mg.Cylinder(SHAFT[0], SHAFT[1]), arrow)
    node["approach/shaft"].set_transform(tf.translation_matrix([0, SHAFT[0] / 2, 0]))
    node["approach/head"].set_object(mg.Cylinder(HEAD[0], radiusTop=0.0, radiusBottom=HEAD[1]), arrow)
    node["approach/head"].set_transform(tf.translation_matrix([0, SHAFT[0] + HEAD[0] / 2, 0]))
    bar = tf.rotation_matrix(np.pi / 2, [0, 0, 1])  # the cylinder's y axis along the frame's x
    node["jaws/bar"].set_object(mg.Cylinder(BAR[0], BAR[1]), mg.MeshPhongMaterial(color=JAWS))
    node["jaws/bar"].set_transform(bar)
    node["jaws/label"].set_object(_label("jaws"))
    node["jaws/label"].set_transform(
        tf.translation_matrix([BAR[0] / 2 + 0.03, 0, 0.01]) @ tf.rotation_matrix(np.pi / 2, [1, 0, 0])
    )


def tool_transform(p, R) -> np.ndarray:
    """The node's 4x4 transform: the tool frame, rotation ``R`` (3, 3) at the tool point ``p`` [m]."""
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = np.asarray(R, dtype=float), np.asarray(p, dtype=float)
    return T
