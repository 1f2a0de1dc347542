"""Fast numeric equations of motion of the arm (report 5.5, eq. 1)::

    H(q) qdd + d(q, qd) + G(q) + B qd + C sgn(qd) = tau

derived in ``meiosis_lab.symbolic.dynamics`` and printed by ``meiosis_lab.codegen`` into two
cached modules with every number of the MuJoCo model substituted: NumPy for batches (shapes
broadcast over leading dimensions) and plain ``math`` for one state.

The gripper and its fingers are treated as fixed to link6 at a given finger opening (default
the ``home`` keyframe's): their masses and inertias are composited with link6's. This equals
MuJoCo's arm dynamics with the finger joints held still: the arm block of ``mj_fullM`` and the
arm rows of ``qfrc_bias`` at zero finger velocity.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from .checks import LARGEST, as_array, as_flag, as_instance
from .codegen import cached_module, source_digest
from .errors import InputError, ModelError
from .kinematics import check_q
from .model import ArmModel, default_model

__all__ = ["Dynamics", "dynamics_for", "equations", "dynamic_numbers"]

_SOURCES = ("dynamics.py",)  # and every package module it imports (codegen.source_digest)
_BODIES = ("link1", "link2", "link3", "link4", "link5", "link6")
_INERTIA = ((0, 0, "Ixx"), (1, 1, "Iyy"), (2, 2, "Izz"), (0, 1, "Ixy"), (0, 2, "Ixz"), (1, 2, "Iyz"))
_ROUNDOFF = 1e-14  # relative size below which a product of inertia is MuJoCo's round-off


def _finger_qpos(model: ArmModel, fingers):
    mj = model.mj_model
    ids = [mj.jnt_qposadr[mj.joint(n).id] for n in ("finger_left", "finger_right")]
    if fingers is None:
        key = mj.key("home").id
        return ids, mj.key_qpos[key][ids].copy()
    return ids, _fingers(model, fingers)


def _fingers(model: ArmModel, fingers) -> np.ndarray:
    """``fingers`` as the two finger joint positions [m], inside their joint range."""
    values = as_array("fingers", fingers, None, "finger joint positions [m] (left, right)")
    if values.shape not in ((), (1,), (2,)):
        raise InputError(f"fingers must be one or two finger joint positions [m], got shape {values.shape}.")
    mj = model.mj_model
    lo, hi = mj.jnt_range[mj.joint("finger_left").id]
    if values.size and not (lo - 1e-9 <= values.min() and values.max() <= hi + 1e-9):
        raise InputError(
            f"fingers must lie in the finger joints' range [{lo:g}, {hi:g}] m, got {values.tolist()}."
        )
    return np.broadcast_to(values, (2,)).copy()


def _model(model) -> ArmModel:
    """``model`` if it is an ``ArmModel``; None gives the kit's."""
    return (
        as_instance("model", model, ArmModel, "an ArmModel (ml.load_model(...)), or None", allow_none=True)
        or default_model()
    )


def dynamic_numbers(model: ArmModel, fingers=None) -> dict:
    """Every number the dynamics substitutes, read from the compiled MuJoCo model.

    Each body of the model that is not a link of the chain (the gripper, the fingers at
    their fixed positions) is composited with its nearest link ancestor.

    Args:
        model: the arm.
        fingers: finger joint positions [m] (left, right); default the home keyframe's.

    Returns:
        dict name -> float: ``lb, l1..l5`` [m], ``g`` [m/s²], and per body i ``m{i}`` [kg],
        ``cx{i} cy{i} cz{i}`` [m], ``Ixx{i} ... Iyz{i}`` [kg m²] (about the centre of mass, body
        frame), ``a{i}`` [kg m²], ``b{i}`` [N m s/rad], ``f{i}`` [N m].
    """
    import mujoco

    model = as_instance("model", model, ArmModel, "an ArmModel (ml.load_model(...))")
    mj = model.mj_model
    gravity = mj.opt.gravity
    if abs(gravity[0]) > 0 or abs(gravity[1]) > 0:
        raise ModelError(f"gravity must point along -z for the report's U (5.5), got {gravity}.")
    data = mujoco.MjData(mj)
    ids, values = _finger_qpos(model, fingers)
    data.qpos[:] = mj.qpos0
    data.qpos[model.qpos_ids] = 0.0
    data.qpos[ids] = values
    mujoco.mj_kinematics(mj, data)
    links = [mj.body(b).id for b in _BODIES]
    owner: dict[int, list[int]] = {}  # link body -> the bodies welded to it
    for b in range(1, mj.nbody):
        a = b
        while a and a not in links:
            a = mj.body_parentid[a]
        if a:
            owner.setdefault(a, []).append(b)
    numbers = dict(model.lengths)
    numbers["g"] = float(-gravity[2])
    for i, link in enumerate(links, start=1):
        R, origin = data.xmat[link].reshape(3, 3), data.xpos[link]
        parts = []
        for b in owner[link]:
            Rb = R.T @ data.ximat[b].reshape(3, 3)
            parts.append(
                (mj.body_mass[b], R.T @ (data.xipos[b] - origin), Rb @ np.diag(mj.body_inertia[b]) @ Rb.T)
            )
        m = sum(p[0] for p in parts)
        c = np.sum([p[0] * p[1] for p in parts], axis=0) / m
        inertia = np.sum(
            [I + mb * ((cb - c) @ (cb - c) * np.eye(3) - np.outer(cb - c, cb - c)) for mb, cb, I in parts],
            axis=0,
        )
        scale = np.trace(inertia)
        numbers[f"m{i}"] = float(m)
        for k, axis in enumerate("xyz"):
            numbers[f"c{axis}{i}"] = float(c[k])
        for r, s, name in _INERTIA:
            v = float(inertia[r, s])
            numbers[f"{name}{i}"] = 0.0 if r != s and abs(v) < _ROUNDOFF * scale else v
        dof = model.dof_ids[i - 1]
        numbers[f"a{i}"] = float(mj.dof_armature[dof])
        numbers[f"b{i}"] = float(mj.dof_damping[dof])
        numbers[f"f{i}"] = float(mj.dof_frictionloss[dof])
    return numbers


class Dynamics:
    """The generated equations of motion of one ``ArmModel`` (report 5.5, eq. 1)."""

    def __init__(self, model: ArmModel, fingers=None):
        self.model = model
        self.numbers = dynamic_numbers(model, fingers)
        self.damping = np.array([self.numbers[f"b{i}"] for i in range(1, 7)])  # B [N m s/rad]
        self.frictionloss = np.array([self.numbers[f"f{i}"] for i in range(1, 7)])  # C [N m]
        key = source_digest(*_SOURCES) + model.digest + repr(sorted(self.numbers.items()))
        self.np = cached_module("dynamics_numpy", key, lambda: self._source("numpy"))
        self.math = cached_module("dynamics_math", key, lambda: self._source("math"))
        self._mass = self.math.mass_matrix

    def _source(self, backend: str) -> str:
        if getattr(self, "_programs", None) is None:  # derive once, print for both backends
            from .symbolic import dynamics as sd

            n = self.numbers
            self._programs = (
                ("mass_matrix", sd.mass_matrix_program(n)),
                ("bias", sd.bias_program(n)),
                ("potential", sd.potential_program(n)),
                ("solve", sd.solve_program()),
            )
        head = "from math import sin, cos\n" if backend == "math" else "from numpy import sin, cos\n"
        return "\n\n".join([head] + [prog.emit(name, out, backend) for name, (prog, out) in self._programs])

    # -- evaluation ------------------------------------------------------------------------
    def _call(self, name, rows, *arrays):
        """Run generated function ``name`` on one state (math) or a batch (numpy); the arrays
        are q [rad] and, for ``bias``, qd [rad/s]."""
        single = [_one(a, k) for k, a in enumerate(arrays)]
        if None not in single:
            out = getattr(self.math, name)(*[x for s in single for x in s])
            return np.array(out).reshape(rows) if rows else out[0]
        arrays = _state(*arrays)
        try:
            arrays = np.broadcast_arrays(*arrays)
        except ValueError:
            raise InputError(
                f"q and qd must have shapes that broadcast together; got "
                f"{arrays[0].shape} and {arrays[1].shape}."
            ) from None
        shape = arrays[0].shape[:-1]
        res = getattr(self.np, name)(*[x for a in arrays for x in np.moveaxis(a, -1, 0)])
        out = np.empty(shape + (len(res),))
        for k, v in enumerate(res):
            out[..., k] = v
        return out.reshape(shape + rows) if rows else out[..., 0]

    def H(self, q):
        """Mass matrix H(q) [kg m²], (..., 6, 6), armature included (eq. 2); q [rad]."""
        if type(q) is np.ndarray and q.shape == (6,) and q.dtype == np.float64:
            v = q.tolist()  # the single-configuration fast path
            if _plain(v, angles=True):
                return np.fromiter(self._mass(*v), float, 36).reshape(6, 6)
        return self._call("mass_matrix", (6, 6), q)

    def bias(self, q, qd):
        """d(q, qd) + G(q) [N m], (..., 6) (eq. 3 and G); q [rad], qd [rad/s]."""
        v, w = _one(q, 0), _one(qd, 1)
        if v is not None and w is not None:
            return np.fromiter(self.math.bias(*v, *w), float, 6)
        return self._call("bias", (6,), q, qd)

    def d(self, q, qd):
        """Coriolis and centrifugal torques d(q, qd) = (d + G) - G [N m], (..., 6) (eq. 3)."""
        return self.bias(q, qd) - self.G(q)

    def G(self, q):
        """Gravity torques G(q) = (∂U/∂q)ᵀ = (d + G)(q, 0) [N m], (..., 6)."""
        q = check_q(q)
        return self.bias(q, np.zeros(q.shape))

    def potential(self, q):
        """Potential energy U(q) [J], (...) (report 5.5, the equation after 3)."""
        return self._call("potential", (), q)

    def kinetic(self, q, qd):
        """Kinetic energy ½ qdᵀ H qd [J], (...); q [rad], qd [rad/s]."""
        qd = _state(q, qd)[1]
        return 0.5 * np.einsum("...i,...ij,...j->...", qd, self.H(q), qd)

    def energy(self, q, qd):
        """Total energy K + U [J], (...)."""
        return self.kinetic(q, qd) + self.potential(q)

    def friction(self, qd):
        """Viscous and Coulomb torques ``(B qd, C sgn(qd))`` [N m], each (..., 6) (eq. 1)."""
        qd = check_q(qd, "qd", "joint velocities [rad/s]", angles=False)
        return self.damping * qd, self.frictionloss * np.sign(qd)

    def inverse(self, q, qd, qdd, friction: bool = True):
        """Inverse dynamics, eq. 1: tau = H qdd + d + G + B qd + C sgn(qd) [N m], (..., 6)."""
        qdd = check_q(qdd, "qdd", "joint accelerations [rad/s²]", angles=False)
        friction = as_flag("friction", friction)
        tau = np.einsum("...ij,...j->...i", self.H(q), qdd) + self.bias(q, qd)
        if friction:
            viscous, coulomb = self.friction(qd)
            tau = tau + viscous + coulomb
        return tau

    def forward(self, q, qd, tau, friction: bool = True, h: float = 0.0):
        """Forward dynamics, eq. 1 solved for qdd [rad/s²], (..., 6).

        Args:
            q: joint angles [rad]; qd: velocities [rad/s]; tau: joint torques [N m], (..., 6).
            friction: include B qd and C sgn(qd); without it the arm is conservative.
            h: step [s] of an integrator that treats damping implicitly, solving
                (H + h B) qdd = tau - d - G - B qd - C sgn(qd) (MuJoCo's implicitfast).
        """
        tau = check_q(tau, "tau", "joint torques [N m]", angles=False)
        friction = as_flag("friction", friction)
        q, qd = _state(q, qd)
        try:
            q, qd, tau = np.broadcast_arrays(q, qd, tau)
        except ValueError:
            raise InputError(
                f"q, qd and tau must have shapes that broadcast together; got "
                f"{q.shape}, {qd.shape} and {tau.shape}."
            ) from None
        h = float(as_array("h", h, (), "an integrator step [s]"))
        rhs = tau - self.bias(q, qd)
        A = self.H(q)
        if friction:
            rhs = rhs - self.damping * qd - self.frictionloss * np.sign(qd)
            A = A + h * np.diag(self.damping)
        flat = A.reshape(q.shape[:-1] + (36,))
        if q.ndim == 1:
            return np.array(self.math.solve(*flat.tolist(), *rhs.tolist()))
        res = self.np.solve(*np.moveaxis(flat, -1, 0), *np.moveaxis(rhs, -1, 0))
        return np.stack(np.broadcast_arrays(*res), axis=-1)


def _state(q, *qd):
    """``q`` [rad] (and ``qd`` [rad/s]) through the one input check, named for messages."""
    return [check_q(q)] + [check_q(v, "qd", "joint velocities [rad/s]", angles=False) for v in qd]


def _plain(values: list, angles: bool) -> bool:
    """True when six floats need no check: finite, not too large, and (angles) too small to be
    mistaken for degrees (under two turns); anything else goes through ``check_q``."""
    limit = 4 * math.pi if angles else LARGEST
    return all(-limit <= v <= limit for v in values)  # NaN fails the comparison too


def _one(x, k: int = 0):
    """The six floats of one state (``k`` = 0: q, 1: qd), or None for a batch."""
    if type(x) is np.ndarray and x.shape == (6,) and x.dtype == np.float64:
        values = x.tolist()
        if _plain(values, k == 0):
            return values
    values = check_q(x) if k == 0 else check_q(x, "qd", "joint velocities [rad/s]", angles=False)
    return values.tolist() if values.shape == (6,) else None


@functools.lru_cache(maxsize=4)
def _cached_for(model: ArmModel, fingers) -> Dynamics:
    return Dynamics(model, fingers)


def dynamics_for(model: ArmModel | None = None, fingers=None) -> Dynamics:
    """The generated dynamics of ``model`` (default the kit's), fingers fixed at ``fingers`` [m]."""
    model = _model(model)
    key = None if fingers is None else tuple(_fingers(model, fingers).tolist())
    return _cached_for(model, key)


def equations(model: ArmModel | None = None) -> Dynamics:
    """The derived equations: ``.H(q)``, ``.d(q, qd)``, ``.G(q)``, ``.friction(qd)``; the sympy
    forms are in ``meiosis_lab.symbolic.dynamics`` (``mass_matrix``, ``gravity_vector``, ...)."""
    return dynamics_for(model)
