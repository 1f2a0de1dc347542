"""Kinematics speed, measured in one run against MuJoCo and ikpy on the same chain (issue 2).

Run: ``.venv/bin/python benchmarks/kinematics.py``. Prints each figure beside its goal; every
reference (MuJoCo's mj_kinematics, ikpy's numerical IK) is measured here, in the same run.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
import timeit
import warnings

import numpy as np

os.environ.setdefault("MUJOCO_GL", "egl")

COLD = """
import time
t0 = time.perf_counter()
import sympy
from meiosis_lab.codegen import Program
from meiosis_lab.symbolic import kinematics_program
prog, out = kinematics_program({lengths!r})
namespace = {{}}
exec("from numpy import sin, cos\\n" + prog.emit("fk_jac", out, "numpy"), namespace)
namespace["fk_jac"](*([0.1] * 6))
print(time.perf_counter() - t0)
"""

FIRST_CALL = """
import time
t0 = time.perf_counter()
import meiosis_lab
meiosis_lab.fk([0.1] * 6)
print(time.perf_counter() - t0)
"""


def run(code: str, cache: str) -> float:
    env = dict(os.environ, MEIOSIS_CACHE_DIR=cache)
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    return float(out.stdout.strip().splitlines()[-1])


def best(fn, number: int, repeat: int = 5) -> float:
    """Best time of one call [s] over ``repeat`` rounds of ``number`` calls."""
    return min(timeit.repeat(fn, number=number, repeat=repeat)) / number


def report(name: str, value: float, unit: str, goal: str, ok: bool) -> None:
    print(f"{name:<58} {value:>12.3f} {unit:<8} goal {goal:<14} {'ok' if ok else 'MISSED'}")


def ikpy_chain(arm):
    from ikpy.chain import Chain
    from ikpy.link import OriginLink, URDFLink

    L = arm.lengths
    offsets = [(0, 0, L["lb"]), (0, 0, L["l1"]), (0, L["l2"], 0), (0, L["l3"], 0), (0, L["l4"], 0), (0, 0, 0)]
    axes = [(0, 0, 1), (1, 0, 0), (1, 0, 0), (0, 1, 0), (1, 0, 0), (0, 1, 0)]
    links = [OriginLink()]
    for k, (offset, axis) in enumerate(zip(offsets, axes)):
        links.append(
            URDFLink(
                f"joint{k + 1}",
                np.array(offset, float),
                np.zeros(3),
                rotation=np.array(axis, float),
                bounds=tuple(arm.limits[k]),
            )
        )
    links.append(URDFLink("tool", np.array([0, L["l5"], 0]), np.zeros(3), joint_type="fixed"))
    return Chain(links, active_links_mask=[False] + [True] * 6 + [False])


def main() -> None:
    import mujoco

    import meiosis_lab as ml
    from meiosis_lab.kinematics import kinematics_for

    arm = ml.load_model()
    kin = kinematics_for()
    rng = np.random.default_rng(0)
    print(
        f"MEIOSIS Lab kinematics benchmark, {os.cpu_count()} cores, numpy {np.__version__}, "
        f"mujoco {mujoco.__version__}"
    )

    with tempfile.TemporaryDirectory() as empty:
        cold = min(run(COLD.format(lengths=arm.lengths), empty) for _ in range(3))
    report(
        "cold symbolic FK + Jacobian (import sympy, derive, print, exec)", cold, "s", "<= 0.5 s", cold <= 0.5
    )
    with tempfile.TemporaryDirectory() as cache:
        first = run(FIRST_CALL, cache)
        warm = min(run(FIRST_CALL, cache) for _ in range(3))
    print(f"{'  import meiosis_lab + first fk, empty cache (incl. mujoco, IK)':<58} {first:>12.3f} s")
    print(f"{'  import meiosis_lab + first fk, from the cache':<58} {warm:>12.3f} s")

    n = 100_000
    q = rng.uniform(arm.limits[:, 0], arm.limits[:, 1], size=(n, 6))
    p, R = ml.fk(q)
    t_batch = best(lambda: ml.ik_batch(p, R), number=1, repeat=5)
    rate = n / t_batch
    report("batch IK, all 8 branches + limits (poses/s)", rate / 1e3, "k/s", ">= 500 k/s", rate >= 5e5)

    one_p, one_R = p[3], R[3]
    t_one = best(lambda: ml.ik(one_p, one_R), number=20000)
    report("ik, one pose (all solutions inside the limits)", t_one * 1e6, "us", "<= 10 us", t_one <= 10e-6)

    chain = ikpy_chain(arm)
    targets = rng.uniform(arm.limits[:, 0], arm.limits[:, 1], size=(40, 6))
    errors_ikpy, t_ikpy = [], 0.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for qt in targets:
            pt, Rt = ml.fk(qt)
            start = np.concatenate([[0], np.clip(qt + 0.3, arm.limits[:, 0], arm.limits[:, 1]), [0]])
            t0 = time.perf_counter()
            sol = chain.inverse_kinematics(pt, Rt, orientation_mode="all", initial_position=start)
            t_ikpy += time.perf_counter() - t0
            pq, _ = ml.fk(sol[1:7])
            errors_ikpy.append(np.linalg.norm(pq - pt))
    t_ikpy /= len(targets)
    errors_ours = [np.linalg.norm(ml.fk(ml.ik_nearest(*ml.fk(qt), qt))[0] - ml.fk(qt)[0]) for qt in targets]
    ratio = t_ikpy / t_one
    report("ik speed-up over ikpy (same chain, same targets)", ratio, "x", ">= 500 x", ratio >= 500)
    print(
        f"{'  ikpy: time per pose, median position error':<58} {t_ikpy * 1e3:>9.2f} ms, "
        f"{np.median(errors_ikpy) * 1e3:.3g} mm (max {np.max(errors_ikpy) * 1e3:.3g} mm)"
    )
    print(
        f"{'  ours: median position error':<58} {np.median(errors_ours) * 1e3:>12.3g} mm "
        f"(max {np.max(errors_ours) * 1e3:.3g} mm)"
    )

    t_fk = best(lambda: ml.fk(q), number=1, repeat=5) / n
    model, data = arm.mj_model, mujoco.MjData(arm.mj_model)
    qs = q[:2000]

    def mujoco_loop():
        for qi in qs:
            data.qpos[arm.qpos_ids] = qi
            mujoco.mj_kinematics(model, data)

    t_mj = best(mujoco_loop, number=1, repeat=5) / len(qs)
    report("batch FK per configuration (us)", t_fk * 1e6, "us", "< mj_kinematics", t_fk < t_mj)
    print(
        f"{'  MuJoCo mj_kinematics in a loop, per configuration':<58} {t_mj * 1e6:>12.3f} us "
        f"(ratio {t_mj / t_fk:.1f}x)"
    )
    t_fkj = best(lambda: kin.fk_jac(q), number=1, repeat=3) / n
    print(f"{'  batch FK + Jacobian per configuration':<58} {t_fkj * 1e6:>12.3f} us")


if __name__ == "__main__":
    main()
