"""Identify the servo from step responses under several known inertial loads (eqs. 9-10).

With a rigid load ``J_m`` [kg m^2] on the output (``tau = J_m theta''``), eq. 7 gives::

    (a + J_m) theta'' + c theta' + k theta = k theta_d
    alpha_m = 2 zeta w_n = c / (a + J_m),     beta_m = w_n^2 = k / (a + J_m)        (9)

with ``a = eta N^2 J`` (reflected rotor inertia), ``c = eta N^2 (b + K^2/R) + eta N K kd / R``
and ``k = eta N K kp / R``. (The report's eq. 9 calls beta ``omega_n``; it is ``omega_n^2``.)
Each load gives two equations linear in ``x = (a, c, k)``::

    -alpha_m a + c     = alpha_m J_m
    -beta_m  a     + k = beta_m  J_m                                                 (10)

stacked over m = 1..M loads (M >= 2) and solved by generalised least squares, each pair
weighted by the covariance of its measured (alpha, beta), ``Sigma_m = (a + J_m)^2 cov_m``::

    x = (A^T W A)^-1 A^T W y,   cov(x) = (A^T W A)^-1 max(1, chi^2 / (2M - 3))

The datasheet's K, R, eta and N then turn (a, c, k) into J, b and kp (``ServoParams``).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..checks import as_array
from .fit import StepFit
from .motor import ServoParams
from .samples import DataError

__all__ = ["Identification", "identify"]


@dataclasses.dataclass(frozen=True)
class Identification:
    """The result of eq. 10.

    Attributes:
        x: (a [kg m^2], c [N m s/rad], k [N m/rad]) at the output.
        cov: covariance of x, shape (3, 3).
        loads: the inertial loads J_m [kg m^2]. chi2: weighted residual sum of squares.
    """

    x: np.ndarray
    cov: np.ndarray
    loads: np.ndarray
    chi2: float

    @property
    def se(self) -> np.ndarray:
        """Standard errors of (a, c, k)."""
        return np.sqrt(np.diag(self.cov))

    def servo(self, known: ServoParams):
        """Physical parameters, with K, R, eta, N, kd, V, friction taken from ``known``.

        ``J = a / (eta N^2)``, ``b = c / (eta N^2) - K^2/R - K kd / (R N)``,
        ``kp = k R / (eta N K)``.

        Returns:
            ``(ServoParams, se)``: se is a dict of the standard errors of ``rotor_inertia``,
            ``rotor_damping`` and ``kp`` (the map is linear, so ``D cov D^T`` is exact).
        """
        e, K, R, N = known.efficiency, known.torque_constant, known.resistance, known.gear_ratio
        D = np.diag([1 / (e * N**2), 1 / (e * N**2), R / (e * N * K)])
        a, c, k = D @ self.x
        params = known.replace(
            rotor_inertia=float(a), rotor_damping=float(c - K**2 / R - K * known.kd / (R * N)), kp=float(k)
        )
        se = np.sqrt(np.diag(D @ self.cov @ D.T))
        return params, dict(zip(("rotor_inertia", "rotor_damping", "kp"), se.tolist()))

    def predict(self, load_inertia: float):
        """``(alpha, beta)`` the identified servo has under ``load_inertia`` [kg m^2] (eq. 9)."""
        a, c, k = self.x
        return c / (a + load_inertia), k / (a + load_inertia)


def _system(alpha_beta, loads):
    rows, rhs = [], []
    for (alpha, beta), J in zip(alpha_beta, loads):
        rows += [[-alpha, 1.0, 0.0], [-beta, 0.0, 1.0]]
        rhs += [alpha * J, beta * J]
    return np.array(rows), np.array(rhs)


def identify(loads, fits) -> Identification:
    """Least-squares identification (eq. 10) from step fits under known loads.

    Args:
        loads: inertial loads J_m [kg m^2] on the output, one a step response, shape (M,).
        fits: one ``StepFit`` a load (or ``(alpha, beta)`` pairs, then unweighted).

    Raises:
        DataError: fewer than 2 distinct loads, or a count that does not match.
    """
    loads = as_array("loads", loads, (None,), "inertial loads [kg m^2]", largest=1e3)
    if not isinstance(fits, (list, tuple)):
        raise DataError(
            f"fits must be a list of StepFit (from fit_step) or (alpha, beta) "
            f"pairs, one a load; got {type(fits).__name__}."
        )
    if len(loads) != len(fits):
        raise DataError(f"give one load a step response: {loads.size} loads, {len(fits)} fits.")
    if len(np.unique(loads)) < 2 or not np.all(np.isfinite(loads)) or np.any(loads < 0):
        raise DataError(
            f"eq. 10 needs at least 2 distinct, finite, non-negative loads "
            f"[kg m^2] to separate the rotor's inertia from the load's; got {loads}."
        )
    weighted = all(isinstance(f, StepFit) for f in fits)
    ab = as_array(
        "fits",
        [f.alpha_beta if isinstance(f, StepFit) else f for f in fits],
        (None, 2),
        "StepFit results or (alpha [1/s], beta [1/s^2]) pairs",
        largest=1e12,
    )
    if not np.all(ab > 0):
        raise DataError(f"every (alpha, beta) must be positive (a damped, stable step); got {ab.tolist()}.")
    try:
        with np.errstate(divide="raise", over="raise", invalid="raise", under="ignore"):
            return _solve(ab, loads, fits, weighted)
    except (FloatingPointError, np.linalg.LinAlgError) as exc:
        raise DataError(
            f"the loads {loads.tolist()} [kg m^2] and the measured (alpha, beta) "
            f"give no solution of eq. 10 ({exc}); use loads that differ by at "
            f"least the rotor's reflected inertia."
        ) from None


def _solve(ab, loads, fits, weighted) -> Identification:
    """Eq. 10 by (weighted) least squares; see ``identify``."""
    A, y = _system(ab, loads)
    x = np.linalg.lstsq(A, y, rcond=None)[0]
    W = np.eye(len(y))
    for _ in range(3 if weighted else 0):
        blocks = [(x[0] + J) ** 2 * f.alpha_beta_cov for f, J in zip(fits, loads)]
        W = np.zeros((len(y), len(y)))
        for m, S in enumerate(blocks):
            floor = 1e-24 * np.eye(2) * max(1.0, np.abs(S).max())
            W[2 * m : 2 * m + 2, 2 * m : 2 * m + 2] = np.linalg.inv(S + floor)
        x = np.linalg.solve(A.T @ W @ A, A.T @ W @ y)
    r = A @ x - y
    chi2 = float(r @ W @ r)
    dof = len(y) - 3
    base = np.linalg.inv(A.T @ W @ A)
    scale = chi2 / dof if not weighted else max(1.0, chi2 / dof)
    return Identification(x=x, cov=base * scale, loads=loads, chi2=chi2)
