"""Equations of motion of the arm, symbolically (report 5.5, eqs. 1-3).

The report writes (eq. 1) ``H(γ) γ̈ + d(γ, γ̇) + G(γ) + B γ̇ + C sgn(γ̇) = F``. Body i
(link1 ... link6; link6 carries the gripper and the fingers, held fixed) has mass ``m_i``,
centre of mass ``c_i`` [m] and inertia ``I_i`` about it [kg m²], both in its own frame;
``Γ_i = m_i c_i`` and ``J_i = I_i - m_i S(c_i)²`` (the inertia about the body's origin, which
is what eq. 2's upper-left block must be). Joint i adds armature ``a_i`` to H's diagonal,
viscous damping ``b_i`` (B = diag b) and Coulomb friction ``f_i`` (C = diag f).

Corrections to the report's formulas, proved numerically in ``tests/test_dynamics*.py``:

* eq. 2's ``J_B`` lists only the three angular rows; it has six, ``[ω_B (body frame);
  ∂r_B/∂γ γ̇ (base frame)]``, and the angular rows read ``ω_x = T(:,3)ᵀ Ṫ(:,2)``,
  ``ω_y = T(:,1)ᵀ Ṫ(:,3)``, ``ω_z = T(:,2)ᵀ Ṫ(:,1)`` (``S(ω_B) = Tᵀ Ṫ``);
* eq. 2's inertia block is about the body origin, not the centre of mass;
* eq. 3 holds as printed, ``d = Σ J_Bᵀ (M_B J̇_B γ̇ + [ω × J ω; T (ω × (ω × Γ))])``, once
  the sum covers both terms and J is the origin inertia (a ``Γ × v`` term cancels against
  the moment of the linear momentum about the moving origin);
* ``U = Σ [0 0 g](m_B r_B + T_B Γ_B)`` holds with g > 0 and gravity along -z.

The fast forms are straight-line ``Program`` s with the model's numbers substituted, so
zero offsets and products of inertia vanish from the printed code: H by the composite-rigid-
body recursion in body frames, d + G by recursive Newton-Euler (the same eqs. 2-3, summed
recursively), U along the chain, and forward dynamics by a printed LDLᵀ solve.
"""

import sympy

from .chain import AXES, LINKS, _elementary, chain, joint_symbols, length_symbols

__all__ = [
    "velocity_symbols",
    "body_symbols",
    "body_jacobians",
    "body_inertia_matrix",
    "mass_matrix",
    "textbook_mass_matrix",
    "symbol_values",
    "potential_energy",
    "gravity_vector",
    "coriolis_vector",
    "kinetic_energy",
    "friction_torques",
    "mass_matrix_program",
    "bias_program",
    "potential_program",
    "solve_program",
]

_INERTIA = ("Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz")


def velocity_symbols():
    """Joint velocities ``qd1 ... qd6`` [rad/s]."""
    return sympy.symbols("qd1:7", real=True)


def body_symbols():
    """Symbols of every number of the dynamics.

    Returns:
        (bodies, g): ``bodies[i]`` a dict with ``m`` [kg], ``c`` (3x1) [m], ``I`` (3x3, about
        the centre of mass, body frame) [kg m²], ``a`` armature [kg m²], ``b`` damping
        [N m s/rad], ``f`` friction loss [N m]; ``g`` the gravity magnitude [m/s²].
    """
    bodies = []
    for i in range(1, 7):
        xx, yy, zz, xy, xz, yz = sympy.symbols([f"{n}{i}" for n in _INERTIA], real=True)
        bodies.append(
            dict(
                m=sympy.Symbol(f"m{i}", positive=True),
                c=sympy.Matrix(sympy.symbols(f"cx{i} cy{i} cz{i}", real=True)),
                I=sympy.Matrix([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]),
                **{k: sympy.Symbol(f"{k}{i}", nonnegative=True) for k in "abf"},
            )
        )
    return bodies, sympy.Symbol("g", positive=True)


def _skew(v):
    return sympy.Matrix([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def _origin_inertia(body):
    """``(m, Γ = m c, J = I - m S(c)²)``: mass, first moment and inertia about the origin."""
    m, c = body["m"], body["c"]
    return m, m * c, body["I"] - m * _skew(c) * _skew(c)


# -- the report's forms, full expressions (for reading and the notebooks) -----------------
def _body_frames(c):
    """Orientation and origin of bodies 1..6: link6 turns about the wrist centre r5."""
    return [(c.T[i], c.r[min(i, 4)]) for i in range(6)]


def body_jacobians(c=None):
    """Eq. 2's ``J_B`` of each body, 6x6: rows ``[ω_B in the body frame; ṙ_B in the base]``."""
    c = c or chain()
    out = []
    for T, r in _body_frames(c):
        dT = [T.diff(q) for q in c.q]
        out.append(
            sympy.Matrix.hstack(
                *[
                    sympy.Matrix(
                        [T[:, 2].dot(d[:, 1]), T[:, 0].dot(d[:, 2]), T[:, 1].dot(d[:, 0])] + list(r.diff(q))
                    )
                    for d, q in zip(dT, c.q)
                ]
            )
        )
    return out


def body_inertia_matrix(body, T):
    """Eq. 2's 6x6 block ``[[J, S(Γ) Tᵀ], [T S(Γ)ᵀ, m 1]]`` for body velocities [ω_B; ṙ_B]."""
    m, h, J = _origin_inertia(body)
    S = _skew(h)
    return sympy.Matrix(sympy.BlockMatrix([[J, S * T.T], [T * S.T, m * sympy.eye(3)]]))


def _at(values, *items):
    """Items with ``values`` (symbol -> number) substituted, to evaluate eq. 2 at a state."""
    return items if not values else tuple(x.xreplace(values) for x in items)


def mass_matrix(c=None, values=None):
    """Eq. 2: ``H = Σ_B J_Bᵀ M_B J_B + diag(a)`` (unsimplified; large), or its value at
    ``values`` (a dict symbol -> number for q and the body symbols)."""
    c = c or chain()
    bodies, _ = body_symbols()
    H = sympy.diag(*[b["a"] for b in bodies])
    for body, J, (T, _) in zip(bodies, body_jacobians(c), _body_frames(c)):
        J, T, M = _at(values, J, T, body_inertia_matrix(body, T))
        H += J.T * M * J
    return _at(values, H)[0]


def textbook_mass_matrix(c=None, values=None):
    """``H = Σ m Jvᵀ Jv + Jωᵀ (T I Tᵀ) Jω + diag(a)`` at the centres of mass (for comparison)."""
    c = c or chain()
    bodies, _ = body_symbols()
    H = sympy.diag(*[b["a"] for b in bodies])
    for body, J, (T, r) in zip(bodies, body_jacobians(c), _body_frames(c)):
        Jv = (r + T * body["c"]).jacobian(c.q)
        Jv, Jw, T, I = _at(values, Jv, T * J[:3, :], T, body["I"])
        H += _at(values, body["m"])[0] * Jv.T * Jv + Jw.T * (T * I * T.T) * Jw
    return _at(values, H)[0]


def coriolis_vector(c=None, values=None):
    """Eq. 3, ``d(γ, γ̇)`` [N m], at ``values`` (q, qd and the body symbols); J̇_B γ̇ is the
    derivative of J_B γ̇ along γ̇ (``Σ_k ∂J_B/∂q_k γ̇_k γ̇``)."""
    c, qd, d = c or chain(), sympy.Matrix(velocity_symbols()), sympy.zeros(6, 1)
    for body, J, (T, _) in zip(body_symbols()[0], body_jacobians(c), _body_frames(c)):
        Jdot = sum((J.diff(q) * v for q, v in zip(c.q, qd)), sympy.zeros(6, 6))
        J, Jdot, T, M, h, Jo, v = _at(
            values, J, Jdot, T, body_inertia_matrix(body, T), *_origin_inertia(body)[1:], qd
        )
        w = J[:3, :] * v
        d += J.T * (M * Jdot * v + sympy.Matrix.vstack(w.cross(Jo * w), T * w.cross(w.cross(h))))
    return d


def potential_energy(c=None):
    """``U = Σ_B [0 0 g] (m_B r_B + T_B Γ_B)`` [J] (report, the equation after 3)."""
    c = c or chain()
    bodies, g = body_symbols()
    return sum(g * (b["m"] * r[2] + (T * b["m"] * b["c"])[2]) for b, (T, r) in zip(bodies, _body_frames(c)))


def gravity_vector(c=None):
    """``G = (∂U/∂γ)ᵀ`` [N m] (report 5.5)."""
    c = c or chain()
    return sympy.Matrix([potential_energy(c).diff(q) for q in c.q])


def kinetic_energy(H=None):
    """``K = ½ γ̇ᵀ H γ̇`` [J] with H from eq. 2 (default) or the one given."""
    qd = sympy.Matrix(velocity_symbols())
    return (qd.T * (H if H is not None else mass_matrix()) * qd)[0, 0] / 2


def friction_torques():
    """Eq. 1's viscous ``B γ̇`` and Coulomb ``C sgn(γ̇)`` [N m], B = diag(b), C = diag(f)."""
    bodies, _ = body_symbols()
    qd = velocity_symbols()
    return (
        sympy.Matrix([b["b"] * v for b, v in zip(bodies, qd)]),
        sympy.Matrix([b["f"] * sympy.sign(v) for b, v in zip(bodies, qd)]),
    )


def symbol_values(numbers, q=None, qd=None):
    """``numbers`` (names as in ``meiosis_lab.dynamics.dynamic_numbers``), joint angles ``q``
    [rad] and velocities ``qd`` [rad/s] as a dict symbol -> sympy number, for ``xreplace``."""
    bodies, g = body_symbols()
    sym = dict(length_symbols(), g=g)
    sym.update({str(s): s for b in bodies for v in b.values() for s in v.free_symbols})
    values = {sym[k]: sympy.Float(v, 17) if v else sympy.S.Zero for k, v in numbers.items()}
    for symbols, x in ((joint_symbols(), q), (velocity_symbols(), qd)):
        values.update({s: sympy.Float(float(v), 17) for s, v in zip(symbols, [] if x is None else x)})
    return values


# -- fast straight-line programs ----------------------------------------------------------
def _setup(numbers, inputs):
    """A Program over ``inputs`` and the substituted chain: joint rotations R_i (frame i-1
    from frame i), origins p_i (in frame i-1) and bodies (m, Γ, J)."""
    from ..codegen import Program

    (bodies, g), lengths, q = body_symbols(), length_symbols(), joint_symbols()
    values = symbol_values(numbers)
    prog = Program(inputs)
    R = [
        _elementary(AXES[k], prog.let(sympy.cos(q[k]), f"c{k + 1}"), prog.let(sympy.sin(q[k]), f"s{k + 1}"))
        for k in range(6)
    ]
    p = [
        sympy.Matrix([lengths[e] if isinstance(e, str) else e for e in LINKS[k]]).xreplace(values)
        for k in range(5)
    ] + [sympy.zeros(3, 1)]
    inertia = [tuple(x.xreplace(values) for x in _origin_inertia(b)) for b in bodies]
    extra = [tuple(b[k].xreplace(values) for k in "abf") for b in bodies]
    return prog, R, p, inertia, extra, g.xreplace(values)


def _let_sym(prog, M, name):
    """``let`` the upper triangle of a symmetric 3x3 matrix; returns the symmetric Matrix."""
    vals = {(i, j): prog.let(M[i, j], name) for i in range(3) for j in range(i, 3)}
    return sympy.Matrix(3, 3, lambda i, j: vals[min(i, j), max(i, j)])


def _crba(prog, R, p, inertia, armature):
    """H by composite rigid bodies in body frames: ``J_i^c = J_i + X_{i+1}ᵀ J_{i+1}^c X_{i+1}``."""
    e = [sympy.eye(3)[:, a] for a in AXES]
    comp: list = [None] * 5 + [inertia[5]]  # (m, h, J) of the composite from link i on
    for i in range(4, -1, -1):
        (mc, hc, Jc), (mi, hi, Ji), Rn, pn = comp[i + 1], inertia[i], R[i + 1], p[i + 1]
        hr = prog.let_matrix(Rn * hc, "h")  # child's composite, rotated
        Jr = _let_sym(prog, prog.let_matrix(Rn * Jc, "RJ") * Rn.T, "J")
        Sp, Sh = _skew(pn), _skew(hr)  # ... and moved to this origin
        comp[i] = (
            mi + mc,
            prog.let_matrix(hi + hr + mc * pn, "hc"),
            _let_sym(prog, Ji + Jr - Sp * Sh - Sh * Sp - mc * Sp * Sp, "Jc"),
        )
    H = [[0] * 6 for _ in range(6)]
    for i in range(6):
        _m, h, J = comp[i]
        n, f = J[:, AXES[i]], e[i].cross(h)  # F = J^c_i s_i, s_i = [e_i; 0]
        H[i][i] = n[AXES[i]] + armature[i]
        for j in range(i - 1, -1, -1):  # carry F to frame j
            f = R[j + 1] * f
            n = R[j + 1] * n + p[j + 1].cross(f)
            if j:
                f, n = prog.let_matrix(f, "f"), prog.let_matrix(n, "n")
            H[i][j] = H[j][i] = prog.let(n[AXES[j]], "H")
    return H


def _rnea(prog, R, p, inertia, qd, g):
    """d + G by recursive Newton-Euler (qdd = 0), body frames, gravity as a base acceleration."""
    e = [sympy.eye(3)[:, a] for a in AXES]
    w, wd, acc = sympy.zeros(3, 1), sympy.zeros(3, 1), sympy.Matrix([0, 0, g])
    wrench = []
    for i in range(6):
        Rt = R[i].T
        acc = prog.let_matrix(Rt * (acc + wd.cross(p[i]) + w.cross(w.cross(p[i]))), "acc")
        wp = Rt * w
        w, wd = (
            prog.let_matrix(wp + e[i] * qd[i], "w"),
            prog.let_matrix(Rt * wd + wp.cross(e[i] * qd[i]), "wd"),
        )
        m, h, J = inertia[i]
        Jw = prog.let_matrix(J * w, "Jw")
        # eq. 3 per body: [J ω̇ + Γ × a + ω × J ω ; m a + ω̇ × Γ + ω × (ω × Γ)]
        wrench.append(
            (
                prog.let_matrix(J * wd + h.cross(acc) + w.cross(Jw), "n"),
                prog.let_matrix(m * acc + wd.cross(h) + w.cross(w.cross(h)), "f"),
            )
        )
    tau = [0] * 6
    n, f = wrench[5]
    for i in range(5, -1, -1):
        tau[i] = n[AXES[i]]
        if i:
            fp = prog.let_matrix(R[i] * f, "fp")
            n = prog.let_matrix(wrench[i - 1][0] + R[i] * n + p[i].cross(fp), "nt")
            f = prog.let_matrix(wrench[i - 1][1] + fp, "ft")
    return tau


def mass_matrix_program(numbers):
    """Program q1..q6 -> H (36, row-major) [kg m²] with ``numbers`` substituted."""
    prog, R, p, inertia, extra, _ = _setup(numbers, joint_symbols())
    H = _crba(prog, R, p, inertia, [x[0] for x in extra])
    return prog, [H[i][j] for i in range(6) for j in range(6)]


def bias_program(numbers, velocity=True, gravity=True):
    """Program q, qd -> d + G (6) [N m]; ``velocity=False``: q -> G; ``gravity=False``: d."""
    qd = velocity_symbols() if velocity else (0,) * 6
    prog, R, p, inertia, _, g = _setup(numbers, joint_symbols() + (qd if velocity else ()))
    return prog, _rnea(prog, R, p, inertia, qd, g if gravity else 0)


def potential_program(numbers):
    """Program q -> U [J]: only the third row of each T_i and the height of each r_i."""
    prog, R, p, inertia, _, g = _setup(numbers, joint_symbols())
    row, z, U = sympy.Matrix([[0, 0, 1]]), 0, 0
    for i in range(6):
        z = prog.let(z + (row * p[i])[0], "z")
        row = prog.let_matrix(row * R[i], "T")
        U += inertia[i][0] * z + (row * inertia[i][1])[0]
    return prog, [g * U]


def solve_program():
    """Program A (36, row-major, symmetric positive-definite; lower triangle read), b (6) ->
    x = A⁻¹ b, by an LDLᵀ factorisation printed in full (forward dynamics of eq. 1)."""
    from ..codegen import Program

    a, rhs = sympy.symbols("A1:37", real=True), sympy.symbols("b1:7", real=True)
    prog = Program(a + rhs)
    A = [[a[6 * max(i, j) + min(i, j)] for j in range(6)] for i in range(6)]
    L, D, iD = [[0] * 6 for _ in range(6)], [0] * 6, [0] * 6
    for j in range(6):
        LD = [prog.let(L[j][k] * D[k], "LD") for k in range(j)]
        D[j] = prog.let(A[j][j] - sum(L[j][k] * LD[k] for k in range(j)), "D")
        iD[j] = prog.let(1 / D[j], "iD")
        for i in range(j + 1, 6):
            L[i][j] = prog.let((A[i][j] - sum(L[i][k] * LD[k] for k in range(j))) * iD[j], "L")
    y: list = []
    x: list = [0] * 6
    for i in range(6):
        y.append(prog.let(rhs[i] - sum(L[i][k] * y[k] for k in range(i)), "y"))
    for i in range(5, -1, -1):
        x[i] = prog.let(y[i] * iD[i] - sum(L[k][i] * x[k] for k in range(i + 1, 6)), "x")
    return prog, x
