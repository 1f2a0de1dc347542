"""Open-loop simulation of the arm (report 5.6): the derived equations beside MuJoCo.

``run_derived`` integrates eq. 1 of the report (5.5) with a fixed step, ``run_mujoco`` runs
``mj_step`` on the same model, and ``side_by_side`` runs both from one initial state under
the same joint torques (held constant over each step).

Integrators of the derived equations:

* ``"semi_implicit"`` (default): MuJoCo's ``implicitfast`` scheme, semi-implicit Euler with
  the damping taken implicitly, ``(H + h B) qdd = tau - d - G - B qd - C sgn(qd)``,
  ``qd += h qdd``, ``q += h qd``. First order, but symplectic without friction (its energy
  error stays bounded, O(h), and does not drift), stable for stiff damping, and one
  evaluation per step: the fastest, and step for step what ``mj_step`` computes.
* ``"rk4"``: classical Runge-Kutta, fourth order (energy error O(h⁴)), four evaluations per
  step; MuJoCo's ``RK4`` integrator is the same scheme.

For a like-for-like comparison the MuJoCo model is the arm with the fingers welded where
the derived dynamics holds them (``locked_model``), torques enter through ``qfrc_applied``
with the position actuators removed, and contacts and joint limits are switched off (the
derived equations have neither). MuJoCo's friction loss is a soft constraint solved each
step, not ``C sgn(qd)``; it is off unless ``coulomb=True``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from .checks import as_array, as_choice, as_flag, as_number, check_samples
from .dynamics import _finger_qpos, dynamics_for
from .errors import InputError
from .keyword_options import keyword_options
from .kinematics import check_q
from .model import ArmModel, default_model

__all__ = ["StateHistory", "OpenLoopOptions", "run_derived", "run_mujoco", "side_by_side", "locked_model"]

_DERIVED = ("semi_implicit", "rk4")  # the derived equations' integrators, the default first
_MUJOCO = ("implicitfast", "euler", "rk4")  # MuJoCo's


@dataclasses.dataclass
class StateHistory:
    """States of a simulation: t (n+1,) [s], q (n+1, 6) [rad], qd (n+1, 6) [rad/s]."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray

    @classmethod
    def of(cls, Q: list, QD: list, dt: float) -> StateHistory:
        """The history of states ``Q`` [rad] and ``QD`` [rad/s] (n+1 rows each), ``dt`` [s] apart."""
        return cls(np.arange(len(Q)) * dt, np.array(Q), np.array(QD))


class _Start(NamedTuple):
    """A run's checked arguments: the initial state (lists of six floats), its number of steps
    and their length [s], the torque of each step (``torque_of(k, t, q, qd)`` [N m]), the
    integrator and the two friction flags."""

    q: list
    qd: list
    steps: int
    dt: float
    torque_of: Callable[[int, float, list, list], list]
    scheme: str
    damping: bool
    coulomb: bool


@dataclasses.dataclass(frozen=True)
class OpenLoopOptions:
    """The settings of an open-loop run (``run_derived``, ``run_mujoco``, ``side_by_side``).

    Attributes:
        duration: simulated time [s].
        dt: the fixed step [s].
        integrator: the scheme; None: the engine's own (``"semi_implicit"`` for the derived
            equations, ``"implicitfast"`` for MuJoCo). The derived equations take
            ``"semi_implicit"`` or ``"rk4"``, MuJoCo ``"implicitfast"``, ``"euler"`` or ``"rk4"``.
        damping: include the joints' viscous damping B qd.
        coulomb: include Coulomb friction C sgn(qd); None: the engine's own (yes for the
            derived equations; no for MuJoCo, whose friction loss is a soft constraint).
        model: the arm (default the kit's).
        fingers: the fingers' fixed positions [m] (default the home keyframe's).
    """

    duration: float = 2.0
    dt: float = 0.002
    integrator: str | None = None
    damping: bool = True
    coulomb: bool | None = None
    model: ArmModel | None = None
    fingers: ArrayLike | None = None

    def start(self, q0, qd0, torque, schemes: tuple[str, ...], coulomb: bool) -> _Start:
        """Every argument of a run, checked: ``schemes`` are the engine's integrators (its
        default first) and ``coulomb`` its default friction."""
        scheme = schemes[0] if self.integrator is None else as_choice("integrator", self.integrator, schemes)
        damping = as_flag("damping", self.damping)
        coulomb = coulomb if self.coulomb is None else as_flag("coulomb", self.coulomb)
        q, qd = _state(q0, qd0)
        n = _steps(self.duration, self.dt)
        return _Start(q, qd, n, self.dt, _torques(torque, n), scheme, damping, coulomb)


def _state(q0, qd0) -> tuple:
    """The initial state as two lists of six floats: ``q0`` [rad] and ``qd0`` [rad/s]."""
    q, qd = check_q(q0, "q0"), check_q(qd0, "qd0", "joint velocities [rad/s]", angles=False)
    if q.shape != (6,) or qd.shape != (6,):
        raise InputError(
            f"q0 and qd0 must be one state, six values each; got shapes {q.shape} and {qd.shape}."
        )
    return q.tolist(), qd.tolist()


def _torques(torque, steps: int):
    """torque as a function (k, t, q, qd) -> list of 6 [N m] held over step k."""
    if callable(torque):
        return lambda k, t, q, qd: as_array(
            "torque(t, q, qd)", torque(t, np.array(q), np.array(qd)), (6,), "joint torques [N m]"
        ).tolist()
    tau = np.zeros(6) if torque is None else as_array("torque", torque, None, "joint torques [N m]")
    if tau.shape == (6,):
        tau = check_q(tau).tolist()
        return lambda k, t, q, qd: tau
    if tau.shape != (steps, 6) or not np.isfinite(tau).all():
        raise InputError(
            f"torque must be None, (6,), ({steps}, 6) finite [N m] or a function "
            f"(t, q, qd) -> (6,); got shape {tau.shape}."
        )
    rows = tau.tolist()
    return lambda k, t, q, qd: rows[k]


def _steps(duration: float, dt: float) -> int:
    """Steps of ``dt`` [s] in ``duration`` [s], both checked."""
    duration = as_number("duration", duration, "a simulated time [s]", 0.0, 3600.0)
    dt = as_number("dt", dt, "a time step [s]", 0.0, 1.0, above=True)
    check_samples(
        duration / dt,
        f"duration {duration:g} s at dt = {dt:g} s would",
        "use a larger dt or a shorter duration",
    )
    return int(round(duration / dt))


@keyword_options(OpenLoopOptions, "run")
def run_derived(q0, qd0, torque=None, *, run: OpenLoopOptions) -> StateHistory:
    """Integrate eq. 1 (report 5.5) with a fixed step.

    Args:
        q0: initial joint angles [rad], (6,). qd0: initial velocities [rad/s], (6,).
        torque: joint torques [N m]: None (zero), (6,) constant, (n, 6) one row per step,
            or a function ``(t, q, qd) -> (6,)`` evaluated at the start of each step.
    """
    q, qd, n, dt, tau_of, scheme, damping, coulomb = run.start(q0, qd0, torque, _DERIVED, True)
    dyn = dynamics_for(run.model, run.fingers)
    mass, bias, solve = dyn.math.mass_matrix, dyn.math.bias, dyn.math.solve
    b = dyn.damping.tolist() if damping else [0.0] * 6
    f = dyn.frictionloss.tolist() if coulomb else [0.0] * 6
    r = range(6)

    def acc(q, qd, tau, h):
        """(H + h B) qdd = tau - d - G - B qd - C sgn(qd), eq. 1, in plain floats."""
        A, dG = mass(*q), bias(*q, *qd)
        rhs = [
            tau[i] - dG[i] - b[i] * qd[i] - (f[i] if qd[i] > 0 else (-f[i] if qd[i] < 0 else 0.0)) for i in r
        ]
        if h and damping:
            A = list(A)
            for i in r:
                A[7 * i] += h * b[i]
        return solve(*A, *rhs)

    Q, QD = [q], [qd]
    if scheme == "semi_implicit":
        for k in range(n):
            a = acc(q, qd, tau_of(k, k * dt, q, qd), dt)
            qd = [qd[i] + dt * a[i] for i in r]
            q = [q[i] + dt * qd[i] for i in r]
            Q.append(q)
            QD.append(qd)
    else:  # "rk4" (run.start checked the name)
        h2 = dt / 2
        for k in range(n):
            tau = tau_of(k, k * dt, q, qd)
            a1 = acc(q, qd, tau, 0.0)
            v2 = [qd[i] + h2 * a1[i] for i in r]
            a2 = acc([q[i] + h2 * qd[i] for i in r], v2, tau, 0.0)
            v3 = [qd[i] + h2 * a2[i] for i in r]
            a3 = acc([q[i] + h2 * v2[i] for i in r], v3, tau, 0.0)
            v4 = [qd[i] + dt * a3[i] for i in r]
            a4 = acc([q[i] + dt * v3[i] for i in r], v4, tau, 0.0)
            q = [q[i] + dt / 6 * (qd[i] + 2 * v2[i] + 2 * v3[i] + v4[i]) for i in r]
            qd = [qd[i] + dt / 6 * (a1[i] + 2 * a2[i] + 2 * a3[i] + a4[i]) for i in r]
            Q.append(q)
            QD.append(qd)
    return StateHistory.of(Q, QD, dt)


def locked_model(model: ArmModel | None = None, fingers=None):
    """The arm as a six-dof ``MjModel``: fingers welded at ``fingers`` [m] (default home),
    the finger equality, actuators and keyframes removed (torques go in ``qfrc_applied``)."""
    import mujoco as mj

    model = model or default_model()
    spec = mj.MjSpec.from_file(str(model.path))
    _, values = _finger_qpos(model, fingers)
    for name, x in zip(("finger_left", "finger_right"), values):
        joint = spec.joint(name)
        body = joint.parent
        shift = np.zeros(3)
        mj.mju_rotVecQuat(shift, np.asarray(joint.axis, float) * x, np.asarray(body.quat, float))
        body.pos = np.asarray(body.pos, float) + shift
        spec.delete(joint)
    for element in list(spec.equalities) + list(spec.actuators) + list(spec.keys):
        spec.delete(element)
    return spec.compile()


@keyword_options(OpenLoopOptions, "run")
def run_mujoco(q0, qd0, torque=None, *, run: OpenLoopOptions) -> StateHistory:
    """``mj_step`` on ``locked_model`` with contacts and limits off; arguments as ``run_derived``.

    ``integrator`` is MuJoCo's: ``"implicitfast"``, ``"euler"`` or ``"rk4"``. ``coulomb``
    switches MuJoCo's friction-loss constraint on.
    """
    import mujoco as mj

    q, qd, n, dt, tau_of, scheme, damping, coulomb = run.start(q0, qd0, torque, _MUJOCO, False)
    m = locked_model(run.model, run.fingers)
    m.opt.timestep = dt
    m.opt.integrator = {
        "implicitfast": mj.mjtIntegrator.mjINT_IMPLICITFAST,
        "euler": mj.mjtIntegrator.mjINT_EULER,
        "rk4": mj.mjtIntegrator.mjINT_RK4,
    }[scheme]
    m.opt.disableflags |= mj.mjtDisableBit.mjDSBL_CONTACT | mj.mjtDisableBit.mjDSBL_LIMIT
    if not coulomb:
        m.opt.disableflags |= mj.mjtDisableBit.mjDSBL_FRICTIONLOSS
    if not damping:
        m.dof_damping[:] = 0.0
    d = mj.MjData(m)
    d.qpos[:], d.qvel[:] = q, qd
    Q, QD = [d.qpos.copy()], [d.qvel.copy()]
    for k in range(n):
        d.qfrc_applied[:] = tau_of(k, d.time, d.qpos.tolist(), d.qvel.tolist())
        mj.mj_step(m, d)
        Q.append(d.qpos.copy())
        QD.append(d.qvel.copy())
    return StateHistory.of(Q, QD, dt)


@keyword_options(OpenLoopOptions, "run")
def side_by_side(q0, qd0, torque=None, *, run: OpenLoopOptions) -> tuple[StateHistory, StateHistory]:
    """Both simulators from one state under the same torques, without Coulomb friction.

    ``integrator`` names the derived one; MuJoCo runs its matching scheme
    (``semi_implicit`` -> ``implicitfast``, ``rk4`` -> ``RK4``).

    Returns:
        (derived StateHistory, MuJoCo StateHistory).
    """
    scheme = _DERIVED[0] if run.integrator is None else as_choice("integrator", run.integrator, _DERIVED)
    if run.coulomb is not None and as_flag("coulomb", run.coulomb):
        raise InputError(
            "side_by_side compares the two without Coulomb friction (MuJoCo's is a soft "
            "constraint, not C sgn(qd)); leave coulomb out, or run run_derived and run_mujoco."
        )
    mujoco_scheme = "implicitfast" if scheme == "semi_implicit" else "rk4"
    common = vars(run) | {"coulomb": False}  # the same run (not asdict: it would copy the model)
    return (
        run_derived(q0, qd0, torque, **common | {"integrator": scheme}),
        run_mujoco(q0, qd0, torque, **common | {"integrator": mujoco_scheme}),
    )


def __getattr__(name: str):
    # Trajectory, StateHistory's name before the relayout (it collided with trajectory.Trajectory)
    from meiosis_lab.deprecated import old_attribute  # absolute: importlib may alias this module

    return old_attribute(__name__, name)
