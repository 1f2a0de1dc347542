"""MJCF geoms to meshcat objects: every primitive and meshes, colours, body-frame offsets."""

import mujoco
import numpy as np
import pytest

pytest.importorskip("meshcat")

from meiosis_lab.viz.geometry import body_shapes, capsule_mesh

EVERY_KIND = """
<mujoco>
  <asset>
    <material name="red" rgba="1 0 0 1"/>
    <mesh name="tetra" vertex="0 0 0  0.1 0 0  0 0.1 0  0 0 0.1"/>
  </asset>
  <worldbody>
    <geom name="floor" type="plane" size="0 0 0.1" rgba="0.2 0.2 0.2 1"/>
    <body name="b" pos="0.1 0.2 0.3">
      <geom name="sphere" type="sphere" size="0.01" material="red"/>
      <geom name="capsule" type="capsule" size="0.01 0.03" pos="0.1 0 0"/>
      <geom name="ellipsoid" type="ellipsoid" size="0.01 0.02 0.03" rgba="0 1 0 0.5"/>
      <geom name="cylinder" type="cylinder" size="0.01 0.04" euler="0 90 0"/>
      <geom name="box" type="box" size="0.01 0.02 0.03"/>
      <geom name="mesh" type="mesh" mesh="tetra"/>
      <geom name="hidden" type="box" size="0.01 0.01 0.01" group="3"/>
    </body>
  </worldbody>
</mujoco>
"""


@pytest.fixture(scope="module")
def model():
    return mujoco.MjModel.from_xml_string(EVERY_KIND)


def lowered(shape):
    return shape.obj.lower()


def test_every_kind_is_drawn_with_its_colour(model):
    shapes = body_shapes(model)
    names = {s.name for group in shapes.values() for s in group}
    assert names == {"floor", "sphere", "capsule", "ellipsoid", "cylinder", "box", "mesh"}
    by_name = {s.name: s for group in shapes.values() for s in group}
    assert lowered(by_name["sphere"])["materials"][0]["color"] == 0xFF0000  # the material's rgba
    ell = lowered(by_name["ellipsoid"])["materials"][0]
    assert ell["color"] == 0x00FF00 and ell["opacity"] == 0.5 and ell["transparent"]
    assert lowered(by_name["box"])["geometries"][0]["width"] == pytest.approx(0.02)


def test_cylinders_stand_on_mujocos_z_axis(model):
    """three.js cylinders run along y; the offset must turn y onto the geom's z axis."""
    by_name = {s.name: s for group in body_shapes(model).values() for s in group}
    cyl = by_name["cylinder"]
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    g = model.geom("cylinder").id
    geom_z = data.geom_xmat[g].reshape(3, 3)[:, 2]
    b = model.geom_bodyid[g]
    world = data.xmat[b].reshape(3, 3) @ cyl.local[:3, :3]
    np.testing.assert_allclose(world[:, 1], geom_z, atol=1e-12)  # three.js y = MuJoCo z
    np.testing.assert_allclose(
        data.xpos[b] + data.xmat[b].reshape(3, 3) @ cyl.local[:3, 3], data.geom_xpos[g], atol=1e-12
    )


def test_capsule_mesh_is_a_capsule():
    r, h = 0.01, 0.03
    verts, faces = capsule_mesh(r, h)
    assert faces.max() < len(verts)
    z = np.clip(np.abs(verts[:, 2]) - h, 0, None)  # distance past the cylinder part
    np.testing.assert_allclose(np.hypot(np.hypot(verts[:, 0], verts[:, 1]), z), r, atol=1e-12)
    assert verts[:, 2].max() == pytest.approx(h + r)


def test_the_arm_has_every_visual_geom(arm):
    model = arm.mj_model
    shapes = body_shapes(model)
    visual = [g for g in range(model.ngeom) if model.geom_group[g] in (0, 1, 2)]
    assert sum(len(v) for v in shapes.values()) == len(visual)
    assert model.body("finger_left").id in shapes and model.body("finger_right").id in shapes
