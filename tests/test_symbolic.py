"""The symbolic chain and inverse: the report's forms (5.2, 5.4), corrected and proven."""

import numpy as np
import sympy

import meiosis_lab as ml
from meiosis_lab import symbolic
from tests.conftest import random_q


def _numeric(expr, chain, arm, q):
    values = dict(zip(chain.q, q))
    values.update({chain.lengths[k]: v for k, v in arm.lengths.items()})
    return np.array(expr.subs(values).evalf(), dtype=float)


def test_symbolic_chain_equals_the_numeric_code(arm, rng):
    chain = symbolic.chain()
    J = symbolic.jacobian(chain)
    for q in random_q(arm, rng, 3):
        p, R = ml.fk(q)
        np.testing.assert_allclose(_numeric(chain.r[5], chain, arm, q).ravel(), p, atol=1e-12)
        np.testing.assert_allclose(_numeric(chain.T[5], chain, arm, q), R, atol=1e-12)
        np.testing.assert_allclose(_numeric(J, chain, arm, q), ml.jacobian(q), atol=1e-12)


def test_link_positions_have_the_reports_form():
    c = symbolic.chain()
    q1, q2, q3 = c.q[:3]
    lb, l1, l2, l3 = (c.lengths[k] for k in ("lb", "l1", "l2", "l3"))
    # r3 of the report, with its slip corrected: y is l2 cos(q1) cos(q2) (printed as "l2 c_12").
    r3 = sympy.Matrix(
        [
            -l2 * sympy.cos(q2) * sympy.sin(q1),
            l2 * sympy.cos(q1) * sympy.cos(q2),
            lb + l1 + l2 * sympy.sin(q2),
        ]
    )
    assert sympy.simplify(c.r[2] - r3) == sympy.zeros(3, 1)
    r4z = lb + l1 + l3 * sympy.sin(q2 + q3) + l2 * sympy.sin(q2)
    assert sympy.simplify(c.r[3][2] - r4z) == 0


def test_consecutive_x_rotations_add():
    a, b = sympy.symbols("a b", real=True)
    assert sympy.simplify(ml.rotx(a) * ml.rotx(b) - ml.rotx(a + b)) == sympy.zeros(3, 3)


def test_tool_y_axis_is_the_wrists():
    """T6 = T5 Ry(q6) leaves the y column alone, so r5 = p - l5 R[:, 1] (report 5.4)."""
    c = symbolic.chain()
    assert sympy.simplify(c.T[5][:, 1] - c.T[4][:, 1]) == sympy.zeros(3, 1)


def test_wrist_matrix_entries_read_off():
    W = symbolic.wrist_matrix()
    q4, q5, q6 = symbolic.joint_symbols()[3:]
    assert W[1, 1] == sympy.cos(q5)
    assert sympy.simplify(W[0, 1] - sympy.sin(q4) * sympy.sin(q5)) == 0
    assert sympy.simplify(W[2, 1] - sympy.cos(q4) * sympy.sin(q5)) == 0
    assert sympy.simplify(W[1, 0] - sympy.sin(q5) * sympy.sin(q6)) == 0


def test_symbolic_inverse_evaluates_to_the_solutions(arm, rng):
    inv = symbolic.inverse_kinematics()
    p_sym, R_sym = symbolic.inverse.pose_symbols()
    lengths = symbolic.length_symbols()
    q = random_q(arm, rng, 1)[0]
    p, R = ml.fk(q)
    values = {**dict(zip(p_sym, p)), **dict(zip(R_sym, R.ravel()))}
    values.update({lengths[k]: v for k, v in arm.lengths.items()})
    values.update(dict(zip(inv.branches, (1, -1, -1))))
    clip = {sympy.Function("clip_unit")(inv.D.subs(values)): inv.D.subs(values)}
    got = [float(qi.subs(values).subs(clip).evalf()) for qi in inv.q]
    expected = ml.fk(np.array(got))
    np.testing.assert_allclose(expected[0], p, atol=1e-9)
    assert ml.eigen_angle(expected[1], R) < 1e-9
