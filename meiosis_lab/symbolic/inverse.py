"""Closed-form inverse kinematics by kinematic decoupling at the wrist centre (report 5.4).

Derived again for this chain, not copied: the report's formulas assume the other sign of
sin(q5) and a zero pose along x, and this arm has q3 < 0 and q5 < 0 inside its limits.

1. Wrist centre. ``r6 = r5 + T5 [0, l5, 0]`` and ``T6 = T5 Ry(q6)`` leaves the y column alone,
   so ``r5 = p - l5 R[:, 1]``.
2. Shoulder. ``r5 - r2 = Rz(q1) [0, rho, s]`` with ``rho = l2 cos q2 + L cos(q2 + q3)``,
   ``s = l2 sin q2 + L sin(q2 + q3)``, ``L = l3 + l4``; so ``q1 = atan2(-sigma1 x_c, sigma1 y_c)``
   and ``rho = sigma1 sqrt(x_c^2 + y_c^2)`` for the shoulder branch sigma1 = +-1.
3. Elbow, by the law of cosines: ``D = (rho^2 + s^2 - l2^2 - L^2) / (2 l2 L) = cos q3``,
   ``q3 = atan2(sigma3 sqrt(1 - D^2), D)``, ``q2 = atan2(s, rho) - atan2(L sin q3, l2 + L cos q3)``.
4. Wrist. ``T3 = Rz(q1) Rx(q2 + q3)`` and ``T3^T R = Ry(q4) Rx(q5) Ry(q6) = W``, whose entries
   read off ``W[1,1] = cos q5``, ``W[0,1] = sin q4 sin q5``, ``W[2,1] = cos q4 sin q5``:
   ``q5 = atan2(sigma5 sqrt(W01^2 + W21^2), W11)``, ``q4 = atan2(sigma5 W01, sigma5 W21)``,
   and q6 from the first row of ``Ry(q4)^T W = Rx(q5) Ry(q6)``, whose row 0 is
   ``[cos q6, 0, sin q6]``: ``q6 = atan2(c4 W02 - s4 W22, c4 W00 - s4 W20)``. This last form
   stays exact at the wrist singularity (sin q5 = 0), where q4 is free.
"""

from __future__ import annotations

import dataclasses
import math

import sympy

from ..rotations import rotation_cs, rotx, roty, rotz
from .chain import joint_symbols, length_symbols

__all__ = ["InverseKinematics", "inverse_kinematics", "ik_program", "wrist_matrix", "pose_symbols"]


def pose_symbols():
    """The target: tool point ``p = (p_x, p_y, p_z)`` [m] and rotation entries ``r_ij``."""
    p = sympy.symbols("p_x p_y p_z", real=True)
    R = sympy.Matrix(3, 3, sympy.symbols("r_11:14 r_21:24 r_31:34", real=True))
    return p, R


def wrist_matrix():
    """``W = Ry(q4) Rx(q5) Ry(q6)``, the wrist's rotation that ``T3^T R`` must equal."""
    q = joint_symbols()
    return roty(q[3]) * rotx(q[4]) * roty(q[5])


@dataclasses.dataclass
class InverseKinematics:
    """The inverse's formulas, symbolic, for reading (report 5.4, derived again).

    Attributes:
        wrist_centre: r5 [m] from the target (3-vector).
        q: the six joint angles [rad] in terms of the target, the lengths and the branches.
        D: cos q3 from the law of cosines.
        T3tR: ``T3^T R`` in terms of q1, q2 + q3 and the target's rotation.
        W: ``Ry(q4) Rx(q5) Ry(q6)``, which ``T3^T R`` equals.
        branches: the signs (shoulder, elbow, wrist), each +1 or -1.
    """

    wrist_centre: sympy.Matrix
    q: list
    D: sympy.Expr
    T3tR: sympy.Matrix
    W: sympy.Matrix
    branches: tuple


def inverse_kinematics() -> InverseKinematics:
    """The closed-form inverse with symbols for target, lengths and branches."""
    prog, outputs = ik_program()
    q_sym = joint_symbols()
    p, R = pose_symbols()
    # Read the formulas back out of the program, substituting its assignments in order.
    values: dict = {}
    for symbol, expr in prog.assignments:
        values[symbol] = expr.xreplace(values)
    q = [o.xreplace(values) for o in outputs[:6]]
    lengths = length_symbols()
    centre = sympy.Matrix(p) - lengths["l5"] * R[:, 1]
    T3 = rotz(q_sym[0]) * rotx(q_sym[1] + q_sym[2])
    return InverseKinematics(
        wrist_centre=centre,
        q=q,
        D=outputs[6].xreplace(values),
        T3tR=T3.T * R,
        W=wrist_matrix(),
        branches=tuple(prog.branches),
    )


def ik_program(numbers: dict | None = None, limits=None, tol: float = 1e-9):
    """The inverse as a ``Program`` with shoulder, elbow and wrist branches.

    Inputs ``p_x, p_y, p_z`` [m] and ``r_11 ... r_33``; per branch the outputs are
    ``q1 ... q6`` [rad] and ``D`` (cos q3 before clipping: |D| > 1 means out of reach).
    With ``limits`` ((6, 2) rad) each angle is wrapped by whole turns into
    ``[lower - tol, lower - tol + 2 pi)`` and a seventh output ``ok`` says the branch exists
    (|D| <= 1 + tol) and lies inside every limit (to ``tol`` rad).
    """
    from ..checks import as_array, as_number
    from ..codegen import Program
    from .chain import length_numbers

    lengths = length_symbols()
    subs = {lengths[k]: sympy.Float(v, 17) for k, v in length_numbers(numbers).items()}
    tol = as_number("tol", tol, "a tolerance [rad]", 0.0, 0.1)
    if limits is not None:
        limits = as_array("limits", limits, (6, 2), "joint limits [rad]", largest=100.0)
    lb, l1, l2, l3, l4, l5 = (lengths[k].xreplace(subs) for k in ("lb", "l1", "l2", "l3", "l4", "l5"))
    p, R = pose_symbols()
    prog = Program(list(p) + list(R))
    s1, s3, s5 = prog.branch("sigma_1"), prog.branch("sigma_3"), prog.branch("sigma_5")
    L = l3 + l4
    clip = sympy.Function("clip_unit")
    xc = prog.let(p[0] - l5 * R[0, 1], "xc")
    yc = prog.let(p[1] - l5 * R[1, 1], "yc")
    zc = prog.let(p[2] - l5 * R[2, 1] - (lb + l1), "zc")
    q, checked = [], []

    def joint(expr, name):
        """Let q_i; with limits, wrap it by whole turns into [lower - tol, lower - tol + 2 pi)."""
        raw = prog.let(expr, name)
        if limits is None:
            q.append(raw)
            return raw
        lo, hi = float(limits[len(q)][0]) - tol, float(limits[len(q)][1]) + tol
        if _within_pi(expr) and lo <= -math.pi and hi >= math.pi:
            q.append(raw)  # atan2 lies in [-pi, pi]: already inside these limits
            return raw
        low, turn = sympy.Float(lo, 17), sympy.Float(TAU, 17)
        q.append(prog.let(raw - turn * sympy.floor((raw - low) / turn), f"w{len(q) + 1}"))
        if hi - lo < TAU:
            checked.append((q[-1], sympy.Float(hi, 17)))
        return raw

    q1 = joint(sympy.atan2(-s1 * xc, s1 * yc), "q1")
    radial2 = prog.let(xc**2 + yc**2, "rr")
    rho = s1 * prog.let(sympy.sqrt(radial2), "rho")
    D = prog.let((radial2 + zc**2 - l2**2 - L**2) / (2 * l2 * L), "D")
    Dc = prog.let(clip(D), "Dc")
    shoulder = prog.let(sympy.atan2(zc, rho), "a2")
    sin3 = s3 * prog.let(sympy.sqrt(1 - Dc**2), "sin3")
    elbow = prog.let(sympy.atan2(L * sin3, l2 + L * Dc), "b2")
    q2 = joint(shoulder - elbow, "q2")
    q3 = joint(sympy.atan2(sin3, Dc), "q3")
    reach = sympy.Abs(D) <= sympy.Float(1 + tol, 17)
    if limits is not None:
        prog.guard(sympy.And(reach, *[w <= hi for w, hi in checked]))
    c1, sn1 = prog.let(sympy.cos(q1), "c1"), prog.let(sympy.sin(q1), "sn1")
    c23, s23 = prog.let(sympy.cos(q2 + q3), "c23"), prog.let(sympy.sin(q2 + q3), "s23")
    A = prog.let_matrix(_rz(c1, sn1).T * R, "A")  # Rz(q1)^T R
    W = _rx(c23, s23).T * A  # Rx(q23)^T Rz(q1)^T R = T3^T R
    W = {
        (i, j): prog.let(W[i, j], f"W{i}{j}")
        for (i, j) in [(0, 0), (0, 1), (0, 2), (1, 1), (2, 0), (2, 1), (2, 2)]
    }
    h5 = prog.let(sympy.sqrt(W[0, 1] ** 2 + W[2, 1] ** 2), "h5")
    # cos q4 = sigma5 W21 / h5 and sin q4 = sigma5 W01 / h5; the positive 1/h5 cancels in atan2.
    # At the wrist singularity (h5 = 0 exactly) q4 is free: take q4 = 0, so Ry(q6) row 0 = W row 0.
    regular = h5 > 0
    joint(sympy.Piecewise((sympy.atan2(s5 * W[0, 1], s5 * W[2, 1]), regular), (0, True)), "q4")
    joint(sympy.atan2(s5 * h5, W[1, 1]), "q5")
    joint(
        sympy.Piecewise(
            (
                sympy.atan2(
                    s5 * (W[2, 1] * W[0, 2] - W[0, 1] * W[2, 2]), s5 * (W[2, 1] * W[0, 0] - W[0, 1] * W[2, 0])
                ),
                regular,
            ),
            (sympy.atan2(W[0, 2], W[0, 0]), True),
        ),
        "q6",
    )
    if limits is None:
        return prog, q + [D]
    within = sympy.And(reach, *[w <= hi for w, hi in checked])
    return prog, q + [D, within]


def _within_pi(expr) -> bool:
    """True for an atan2 (or a Piecewise of atan2 and 0): its value lies in [-pi, pi]."""
    if isinstance(expr, sympy.Piecewise):
        return all(_within_pi(e) or e == 0 for e, _ in expr.args)
    return isinstance(expr, sympy.atan2)


def _rz(c, s):
    return rotation_cs(2, c, s)


def _rx(c, s):
    return rotation_cs(0, c, s)


TAU = 2 * math.pi
