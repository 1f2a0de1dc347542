"""Dynamics speed, measured in one run against Pinocchio and MuJoCo on the same arm (issue 3).

Run: ``.venv/bin/python benchmarks/dynamics.py``. Prints each figure beside its goal; every
reference is measured here, in the same run: Pinocchio's ``crba`` / ``rnea`` on a model built
from the same numbers (``meiosis_lab.dynamics.dynamic_numbers``), MuJoCo's ``mj_fullM`` and
``qfrc_bias`` on the six-dof arm of ``meiosis_lab.open_loop.locked_model``.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
import timeit

import numpy as np

os.environ.setdefault("MUJOCO_GL", "egl")

COLD = """
import time
t0 = time.perf_counter()
from meiosis_lab.kinematics import kinematics_for
from meiosis_lab.dynamics import dynamics_for
kin, dyn = kinematics_for(), dynamics_for()
q = [0.1] * 6
kin.fk_jac(q), dyn.H(q), dyn.bias(q, q), dyn.G(q)
print(time.perf_counter() - t0)
"""


def run(code: str, cache: str) -> float:
    env = dict(os.environ, MEIOSIS_CACHE_DIR=cache)
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    return float(out.stdout.strip().splitlines()[-1])


def best(fn, number: int, repeat: int = 5) -> float:
    """Best time of one call [s] over ``repeat`` rounds of ``number`` calls."""
    return min(timeit.repeat(fn, number=number, repeat=repeat)) / number


def report(name: str, value: float, unit: str, goal: str, ok: bool | None) -> None:
    flag = "" if ok is None else ("ok" if ok else "MISSED")
    print(f"{name:<58} {value:>12.3f} {unit:<8} goal {goal:<14} {flag}")


def pinocchio_model(numbers):
    """The arm as a Pinocchio model, from the numbers the derived equations substitute."""
    import pinocchio as pin

    n = numbers
    joints = (
        pin.JointModelRZ,
        pin.JointModelRX,
        pin.JointModelRX,
        pin.JointModelRY,
        pin.JointModelRX,
        pin.JointModelRY,
    )
    origins = ([0, 0, n["lb"]], [0, 0, n["l1"]], [0, n["l2"], 0], [0, n["l3"], 0], [0, n["l4"], 0], [0, 0, 0])
    model, parent = pin.Model(), 0
    for i, (joint, origin) in enumerate(zip(joints, origins), start=1):
        parent = model.addJoint(parent, joint(), pin.SE3(np.eye(3), np.array(origin, float)), f"joint{i}")
        I = np.array(
            [
                [n[f"Ixx{i}"], n[f"Ixy{i}"], n[f"Ixz{i}"]],
                [n[f"Ixy{i}"], n[f"Iyy{i}"], n[f"Iyz{i}"]],
                [n[f"Ixz{i}"], n[f"Iyz{i}"], n[f"Izz{i}"]],
            ]
        )
        c = np.array([n[f"cx{i}"], n[f"cy{i}"], n[f"cz{i}"]])
        model.appendBodyToJoint(parent, pin.Inertia(n[f"m{i}"], c, I), pin.SE3.Identity())
    model.armature = np.array([n[f"a{i}"] for i in range(1, 7)])
    model.gravity.linear = np.array([0, 0, -n["g"]])
    return model


def main() -> None:
    import mujoco
    import pinocchio as pin

    from meiosis_lab import open_loop
    from meiosis_lab.dynamics import dynamics_for

    dyn = dynamics_for()
    arm = dyn.model
    rng = np.random.default_rng(0)
    N = 10000
    Q = rng.uniform(arm.limits[:, 0], arm.limits[:, 1], size=(N, 6))
    QD = rng.normal(size=(N, 6))
    q, qd = Q[0], QD[0]
    print(
        f"MEIOSIS Lab dynamics benchmark (mujoco {mujoco.__version__}, pinocchio "
        f"{pin.__version__}, batch of {N})\n"
    )

    cold, warm = [], []
    for _ in range(2):  # best of fresh caches (the two cores are shared)
        with tempfile.TemporaryDirectory() as cache:
            cold.append(run(COLD, cache))
            warm += [run(COLD, cache) for _ in range(3)]
    cold, warm = min(cold), min(warm)
    report("cold: derive FK, Jacobian, IK, H, d, G + import, print", cold, "s", "<= 3 s", cold <= 3)
    report("warm: the same from the cache", warm, "s", "<= 0.3 s", warm <= 0.3)

    # -- the references, on the same numbers -----------------------------------------------
    pm = pinocchio_model(dyn.numbers)
    pd = pm.createData()
    zero = np.zeros(6)

    def pin_H(qk):
        M = pin.crba(pm, pd, qk)
        return np.triu(M) + np.triu(M, 1).T

    mm = open_loop.locked_model()
    md = mujoco.MjData(mm)
    M6 = np.zeros((6, 6))

    def mj_H(qk):
        md.qpos[:] = qk
        mujoco.mj_kinematics(mm, md)
        mujoco.mj_comPos(mm, md)
        mujoco.mj_crb(mm, md)
        mujoco.mj_fullM(mm, md, M6)
        return M6

    def mj_bias(qk, qdk):
        md.qpos[:], md.qvel[:] = qk, qdk
        mujoco.mj_kinematics(mm, md)
        mujoco.mj_comPos(mm, md)
        mujoco.mj_comVel(mm, md)
        mujoco.mj_rne(mm, md, 0, md.qfrc_bias)
        return md.qfrc_bias

    H, bias = dyn.H(Q[:200]), dyn.bias(Q[:200], QD[:200])
    err_pin = max(np.abs(H[k] - pin_H(Q[k])).max() for k in range(200))
    err_pin_b = max(np.abs(bias[k] - pin.rnea(pm, pd, Q[k], QD[k], zero)).max() for k in range(200))
    err_mj = max(np.abs(H[k] - mj_H(Q[k])).max() for k in range(200))
    err_mj_b = max(np.abs(bias[k] - mj_bias(Q[k], QD[k])).max() for k in range(200))
    print(
        f"\nagreement over 200 states: H vs Pinocchio {err_pin:.1e}, vs MuJoCo {err_mj:.1e} "
        f"[kg m2]; d+G vs Pinocchio {err_pin_b:.1e}, vs MuJoCo {err_mj_b:.1e} [N m]\n"
    )

    # -- per configuration in a batch --------------------------------------------------------
    t_H = best(lambda: dyn.H(Q), 3) / N * 1e6
    t_b = best(lambda: dyn.bias(Q, QD), 3) / N * 1e6
    t_pin_H = best(lambda: pin.crba(pm, pd, q), 20000) * 1e6
    t_pin_b = best(lambda: pin.rnea(pm, pd, q, qd, zero), 20000) * 1e6
    t_mj_H = best(lambda: mj_H(q), 20000) * 1e6
    t_mj_b = best(lambda: mj_bias(q, qd), 20000) * 1e6
    report("batch H per configuration", t_H, "us", "<= 0.6 us", t_H <= 0.6)
    report("batch d + G per configuration", t_b, "us", "<= 1 us", t_b <= 1.0)
    report("  Pinocchio crba per call (from Python)", t_pin_H, "us", f"ratio {t_pin_H / t_H:.1f}x", None)
    report("  Pinocchio rnea per call (from Python)", t_pin_b, "us", f"ratio {t_pin_b / t_b:.1f}x", None)
    report("  MuJoCo kinematics+comPos+crb+fullM per call", t_mj_H, "us", f"ratio {t_mj_H / t_H:.1f}x", None)
    report("  MuJoCo kinematics+comPos+comVel+rne per call", t_mj_b, "us", f"ratio {t_mj_b / t_b:.1f}x", None)

    # -- one configuration -------------------------------------------------------------------
    t1_H = best(lambda: dyn.H(q), 20000) * 1e6
    t1_b = best(lambda: dyn.bias(q, qd), 20000) * 1e6
    print()
    report("single call H(q)", t1_H, "us", "<= 6 us", t1_H <= 6)
    report("single call d + G", t1_b, "us", "<= 10 us", t1_b <= 10)
    report("  vs Pinocchio crba (ours / theirs)", t1_H / t_pin_H, "x", "", None)
    report("  vs MuJoCo fullM (ours / theirs)", t1_H / t_mj_H, "x", "", None)

    # -- open-loop simulation ----------------------------------------------------------------
    print()
    for integrator in ("semi_implicit", "rk4"):
        t0 = time.perf_counter()
        open_loop.run_derived(arm.home, np.zeros(6), duration=2.0, dt=0.002, integrator=integrator)
        speed = 2.0 / (time.perf_counter() - t0)
        report(
            f"derived simulator ({integrator}), 2 ms step",
            speed,
            "x real",
            ">= 30x",
            speed >= 30 if integrator == "semi_implicit" else None,
        )
    t0 = time.perf_counter()
    open_loop.run_mujoco(arm.home, np.zeros(6), duration=2.0, dt=0.002)
    report(
        "  MuJoCo mj_step loop from Python (implicitfast)",
        2.0 / (time.perf_counter() - t0),
        "x real",
        "",
        None,
    )
    ours, theirs = open_loop.side_by_side(arm.home, np.zeros(6), duration=2.0)
    print(
        f"\nfalling from home for 2 s: derived vs mj_step max |dq| = "
        f"{np.abs(ours.q - theirs.q).max():.1e} rad (same implicitfast scheme, same numbers)"
    )


if __name__ == "__main__":
    main()
