"""The viewer's bodies (``viz.bodies``): posed by MuJoCo's kinematics, checked against the kit's
own forward kinematics and the simulation's grip of the marker, without a meshcat server."""

import numpy as np
import pytest

pytest.importorskip("meshcat")
mujoco = pytest.importorskip("mujoco")

from meiosis_lab.kinematics import fk  # noqa: E402
from meiosis_lab.marker.ink import hold_marker  # noqa: E402
from meiosis_lab.model import default_model, load_model, model_path  # noqa: E402
from meiosis_lab.viz import bodies  # noqa: E402
from meiosis_lab.viz.geometry import body_shapes  # noqa: E402


@pytest.fixture(scope="module")
def scene():
    return load_model(model_path("scene.xml"))


def _random_q(model, rng, n):
    lo, hi = model.limits.T
    return rng.uniform(lo, hi, (n, 6))


def test_transform_maps_points_as_rotation_then_translation():
    rng = np.random.default_rng(1)
    for _ in range(5):
        R, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        p, x = rng.normal(size=3), rng.normal(size=3)
        T = bodies.transform(p, R)
        assert T @ np.r_[x, 1.0] == pytest.approx(np.r_[R @ x + p, 1.0])
        assert bodies.transform(p)[:3, :3] == pytest.approx(np.eye(3))
        assert bodies.transform(R=R.ravel())[:3, 3] == pytest.approx(np.zeros(3))


def test_the_tool_body_sits_where_the_kinematics_put_the_tool():
    """The tool's body pose times the site's fixed offset is the kit's own ``fk`` (report 5.2)."""
    model = default_model()
    mj, data = model.mj_model, mujoco.MjData(model.mj_model)
    shapes = body_shapes(mj)
    paths, moving, _, _ = bodies.sort_bodies(mj, shapes)
    site = mj.site("tool")
    body = int(site.bodyid[0])
    local = np.zeros(9)
    mujoco.mju_quat2Mat(local, site.quat)
    offset = bodies.transform(site.pos, local)
    for q in _random_q(model, np.random.default_rng(2), 5):
        data.qpos[model.qpos_ids] = q
        mujoco.mj_kinematics(mj, data)
        T = bodies.world_transforms(data, [body], {body: "tool body"})["tool body"] @ offset
        p, R = fk(q, model=model)
        assert T[:3, 3] == pytest.approx(p, abs=1e-9)
        assert T[:3, :3] == pytest.approx(R, abs=1e-9)
    assert body in moving and set(paths) == set(shapes)


def test_bodies_are_sorted_by_their_part_in_the_view(scene):
    mj = scene.mj_model
    shapes = body_shapes(mj)
    paths, moving, marker, arm = bodies.sort_bodies(mj, shapes)
    assert marker == mj.body("marker").id and marker in moving and marker not in arm
    assert mj.site("tool").bodyid[0] in arm and 0 not in moving  # the world (the table) is still
    assert all(paths[b] == f"meiosis/bodies/{mj.body(b).name}" for b in shapes if mj.body(b).name)
    alone = default_model().mj_model
    assert bodies.sort_bodies(alone, body_shapes(alone))[2] is None  # the arm alone: no marker


class _Recorder:
    """A stand-in for the meshcat tree: it keeps what each path was sent."""

    def __init__(self):
        self.objects, self.transforms = {}, {}

    def __call__(self, path):
        recorder = self

        class Node:
            def set_object(self, obj):
                recorder.objects.setdefault(path, []).append(obj)

            def set_transform(self, T):
                recorder.transforms[path] = T

        return Node()


def test_every_geom_is_sent_once_and_only_still_bodies_are_placed(scene):
    mj, data = scene.mj_model, mujoco.MjData(scene.mj_model)
    mujoco.mj_kinematics(mj, data)
    shapes = body_shapes(mj)
    paths, moving, _, _ = bodies.sort_bodies(mj, shapes)
    node = _Recorder()
    bodies.send_bodies(node, mj, data, shapes, paths, moving)
    sent = {f"{paths[b]}/{s.name}" for b in shapes for s in shapes[b]}
    assert set(node.objects) == sent and all(len(v) == 1 for v in node.objects.values())
    for b in shapes:
        placed = node.transforms.get(paths[b])
        if b in moving:
            assert placed is None
        else:
            assert placed[:3, 3] == pytest.approx(data.xpos[b])
            assert placed[:3, :3] == pytest.approx(data.xmat[b].reshape(3, 3))


def test_the_held_marker_is_where_the_simulation_grips_it(scene):
    mj = scene.mj_model
    ours, reference = mujoco.MjData(mj), mujoco.MjData(mj)
    marker = mj.body("marker").id
    for q in _random_q(scene, np.random.default_rng(4), 4):
        for data in (ours, reference):
            data.qpos[scene.qpos_ids] = q
            mujoco.mj_kinematics(mj, data)
        bodies.place_marker(mj, ours, marker, held=True)
        hold_marker(mj, reference, scene)  # the simulation's own grip: the reference
        for data in (ours, reference):
            mujoco.mj_kinematics(mj, data)
        assert ours.xpos[marker] == pytest.approx(reference.xpos[marker], abs=1e-9)
        assert ours.xmat[marker] == pytest.approx(reference.xmat[marker], abs=1e-9)
    bodies.place_marker(mj, ours, marker, held=False)  # in its stand: as the model puts it
    adr = mj.jnt_qposadr[mj.body_jntadr[marker]]
    assert ours.qpos[adr : adr + 7] == pytest.approx(mj.qpos0[adr : adr + 7])
