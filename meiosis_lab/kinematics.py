"""Fast numeric forward, velocity and inverse kinematics of the arm (report 5.2-5.4).

The formulas are derived in ``meiosis_lab.symbolic`` and printed by ``meiosis_lab.codegen``
into two cached modules with the model's lengths and limits substituted: a NumPy one for
batches (shapes broadcast over leading dimensions) and a plain-``math`` one for a single
configuration. Nothing here imports sympy once the cache is warm.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from numpy.typing import ArrayLike

from .checks import (
    as_array,
    as_flag,
    degrees_hint,
    millimetres_hint,
    warn_if_millimetres,
)
from .codegen import cached_module, source_digest
from .errors import InputError, JointLimitError, UnreachableError
from .joint_limits import check_within, limit_excess
from .kinematic_inputs import check_pose, check_q, one_pose
from .model import ArmModel, default_model
from .orientation import orientation_words

__all__ = [
    "fk",
    "fk_frames",
    "jacobian",
    "ik",
    "ik_nearest",
    "ik_batch",
    "check_joint_limits",
    "Kinematics",
    "kinematics_for",
]

_SOURCES = ("kinematics.py",)  # and every package module it imports (codegen.source_digest)
_TOL = 1e-9  # [rad] solutions within this of a limit count as inside it
TAU = 2 * math.pi


class Kinematics:
    """The generated kinematics of one ``ArmModel``: FK, Jacobian and the closed-form IK."""

    def __init__(self, model: ArmModel):
        self.model = model
        self.lengths = dict(model.lengths)
        self.limits = np.asarray(model.limits, dtype=float)
        numbers = repr(sorted(self.lengths.items())) + repr(self.limits.tolist())
        key = source_digest(*_SOURCES) + numbers
        self.np = cached_module("kinematics_numpy", key, lambda: self._source("numpy"))
        self.math = cached_module("kinematics_math", key, lambda: self._source("math"))
        self._lo, self._hi = self.limits[:, 0], self.limits[:, 1]

    def _source(self, backend: str) -> str:
        from .symbolic import ik_program, kinematics_program

        fk_prog, fk_out = kinematics_program(self.lengths)
        ik_prog, ik_out = ik_program(self.lengths, self.limits, _TOL)
        parts = [
            _header(backend),
            fk_prog.emit("fk_jac", fk_out, backend),
            fk_prog.emit("fk", fk_out[:12], backend),
            fk_prog.emit("frames", fk_prog.frame_outputs, backend),
            ik_prog.emit("ik_all", ik_out, backend),
        ]
        if backend == "math":  # the pruned form also puts solutions found within _TOL on the limit
            import sympy

            clamped = [_clamp(sympy, w, lo, hi) for w, (lo, hi) in zip(ik_out, self.limits)]
            parts.append(ik_prog.emit_pruned("ik_within", clamped + ik_out[6:]))
        return "\n\n".join(parts)

    # -- forward ---------------------------------------------------------------------------
    def fk_jac(self, q):
        """Tool point (..., 3) [m], rotation (..., 3, 3) and Jacobian (..., 6, 6) at ``q`` [rad]."""
        q = check_q(q, limits=self.limits)
        if q.ndim == 1:
            out = np.array(self.math.fk_jac(*q.tolist()))
            return out[:3], out[3:12].reshape(3, 3), out[12:].reshape(6, 6)
        parts = np.broadcast_arrays(*self.np.fk_jac(*np.moveaxis(q, -1, 0)))
        out = np.stack(parts, axis=-1)
        shape = q.shape[:-1]
        return out[..., :3], out[..., 3:12].reshape(shape + (3, 3)), out[..., 12:].reshape(shape + (6, 6))

    def fk(self, q):
        """Tool point (..., 3) [m] and rotation (..., 3, 3) at ``q`` [rad]."""
        q = check_q(q, limits=self.limits)
        if q.ndim == 1:
            out = self.math.fk(*q.tolist())
            return np.array(out[:3]), np.array(out[3:]).reshape(3, 3)
        out = np.stack(np.broadcast_arrays(*self.np.fk(*np.moveaxis(q, -1, 0))), axis=-1)
        return out[..., :3], out[..., 3:].reshape(q.shape[:-1] + (3, 3))

    def frames(self, q):
        """Link points r1..r6 (..., 6, 3) [m] and frames T1..T6 (..., 6, 3, 3) at ``q`` [rad]."""
        q = check_q(q, limits=self.limits)
        out = np.stack(np.broadcast_arrays(*self.np.frames(*np.moveaxis(q, -1, 0))), axis=-1)
        shape = q.shape[:-1]
        return out[..., :18].reshape(shape + (6, 3)), out[..., 18:].reshape(shape + (6, 3, 3))

    def violations(self, q):
        """How far each joint of ``q`` (..., 6) [rad] is outside its limits [rad] (0 inside)."""
        return limit_excess(check_q(q, angles=False), self.limits)

    def check_limits(self, q) -> np.ndarray:
        """``q`` (..., 6) [rad] if every joint is inside its limits, else ``JointLimitError``
        naming the joint farthest outside, its value and its range (``joint_limits``, the
        kit's one limit check; report 4.3.6.a)."""
        q = check_q(q, angles=False)
        return check_within(q, self.limits, hint=lambda: _also(degrees_hint(q, self.limits)).strip())

    # -- inverse ---------------------------------------------------------------------------
    def ik_batch(self, p, R):
        """Every branch for many poses: q (..., 8, 6) [rad] and ok (..., 8)."""
        p, R = check_pose(p, R)
        warn_if_millimetres(p, self._shoulder(), self._reach())
        args = [p[..., i] for i in range(3)] + [R[..., i, j] for i in range(3) for j in range(3)]
        rows = self.np.ik_all(*args)
        shape = p.shape[:-1]
        q = np.empty(shape + (8, 6))
        ok = np.empty(shape + (8,), dtype=bool)
        for b, row in enumerate(rows):
            for j in range(6):
                q[..., b, j] = row[j]
            ok[..., b] = row[7]
        np.clip(q, self._lo, self._hi, out=q, where=ok[..., None])
        return q, ok

    def ik(self, p, R, within_limits: bool = True) -> np.ndarray:
        """Closed-form solutions for one pose, shape (k, 6) [rad], in branch order."""
        within_limits = as_flag("within_limits", within_limits)
        args = one_pose(p, R)
        if within_limits:
            found = [row[:6] for row in self.math.ik_within(*args) if row[7]]
        else:  # every branch that exists, each angle in [-pi, pi) (all limits lie inside it)
            found = [
                [(a + math.pi) % TAU - math.pi for a in row[:6]]
                for row in self.math.ik_all(*args)
                if abs(row[6]) <= 1.0 + _TOL
            ]
        if not found:
            self._explain(np.array(args[:3]), np.array(args[3:]).reshape(3, 3), self.math.ik_all(*args))
        return np.array(found)

    def ik_nearest(self, p, R, q_ref) -> np.ndarray:
        """The solution inside the limits closest to ``q_ref`` [rad] (Euclidean, joint space)."""
        q_ref = check_q(q_ref, "q_ref", limits=self.limits)
        if q_ref.ndim != 1:
            raise InputError(f"q_ref must be joint angles [rad] of shape (6,), got shape {q_ref.shape}.")
        solutions = self.ik(p, R)
        return solutions[np.argmin(np.sum((solutions - q_ref) ** 2, axis=1))]

    def _shoulder(self) -> np.ndarray:
        """Joint 2's axis point on the base axis [m], the centre of the arm's reach."""
        return np.array([0.0, 0.0, self.lengths["lb"] + self.lengths["l1"]])

    def _reach(self) -> float:
        """Farthest the tool point can be from the shoulder [m]."""
        return sum(self.lengths[k] for k in ("l2", "l3", "l4", "l5"))

    def _explain(self, p, R, rows):
        """Raise the error that says why no branch is inside the limits, where the asked pose
        points the gripper, and a unit slip if the point looks like millimetres."""
        D = rows[0][6]
        aim = f" The asked pose has the gripper {orientation_words(R, at=p * 1e3)}."
        l2, L = self.lengths["l2"], self.lengths["l3"] + self.lengths["l4"]
        if abs(D) > 1.0 + _TOL:
            centre = p - self.lengths["l5"] * R[:, 1]
            d = float(np.linalg.norm(centre - self._shoulder()))
            near, far = abs(l2 - L), l2 + L
            gap = (d - far) if d > far else (near - d)
            where = "beyond the arm's reach" if d > far else "inside the arm's inner limit"
            raise UnreachableError(
                f"the pose is {gap * 1e3:.1f} mm out of reach: its wrist centre is "
                f"{d * 1e3:.1f} mm from the shoulder, {where} (the wrist centre can be "
                f"{near * 1e3:.1f} to {far * 1e3:.1f} mm from it). Move the target closer "
                f"to the arm's working shell."
                + aim
                + _also(millimetres_hint(p, self._shoulder(), self._reach()))
            )
        best: tuple[np.ndarray, np.ndarray] | None = None
        worst = np.inf
        for row in rows:
            # each angle at the whole-turn shift nearest to its range
            q = np.array(row[:6])
            shifted = q[None, :] + 2 * np.pi * np.array([[-1.0], [0.0], [1.0]])
            excess = limit_excess(shifted, self.limits)
            k = np.argmin(excess, axis=0)
            q, over = shifted[k, range(6)], excess[k, range(6)]
            if best is None or over.sum() < worst:
                best, worst = (q, over), over.sum()
        assert best is not None  # rows is not empty: its first row was read above
        q, over = best
        j = int(np.argmax(over))
        n_more = int(np.count_nonzero(over)) - 1
        lo, hi = np.degrees(self.limits[j])
        raise JointLimitError(
            f"the pose is reachable only outside the joint limits: the nearest solution needs "
            f"q{j + 1} = {math.degrees(q[j]):.2f} deg, outside its limits {lo:.1f} to "
            f"{hi:.1f} deg (report 4.3.6.a), by {math.degrees(over[j]):.2f} deg"
            + (f" (and {n_more} more joint{'s' if n_more > 1 else ''} outside)" if n_more else "")
            + ". Choose another orientation, or move the target away from the base."
            + aim
        )


def _clamp(sympy, w, lo, hi):
    """``w`` put on [lo, hi] as a conditional expression; nothing for a full-turn joint, whose
    atan2 already lies in [-pi, pi]."""
    if float(hi) - float(lo) >= 2 * math.pi - 2 * _TOL:
        return w
    lo, hi = sympy.Float(float(lo), 17), sympy.Float(float(hi), 17)
    return sympy.Piecewise((hi, w > hi), (lo, w < lo), (w, True))


def _header(backend: str) -> str:
    """Module prologue: the functions the printed programs call."""
    if backend == "numpy":
        return (
            "import numpy\nfrom numpy import (arctan2, sqrt, sin, cos, floor, select, greater,\n"
            "                   less_equal, logical_and, nan)\n\n\n"
            "def clip_unit(x):\n    return numpy.clip(x, -1.0, 1.0)\n"
        )
    return (
        "from math import atan2, sqrt, sin, cos, floor\n\n\n"
        "def clip_unit(x):\n    return -1.0 if x < -1.0 else (1.0 if x > 1.0 else x)\n"
    )


def _also(hint: str) -> str:
    """A unit-slip hint as a closing sentence of an error message ("" for none)."""
    return f" {hint[0].upper()}{hint[1:]}." if hint else ""


@functools.lru_cache(maxsize=4)
def _cached_for(model: ArmModel) -> Kinematics:
    return Kinematics(model)


_DEFAULT: list = []  # the default model's Kinematics, once built (the single-pose fast path)


def kinematics_for(model: ArmModel | None = None) -> Kinematics:
    """The generated kinematics of ``model`` (default: the kit's own model)."""
    if model is None:
        if not _DEFAULT:
            _DEFAULT.append(_cached_for(default_model()))
        return _DEFAULT[0]
    return _cached_for(model)


def fk_frames(q: ArrayLike, model: ArmModel | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Every link point r1..r6 (..., 6, 3) [m] and frame T1..T6 (..., 6, 3, 3) (report 5.2).

    r5 is the wrist centre and r6 the tool point; q is (..., 6) [rad].
    """
    return kinematics_for(model).frames(q)


def check_joint_limits(q: ArrayLike, model: ArmModel | None = None) -> np.ndarray:
    """Return ``q`` (..., 6) [rad] if inside the joint limits, else raise ``JointLimitError``."""
    return kinematics_for(model).check_limits(q)


def fk(
    q: ArrayLike, tool: str | ArrayLike | None = None, model: ArmModel | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Forward kinematics (report 5.2): tool point (..., 3) [m] and rotation (..., 3, 3).

    Args:
        q: joint angles [rad], shape (..., 6).
        tool: None for the tool point (site ``tool``); ``"marker_tip"`` for the tip of a held
            marker; or an offset (3,) [m] in the tool frame.
        model: the arm (default: the kit's model).
    """
    kin = kinematics_for(model)
    p, R = kin.fk(q)
    if tool is not None:
        if isinstance(tool, str) and tool != "marker_tip":
            raise InputError(
                f"tool must be None, 'marker_tip' or an offset (3,) [m] in the tool frame; got {tool!r}."
            )
        offset = (
            kin.model.marker_tip
            if isinstance(tool, str)
            else as_array("tool", tool, (3,), "None, 'marker_tip' or an offset in the tool frame [m]")
        )
        p = p + R @ offset
    return p, R


def jacobian(q: ArrayLike, model: ArmModel | None = None) -> np.ndarray:
    """Geometric Jacobian (..., 6, 6) at the tool point, rows [v; w] in the base frame (5.3)."""
    return kinematics_for(model).fk_jac(q)[2]


def ik(p: ArrayLike, R: ArrayLike, within_limits: bool = True, model: ArmModel | None = None) -> np.ndarray:
    """Every closed-form solution (k, 6) [rad], k <= 8, for one pose (report 5.4).

    Args:
        p: tool point [m], shape (3,).
        R: tool rotation, shape (3, 3).
        within_limits: keep only solutions inside the joint limits, wrapped into them; False:
            all (up to 8) branches that exist, each angle in [-pi, pi).

    Raises:
        UnreachableError: the wrist centre is out of the arm's reach (says by how far).
        JointLimitError: reachable, but only outside a joint limit (names the joint).
        InputError: wrong shapes, NaN or infinite values, R not a rotation.
    """
    return kinematics_for(model).ik(p, R, within_limits)


def ik_nearest(p: ArrayLike, R: ArrayLike, q_ref: ArrayLike, model: ArmModel | None = None) -> np.ndarray:
    """The solution (6,) [rad] inside the limits closest to ``q_ref`` [rad]."""
    return kinematics_for(model).ik_nearest(p, R, q_ref)


def ik_batch(p: ArrayLike, R: ArrayLike, model: ArmModel | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Many poses at once: q (..., 8, 6) [rad] and ok (..., 8), the branches inside the limits.

    Branch b is ``(shoulder, elbow, wrist)`` signs in the order of
    ``itertools.product((+1, -1), repeat=3)``. Rows where ``ok`` is False are finite but are
    not solutions inside the limits.
    """
    return kinematics_for(model).ik_batch(p, R)
