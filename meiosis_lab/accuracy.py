"""The joint error budget carried to the tool (report 4.3.3, 4.3.4), linearly and by Monte Carlo.

The report budgets each joint's angle error (4.3.4.a-c): 0.025° for joints 1 and 2, 0.03° for
joint 3 and 0.29° (one AX-12A tick) for the wrist, so that the tool's pose repeatability stays
within 0.1-1.5 mm and ±4° eigen angle (4.3.4). A joint error ``e`` (6,) [rad] moves the tool by

    dp = J_v(q) e,    dtheta = |J_w(q) e|  (first order; the eigen angle of R(q)^T R(q + e)),

with ``J = [J_v; J_w]`` the geometric Jacobian (report 5.3). With every ``|e_i| <= delta_i`` the
largest ``|J_v e|`` is at a corner of the box (a convex function's maximum over a polytope), so
the exact worst case of the linear model is the largest of the 64 corners ``e = s * delta``,
``s in {-1, 1}^6``. Treating each error as uniform on ``[-delta_i, delta_i]`` gives the
covariance ``Sigma_p = J_v diag(delta^2 / 3) J_v^T``. Monte Carlo samples the same box through
the full forward kinematics.

Gear reduction: a joint driven through a reduction ``N`` (servo rad per joint rad) moves
``res / N`` per servo tick (``res`` = the AX-12A resolution, 300°/1023 = 0.29°), so an error of
``ticks`` ticks needs ``N >= ticks * res / delta``.
"""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np

from .checks import as_array, as_number
from .errors import InputError
from .kinematics import check_q, fk, ik_batch, jacobian, kinematics_for
from .rotations import eigen_angle

__all__ = [
    "JOINT_ERROR_BUDGET",
    "REPEATABILITY_POSITION",
    "REPEATABILITY_ORIENTATION",
    "ToolErrorEstimate",
    "linear_error",
    "covariance",
    "monte_carlo",
    "error_map",
    "required_reductions",
    "joint_resolution",
    "meets_repeatability",
]

# Requirements of the report (not numbers of the arm, which live in the model):
JOINT_ERROR_BUDGET = np.radians([0.025, 0.025, 0.03, 0.29, 0.29, 0.29])  # [rad] 4.3.4.a-c
REPEATABILITY_POSITION = (0.1e-3, 1.5e-3)  # [m] 4.3.4
REPEATABILITY_ORIENTATION = np.radians(4.0)  # [rad] 4.3.4
_MAX_SAMPLES = 10**6  # Monte Carlo samples at most: 10^6 take about a second
_CORNERS = np.array(list(itertools.product((-1.0, 1.0), repeat=6)))  # (64, 6)


@dataclasses.dataclass(frozen=True)
class ToolErrorEstimate:
    """Tool error for a joint error box.

    Attributes:
        position: worst-case position error magnitude [m], shape (...).
        orientation: worst-case eigen angle [rad], shape (...).
    """

    position: np.ndarray
    orientation: np.ndarray

    def mm_deg(self):
        """``(position [mm], orientation [deg])``, for people."""
        return np.asarray(self.position) * 1e3, np.degrees(self.orientation)


def _budget(delta):
    if delta is None:
        return JOINT_ERROR_BUDGET
    delta = as_array("delta", delta, (6,), "the joint error budget [rad]")
    if (delta < 0).any():
        raise InputError(
            f"the joint error budget delta must be 6 non-negative angles [rad], got {delta.tolist()}."
        )
    return delta


def linear_error(q, delta=None, model=None) -> ToolErrorEstimate:
    """Worst case of ``|J_v e|`` and ``|J_w e|`` over ``|e_i| <= delta_i`` (64 box corners).

    Args:
        q: joint angles [rad], (..., 6).
        delta: joint error bounds [rad], (6,) (default: the report's budget, 4.3.4.a-c).
    """
    delta = _budget(delta)
    J = jacobian(check_q(q, angles=False), model)
    e = _CORNERS * delta  # (64, 6)
    dv = np.einsum("...ij,kj->...ki", J[..., :3, :], e)  # (..., 64, 3)
    dw = np.einsum("...ij,kj->...ki", J[..., 3:, :], e)
    return ToolErrorEstimate(np.linalg.norm(dv, axis=-1).max(-1), np.linalg.norm(dw, axis=-1).max(-1))


def covariance(q, delta=None, model=None):
    """Tool position and rotation covariances (..., 3, 3) [m^2], [rad^2] for independent joint
    errors uniform on ``[-delta_i, delta_i]``: ``Sigma = J diag(delta^2 / 3) J^T``."""
    delta = _budget(delta)
    J = jacobian(check_q(q, angles=False), model)
    S = J * (delta**2 / 3.0)
    C = S @ np.swapaxes(J, -1, -2)
    return C[..., :3, :3], C[..., 3:, 3:]


def monte_carlo(q, delta=None, n: int = 2000, seed: int = 0, model=None, tool=None) -> dict:
    """Sample joint errors uniform in the box, push them through ``fk``; one configuration.

    Returns:
        dict with ``position`` (n,) [m] and ``orientation`` (n,) [rad] errors, their ``max``
        and ``rms`` as ``ToolErrorEstimate``s, and ``linear`` (the corner bound, for comparison).
    """
    delta = _budget(delta)
    q = check_q(q, angles=False)
    if q.shape != (6,):
        raise InputError(f"monte_carlo takes one configuration q of shape (6,), got {q.shape}.")
    if not isinstance(n, (int, np.integer)) or isinstance(n, bool) or not 1 <= n <= _MAX_SAMPLES:
        raise InputError(f"n must be a whole number of samples from 1 to {_MAX_SAMPLES}, got {n!r}.")
    if not isinstance(seed, (int, np.integer)) or isinstance(seed, bool) or seed < 0:
        raise InputError(
            f"seed must be a whole number >= 0 (the same seed gives the same samples), got {seed!r}."
        )
    e = np.random.default_rng(seed).uniform(-1.0, 1.0, (n, 6)) * delta
    p0, R0 = fk(q, tool, model)
    p, R = fk(q + e, tool, model)
    dp, da = np.linalg.norm(p - p0, axis=-1), eigen_angle(R0, R)
    return {
        "position": dp,
        "orientation": da,
        "max": ToolErrorEstimate(dp.max(), da.max()),
        "rms": ToolErrorEstimate(np.sqrt(np.mean(dp**2)), np.sqrt(np.mean(da**2))),
        "linear": linear_error(q, delta, model),
    }


def error_map(section, delta=None, n_orientations: int = 32, model=None) -> ToolErrorEstimate:
    """Worst-case tool error over each point of a workspace cross-section (nz, nr).

    At each reachable grid point of ``section`` (a ``workspace.CrossSection``) the IK branches
    inside the limits of ``n_orientations`` rotations are collected and the largest
    ``linear_error`` among them is kept; unreachable points are NaN.
    """
    from .workspace import CrossSection, orientations

    if not isinstance(section, CrossSection):
        raise InputError(
            f"error_map takes a workspace.CrossSection (from cross_section), got {type(section).__name__}."
        )
    delta = _budget(delta)
    L = kinematics_for(model).lengths
    iz, ir = np.nonzero(section.reachable)
    pts = np.stack([np.zeros(len(iz)), section.r[ir], section.z[iz] + L["lb"] + L["l1"]], -1)
    Rs = orientations(n_orientations)
    pos = np.full(section.reachable.shape, -np.inf)
    ang = np.full(section.reachable.shape, -np.inf)
    for b in range(0, len(pts), 512):
        P = np.broadcast_to(pts[b : b + 512, None], (len(pts[b : b + 512]), len(Rs), 3))
        q, ok = ik_batch(P, np.broadcast_to(Rs, P.shape[:2] + (3, 3)), model)
        which, _, _ = np.nonzero(ok)  # only the branches inside the limits
        err = linear_error(q[ok], delta, model)
        sel = (iz[b : b + 512][which], ir[b : b + 512][which])
        np.maximum.at(pos, sel, err.position)
        np.maximum.at(ang, sel, err.orientation)
    pos[~np.isfinite(pos)], ang[~np.isfinite(ang)] = np.nan, np.nan
    return ToolErrorEstimate(pos, ang)


def joint_resolution(model=None) -> np.ndarray:
    """Joint angle per servo tick [rad] (6,): ``res / N`` with the model's reductions."""
    arm = kinematics_for(model).model
    return arm.ax12a["resolution"] / np.asarray(arm.reductions, dtype=float)


def required_reductions(delta=None, ticks: float = 1.0, model=None) -> np.ndarray:
    """Reduction ``N >= ticks * res / delta`` (6,) each joint needs to keep a ``ticks``-tick
    servo error inside its budget ``delta`` [rad] (default 4.3.4's). One tick is the
    budget's own convention: the wrist's 0.29° is one AX-12A tick at N = 1."""
    delta = _budget(delta)
    if (delta == 0).any():
        raise InputError(
            f"every joint's error budget delta must be above 0 rad for a finite "
            f"reduction, got {delta.tolist()}."
        )
    ticks = as_number("ticks", ticks, "a number of servo ticks", 0.0, 1e6)
    if ticks == 0:
        raise InputError("ticks must be a positive number of servo ticks, got 0.")
    return ticks * kinematics_for(model).model.ax12a["resolution"] / delta


def meets_repeatability(error: ToolErrorEstimate) -> bool:
    """True when every finite position error is <= 1.5 mm and every eigen angle <= 4° (4.3.4)."""
    if not isinstance(error, ToolErrorEstimate):
        raise InputError(
            f"meets_repeatability takes a ToolErrorEstimate (from linear_error, "
            f"monte_carlo or error_map), got {type(error).__name__}."
        )
    pos = np.asarray(error.position, dtype=float)
    ang = np.asarray(error.orientation, dtype=float)
    return bool(np.nanmax(pos) <= REPEATABILITY_POSITION[1] and np.nanmax(ang) <= REPEATABILITY_ORIENTATION)


def __getattr__(name: str):
    # ToolError, ToolErrorEstimate's name before the relayout (it is a result, not an exception)
    from meiosis_lab.deprecated import old_attribute  # absolute: importlib may alias this module

    return old_attribute(__name__, name)
