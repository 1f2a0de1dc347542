"""Forward and velocity kinematics of the chain, symbolically (report 5.2, 5.3).

The chain (report 5.2, with its rotation matrices written correctly)::

    T1 = Rz(q1)   T2 = T1 Rx(q2)   T3 = T2 Rx(q3)   T4 = T3 Ry(q4)   T5 = T4 Rx(q5)   T6 = T5 Ry(q6)

    r1 = [0, 0, lb]            r2 = r1 + T1 [0, 0, l1]    r3 = r2 + T2 [0, l2, 0]
    r4 = r3 + T3 [0, l3, 0]    r5 = r4 + T4 [0, l4, 0]    r6 = r5 + T5 [0, l5, 0]

r5 is the wrist centre, where axes 4, 5 and 6 meet; r6 is the tool point.
"""

from __future__ import annotations

import dataclasses

import sympy

from ..chain_table import CHAIN
from ..rotations import rotation_cs, rotx, roty, rotz

__all__ = ["Chain", "chain", "jacobian", "joint_symbols", "length_symbols", "kinematics_program"]

# Joint i turns about this axis of the frame before it, and link i runs along LINKS[i].
# (the chain's structure: meiosis_lab.chain_table, read through CHAIN)
AXES = CHAIN.joint_axes
ROTATIONS = tuple((rotx, roty, rotz)[a] for a in AXES)
LINKS = tuple(tuple(CHAIN.link_vector(i, name)) for i, name in enumerate(CHAIN.lengths))


def joint_symbols():
    """Joint angles ``q1 ... q6`` [rad] as real sympy symbols."""
    return sympy.symbols("q1:7", real=True)


def length_symbols():
    """Link lengths ``l_b, l_1 ... l_5`` [m] as positive sympy symbols, keyed lb, l1, ..."""
    return dict(zip(CHAIN.lengths, sympy.symbols("l_b l_1:6", positive=True)))


def _link(k, lengths):
    return sympy.Matrix([lengths[e] if isinstance(e, str) else e for e in LINKS[k]])


@dataclasses.dataclass
class Chain:
    """The chain's frames, written out in full (for reading and for notebooks).

    Attributes:
        q: joint symbols q1..q6 [rad].
        lengths: length symbols [m], keyed lb, l1, ..., l5.
        T: orientations T1..T6 of the frames in the base frame (report 5.2).
        r: positions r1..r6 [m] (r5 the wrist centre, r6 the tool point).
        axes: each joint's axis in the base frame (a column of the frame before it).
        origins: a point on each joint's axis [m].
    """

    q: tuple
    lengths: dict
    T: list
    r: list
    axes: list
    origins: list


def chain() -> Chain:
    """Build the chain of the report (5.2) with symbols for joints and lengths."""
    q, lengths = joint_symbols(), length_symbols()
    T, axes, origins = [], [], []
    frame, r = sympy.eye(3), [_link(0, lengths)]  # r1 = [0, 0, lb]
    for k in range(6):
        # Joint k+1 sits at r_{k+1} (joint 6 at the wrist centre r5) and turns about an axis
        # of the frame before it; link k+2 runs along the frame after it.
        axes.append(frame[:, AXES[k]])
        origins.append(r[min(k, 4)])
        frame = frame * ROTATIONS[k](q[k])
        T.append(frame)
        if k < 5:
            r.append(r[-1] + frame * _link(k + 1, lengths))
    return Chain(q=q, lengths=lengths, T=T, r=r, axes=axes, origins=origins)


def jacobian(c: Chain | None = None) -> sympy.Matrix:
    """Geometric Jacobian at the tool point, rows ``[v; w]`` in the base frame (report 5.3).

    Column i is ``[a_i x (r6 - o_i); a_i]`` with ``a_i`` joint i's axis and ``o_i`` a point on it.
    """
    from ..checks import as_instance

    c = as_instance("c", c, Chain, "a Chain (symbolic.chain()), or None", allow_none=True) or chain()
    columns = [sympy.Matrix.vstack(a.cross(c.r[5] - o), a) for a, o in zip(c.axes, c.origins)]
    return sympy.Matrix.hstack(*columns)


def length_numbers(numbers) -> dict:
    """``numbers`` as ``{length name: metres}`` for the substitution, checked: a dict whose keys
    are among ``lb, l1 .. l5`` and whose values are finite numbers [m] (None: no numbers)."""
    from ..checks import as_choice, as_instance, as_number

    numbers = (
        as_instance("numbers", numbers, dict, "a dict {'lb': 0.05, 'l1': ...} [m], or None", allow_none=True)
        or {}
    )
    names = tuple(length_symbols())
    return {
        as_choice("a key of numbers", k, names): as_number(
            f"numbers[{k!r}]", v, "a length [m]", -100.0, 100.0
        )
        for k, v in numbers.items()
    }


def kinematics_program(numbers: dict | None = None):
    """The chain as a ``Program``: inputs q1..q6, outputs p (3), R (9, row-major), J (36).

    ``prog.frame_outputs`` lists r1..r6 (18) and T1..T6 (54, row-major) as a second output set.

    Each frame becomes nine small assignments built on the previous frame's, so the printed
    code shares every common subexpression the chain has. ``numbers`` (lengths [m]) are
    substituted as constants when given.
    """
    from ..codegen import Program

    q, lengths = joint_symbols(), length_symbols()
    values = {lengths[k]: sympy.Float(v, 17) for k, v in length_numbers(numbers).items()}
    prog = Program(q)
    frame, axes, origins, frames = sympy.eye(3), [], [], []
    r = [_link(0, lengths).xreplace(values)]
    for k in range(6):
        axes.append(frame[:, AXES[k]])
        origins.append(r[min(k, 4)])
        c, s = prog.let(sympy.cos(q[k]), f"c{k + 1}"), prog.let(sympy.sin(q[k]), f"s{k + 1}")
        frame = prog.let_matrix(frame * _elementary(AXES[k], c, s), f"T{k + 1}")
        frames.append(frame)
        if k < 5:
            link = _link(k + 1, lengths).xreplace(values)
            r.append(prog.let_matrix(r[-1] + frame * link, f"r{k + 2}"))
    tool = r[5]
    jac = []
    for a, o in zip(axes, origins):
        jac.append(prog.let_matrix(a.cross(tool - o), "Jv"))
    outputs = (
        list(tool)
        + list(frame)
        + [jv[i] for i in range(3) for jv in jac]
        + [a[i] for i in range(3) for a in axes]
    )
    # r1..r6 then T1..T6 (row-major), for drawing the arm and for the workspace analyses
    prog.frame_outputs = [e for point in r for e in point] + [e for T in frames for e in T]
    return prog, outputs


def _elementary(axis, c, s):
    """The elementary rotation about ``axis`` from shared cosine and sine symbols."""
    return rotation_cs(axis, c, s)
