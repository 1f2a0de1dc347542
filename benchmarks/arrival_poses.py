"""Where ``move_to`` lands, at random poses inside the holdable workspace (report 4.3.3).

``sim``: ``SimArm()`` with its defaults; each pose is refused before moving
(``TorqueLimitError``) or judged against 1 mm and 1 deg. ``real``: ``RealArm`` over the emulated
bus, judged from the emulator's true joint angles against what one servo tick allows there
(``accuracy.linear_error`` with one tick at every joint, through the Jacobian) plus 0.5 mm.
Poses are drawn uniformly in the joint limits, kept if the tool is 5 cm or more above the
table and the arm touches nothing there; every move starts from ``home``.

    python benchmarks/arrival_poses.py sim|real [--n 50] [--seed 1]
"""

from __future__ import annotations

import argparse
import os
import sys
import time

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

import meiosis_lab as ml  # noqa: E402
from meiosis_lab.accuracy import joint_resolution, linear_error  # noqa: E402


def poses(n: int, seed: int):
    """``n`` (q, pose vector) pairs: joints inside the limits, no contact, tool 5 cm up."""
    model = ml.load_model(ml.model.model_path("scene.xml"))
    data = mujoco.MjData(model.mj_model)
    mujoco.mj_resetDataKeyframe(model.mj_model, data, model.mj_model.key("home").id)
    root = model.mj_model.body("link1").id
    arm = {b for b in range(model.mj_model.nbody) if _under(model.mj_model, b, root)}
    rng, out = np.random.default_rng(seed), []
    while len(out) < n:
        q = rng.uniform(*model.limits.T)
        p, R = ml.fk(q)
        data.qpos[model.qpos_ids] = q
        mujoco.mj_forward(model.mj_model, data)
        touching = any(model.mj_model.geom_bodyid[c.geom1] in arm
                       or model.mj_model.geom_bodyid[c.geom2] in arm
                       for c in data.contact[:data.ncon])
        if p[2] >= 0.05 and not touching:
            out.append((q, ml.pose_to_vector(p, R)))
    return out


def _under(mj, body, root) -> bool:
    while body:
        if body == root:
            return True
        body = mj.body_parentid[body]
    return False


def run(kind: str, n: int, seed: int) -> int:
    from meiosis_lab.hardware import EmulatedBus, RealArm

    emu = EmulatedBus().start() if kind == "real" else None
    arm = ml.SimArm(record=False) if emu is None else RealArm(emu.port)
    tick = joint_resolution()  # [rad] one servo tick at each joint
    landed, refused, over, began = [], 0, 0, time.monotonic()
    try:
        for _q, target in poses(n, seed):
            try:
                arm.home()
                arm.move_to(target)
            except ml.TorqueLimitError:
                refused += 1
                continue
            true = arm.q if emu is None else np.array(emu.state()["coords"][:6])
            p, R = ml.fk(true)
            p_t, R_t = ml.vector_to_pose(target)
            mm = 1e3 * np.linalg.norm(p - p_t)
            deg = np.degrees(ml.eigen_angle(R, R_t))
            budget = linear_error(arm.goal, tick)  # one tick at every joint, through J
            allowed = 1.0 if emu is None else 1e3 * budget.position + 0.5
            allowed_deg = 1.0 if emu is None else max(1.0, np.degrees(budget.orientation))
            landed.append((mm, deg, allowed))
            over += mm > allowed or deg > allowed_deg
    finally:
        arm.close()
        if emu is not None:
            emu.stop()
    e = np.array(landed)
    print(f"{kind}: {len(e)} landed, {refused} refused (torque), {over} outside the bound; "
          f"error max {e[:, 0].max():.3f} mm, median {np.median(e[:, 0]):.3f} mm, max "
          f"{e[:, 1].max():.3f} deg; bound median {np.median(e[:, 2]):.2f} mm, max "
          f"{e[:, 2].max():.2f} mm; {time.monotonic() - began:.0f} s")
    if emu is not None:
        print(f"one tick's budget alone over 1 mm at {np.sum(e[:, 2] - 0.5 > 1.0)} of {len(e)} "
              f"poses (largest {e[:, 2].max() - 0.5:.2f} mm)")
    return 0 if over == 0 else 1


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("kind", choices=("sim", "real"))
    parser.add_argument("--n", type=int, default=50)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args(argv)
    return run(args.kind, args.n, args.seed)


if __name__ == "__main__":
    sys.exit(main())
