"""Fit the second-order step response to every sample, with the uncertainty of zeta and w_n.

Eq. 8 reads three numbers off a response (peak, final value, peak time); with a 0.29° encoder
each of them is off by up to half a tick. Fitting ``step_response`` to all samples by
nonlinear least squares uses every sample instead, and gives the covariance of the fit::

    min over (zeta, w_n, theta_0, theta_ss)  sum_k (theta_k - theta(t_k))^2
    cov = s^2 (J^T J)^-1,  s^2 = RSS / (n - 4)

and from it ``alpha = 2 zeta w_n`` and ``beta = w_n^2`` (eq. 9) with their covariance
(first-order propagation), which the identification of eq. 10 weights by.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy.optimize import least_squares

from .samples import DataError, check_samples
from .step import _step_time, step_metrics, step_response

__all__ = ["StepFit", "fit_step"]


@dataclasses.dataclass(frozen=True)
class StepFit:
    """A fitted step response.

    Attributes:
        zeta: damping ratio [-]. wn: natural frequency [rad/s].
        start, final: fitted theta_0 and theta_ss [rad]. t0: step time [s].
        cov: covariance of (zeta, wn, start, final), shape (4, 4).
        rms: root-mean-square residual [rad].
    """

    zeta: float
    wn: float
    start: float
    final: float
    t0: float
    cov: np.ndarray
    rms: float

    @property
    def se(self) -> np.ndarray:
        """Standard errors of (zeta, wn, start, final)."""
        return np.sqrt(np.diag(self.cov))

    @property
    def alpha_beta(self) -> np.ndarray:
        """``(alpha, beta) = (2 zeta w_n [1/s], w_n^2 [1/s^2])`` of eq. 9."""
        return np.array([2 * self.zeta * self.wn, self.wn**2])

    @property
    def alpha_beta_cov(self) -> np.ndarray:
        """Covariance (2, 2) of ``alpha_beta``: ``D cov D^T``, D the Jacobian of the map."""
        D = np.array([[2 * self.wn, 2 * self.zeta], [0.0, 2 * self.wn]])
        return D @ self.cov[:2, :2] @ D.T


def fit_step(t, position, goal=None) -> StepFit:
    """Least-squares fit of a second-order step response to measured samples.

    Args:
        t: sample times [s], strictly increasing, shape (n,).
        position: measured position [rad], shape (n,).
        goal: commanded position [rad], shape (n,); the step is where it first changes.

    Returns:
        StepFit; the initial guess comes from ``step_metrics`` (eq. 8).

    Raises:
        DataError: as ``step_metrics``, or when the fit does not converge.
    """
    guess = step_metrics(t, position, goal)  # checks the samples
    if goal is None:
        t, position = check_samples(t, position)
    else:
        t, position, goal = check_samples(t, position, goal)
    t0 = _step_time(t, goal)[1]
    scale = abs(guess.final - guess.start)

    def residual(x):
        return (step_response(t, x[0], x[1], x[2], x[3], t0) - position) / scale

    x0 = [min(guess.zeta, 0.95), guess.wn, guess.start, guess.final]
    out = least_squares(
        residual,
        x0,
        bounds=([1e-4, 1e-6, -np.inf, -np.inf], [0.9999, np.inf, np.inf, np.inf]),
        x_scale=[0.1, guess.wn, scale, scale],
        xtol=1e-14,
        ftol=1e-14,
        gtol=1e-14,
        max_nfev=2000,
    )
    if not out.success:
        raise DataError(f"the step fit did not converge ({out.message}); check the data.")
    J = out.jac * scale
    dof = max(len(t) - 4, 1)
    s2 = float(np.sum((out.fun * scale) ** 2)) / dof
    try:
        cov = np.linalg.inv(J.T @ J) * s2
    except np.linalg.LinAlgError as exc:
        raise DataError("the step fit is degenerate: the samples do not show the step.") from exc
    return StepFit(
        zeta=float(out.x[0]),
        wn=float(out.x[1]),
        start=float(out.x[2]),
        final=float(out.x[3]),
        t0=float(t0),
        cov=cov,
        rms=float(np.sqrt(s2)),
    )
