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
import dataclasses
import math
import os
import sys
import time

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco
import numpy as np

import meiosis_lab as ml
from meiosis_lab.accuracy import joint_resolution, linear_error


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
        touching = any(
            model.mj_model.geom_bodyid[c.geom1] in arm or model.mj_model.geom_bodyid[c.geom2] in arm
            for c in data.contact[: data.ncon]
        )
        if p[2] >= 0.05 and not touching:
            out.append((q, ml.pose_to_vector(p, R)))
    return out


def _under(mj, body, root) -> bool:
    while body:
        if body == root:
            return True
        body = mj.body_parentid[body]
    return False


@dataclasses.dataclass(frozen=True)
class Landing:
    """Where one ``move_to`` ended: ``outcome`` is "landed", "refused" (``TorqueLimitError``
    before anything moved), "missed" (``ArrivalError``) or "unplanned" (another refusal)."""

    outcome: str
    mm: float = math.nan  # tool-point error [mm]
    deg: float = math.nan  # tool orientation error [deg]
    allowed_mm: float = 1.0  # the bound [mm]
    allowed_deg: float = 1.0  # the bound [deg]
    reason: str = ""  # the refusal's or the miss's message
    moved: float = 0.0  # [rad] how far the joints moved during a refusal

    @property
    def within(self) -> bool:
        """Landed inside the bound, or refused with nothing moved."""
        if self.outcome == "refused":
            return self.moved < 1e-3
        return self.outcome == "landed" and self.mm <= self.allowed_mm and self.deg <= self.allowed_deg


def land(arm, target, emu=None, tick=None) -> Landing:
    """Send ``arm`` home, then ``move_to(target)`` (a pose vector, mm and deg), and judge where
    it ended: against 1 mm and 1 deg on ``SimArm`` (``emu`` None), against one servo tick at
    every joint through the Jacobian plus 0.5 mm on ``RealArm`` over the emulator ``emu``."""
    true_q = (lambda: arm.q) if emu is None else (lambda: np.array(emu.state()["coords"][:6]))
    try:
        arm.home()
    except ml.ArrivalError as exc:  # judged by the next move, not by home
        print(f"  (home missed: {exc})")
    before = true_q()
    try:
        arm.move_to(target)
    except ml.TorqueLimitError as exc:
        return Landing("refused", reason=str(exc), moved=float(np.abs(true_q() - before).max()))
    except ml.ArrivalError as exc:
        return Landing("missed", reason=str(exc))
    except ml.MeiosisError as exc:
        return Landing("unplanned", reason=f"{type(exc).__name__}: {exc}")
    p, R = ml.fk(true_q())
    p_t, R_t = ml.vector_to_pose(target)
    mm = 1e3 * float(np.linalg.norm(p - p_t))
    deg = float(np.degrees(ml.eigen_angle(R, R_t)))
    if emu is None:
        return Landing("landed", mm, deg)
    budget = linear_error(arm.goal, joint_resolution() if tick is None else tick)
    return Landing(
        "landed", mm, deg, 1e3 * budget.position + 0.5, max(1.0, float(np.degrees(budget.orientation)))
    )


def run(kind: str, n: int, seed: int) -> int:
    from meiosis_lab.hardware import EmulatedBus, RealArm

    emu = EmulatedBus().start() if kind == "real" else None
    arm = ml.SimArm(record=False) if emu is None else RealArm(emu.port)
    tick = joint_resolution()  # [rad] one servo tick at each joint
    results, began = [], time.monotonic()
    try:
        for k, (_, target) in enumerate(poses(n, seed)):
            result = land(arm, target, emu, tick)
            results.append(result)
            if not result.within or result.outcome != "landed":
                print(
                    f"pose {k}: {result.outcome}, {result.mm:.3f} mm, {result.deg:.3f} deg: "
                    f"{result.reason[:160]}"
                )
            if emu is not None and "OverloadError" in result.reason:  # a servo shut down: restart it
                arm.restore_torque()
                arm.torque_on()
    finally:
        arm.close()
        if emu is not None:
            emu.stop()
    landed = [r for r in results if r.outcome == "landed"]
    counts = {o: sum(r.outcome == o for r in results) for o in ("landed", "refused", "missed", "unplanned")}
    over = sum(not r.within for r in results)
    e = np.array([(r.mm, r.deg, r.allowed_mm) for r in landed]).reshape(-1, 3)
    line = ", ".join(f"{v} {k}" for k, v in counts.items())
    print(
        f"{kind}: {line} ({counts['refused']} refused before moving, with the torque reason); "
        f"{over} outside the bound; {time.monotonic() - began:.0f} s"
    )
    if len(e):
        print(
            f"error max {e[:, 0].max():.3f} mm, median {np.median(e[:, 0]):.3f} mm, max "
            f"{e[:, 1].max():.3f} deg; bound median {np.median(e[:, 2]):.2f} mm, max "
            f"{e[:, 2].max():.2f} mm"
        )
    if emu is not None and len(e):
        print(
            f"one tick's budget alone over 1 mm at {np.sum(e[:, 2] - 0.5 > 1.0)} of {len(e)} "
            f"poses (largest {e[:, 2].max() - 0.5:.2f} mm)"
        )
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
