"""Calibration (report 4.3.3.a): joint zero offsets and link lengths from measured tool points.

The arm reports joint angles ``q``; its true angles are ``q + dq`` (zero offsets ``dq`` [rad])
and its true link lengths ``l + dl`` [m]. Measured marker-tip positions ``y_k`` (dots the marker
makes at known points, or any other 3-D measurement) at reported angles ``q_k`` determine them
by nonlinear least squares (Gauss-Newton):

    min_x  sum_k |y_k - tip(q_k + dq; l + dl)|^2,   x = (dq_1..dq_6, dl_b, dl_1..dl_5, d_tip),

with the Jacobian of the chain (report 5.2) w.r.t. the parameters:
``d tip / d dq_i = a_i x (tip - o_i)`` (joint axis ``a_i`` through ``o_i``) and
``d tip / d l_j = `` the unit direction of link vector ``j`` in the base frame. Measured tool
rotations, if given, add ``log(R_k R(q_k + dq)^T) ~ -sum_i a_i dq_i``.

Some parameters never show in tip positions: ``lb`` and ``l1`` both point along the base axis
(only ``lb + l1`` appears), ``l5`` and the marker length both along the tool's y axis, and the
tip lies on axis 6, so ``dq6`` needs rotation measurements. The columns are scaled to unit norm
and a singular value below ``rcond`` times the largest marks such a combination: its singular
vector is named, and the step is the minimum-norm one in the determined subspace.
Parameter covariance: ``s^2 (A^T A)^+`` with ``s^2 = RSS / (m - rank)``.
"""

from __future__ import annotations

import dataclasses
import os
import pathlib
import shutil
import sys
import tempfile
import weakref

import numpy as np

from .atomic import write_atomic
from .calibration_chain import axis_world, tip_chain
from .chain_table import CHAIN
from .checks import as_array, as_instance, as_number, as_path, check_known
from .errors import InputError, ModelError
from .identifiability import describe_null, sparse_basis
from .kinematics import check_q, kinematics_for
from .model import LENGTHS, load_model
from .rotations import axis_angle, check_rotation, rotz

__all__ = [
    "PARAMETERS",
    "ARM",
    "Calibration",
    "tip_chain",
    "calibrate",
    "validate",
    "apply_calibration",
    "save",
    "load",
    "for_arm",
]

PARAMETERS = tuple(f"dq{i}" for i in range(1, 7)) + tuple(f"d{n}" for n in LENGTHS) + ("dtip", "base_yaw")
ARM = PARAMETERS[:13]  # the default: everything but the measuring frame's yaw


def _nominal(model):
    arm = kinematics_for(model).model
    return np.array([arm.lengths[n] for n in LENGTHS]), float(arm.marker_tip[1])


@dataclasses.dataclass
class Calibration:
    """An identified calibration.

    Attributes:
        offsets: joint zero offsets [rad] (6,): true angle = reported angle + offset.
        lengths: link lengths lb..l5 [m] (dict); tip: marker tip along the tool's y axis [m].
        base_yaw: rotation [rad] about the base axis of the measuring frame (the sheet).
        std: 1-sigma uncertainty of each parameter of ``PARAMETERS`` [rad or m] (13,).
        residual: RMS position residual [m]; rank: of the scaled Jacobian; condition: its
            largest over its smallest kept singular value (of the determined part).
        unidentifiable: the parameter combinations the measurements cannot determine.
    """

    offsets: np.ndarray
    lengths: dict
    tip: float
    base_yaw: float = 0.0
    std: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(len(PARAMETERS)))
    residual: float = 0.0
    rank: int = len(PARAMETERS)
    condition: float = 1.0
    unidentifiable: list = dataclasses.field(default_factory=list)

    def tool(self, q):
        """Calibrated marker tip (..., 3) [m] and rotation at reported angles ``q`` [rad]."""
        point, R, _ = tip_chain(check_q(q) + self.offsets, [self.lengths[n] for n in LENGTHS], self.tip)
        Rz = rotz(self.base_yaw)
        return point @ Rz.T, Rz @ R


def calibrate(
    q,
    points,
    rotations=None,
    model=None,
    params=ARM,
    sigma_p: float = 1e-4,
    sigma_r: float = 0.0017,
    rcond: float = 1e-6,
    iterations: int = 20,
) -> Calibration:
    """Identify offsets and lengths from measured marker-tip points (report 4.3.3.a).

    Args:
        q: reported joint angles [rad], (K, 6).
        points: measured marker-tip positions [m], (K, 3), base frame.
        rotations: optional measured tool rotations (K, 3, 3) (e.g. the chisel's direction).
        params: the names of ``PARAMETERS`` to identify (the rest stay nominal); add
            ``"base_yaw"`` when the measuring frame's rotation about the base axis is unknown.
        sigma_p, sigma_r: measurement noise [m], [rad]: weights of positions and rotations.
        rcond: relative singular value below which a combination counts as undetermined.
    """
    q = check_q(q)
    points = as_array("points", points, None, "measured marker-tip points (K, 3) [m]")
    if not isinstance(params, (list, tuple)) or not all(isinstance(p, str) for p in params):
        raise InputError(f"params must be a list of names from {PARAMETERS}, got {params!r}.")
    sigma_p = as_number("sigma_p", sigma_p, "a position noise [m]", 0.0, 1.0, above=True)
    sigma_r = as_number("sigma_r", sigma_r, "a rotation noise [rad]", 0.0, 10.0)
    rcond = as_number("rcond", rcond, "a relative singular value", 0.0, 1.0, above=True)
    iterations = int(as_number("iterations", iterations, "a number of iterations", 1, 1000))
    if rotations is not None and not sigma_r > 0:
        raise InputError("sigma_r must be a positive rotation noise [rad] to weight the rotations; got 0.")
    if (
        q.ndim != 2
        or points.shape != (len(q), 3)
        or not np.isfinite(points).all()
        or (rotations is not None and check_rotation(rotations).shape != (len(q), 3, 3))
    ):
        raise InputError(
            f"give K reported configurations q (K, 6) [rad], K measured points "
            f"(K, 3) [m] and optionally K rotations (K, 3, 3); got q {q.shape}, "
            f"points {points.shape}."
        )
    check_known("calibration parameter(s)", params, PARAMETERS)
    idx = [PARAMETERS.index(p) for p in params]
    m = 3 * len(q) + (3 * len(q) if rotations is not None else 0)
    if m < len(idx):
        raise InputError(
            f"{len(q)} measurements give {m} equations for {len(idx)} parameters; "
            f"measure at least {int(np.ceil(len(idx) / 3))} points."
        )
    (lengths0, tip0), x = _nominal(model), np.zeros(len(PARAMETERS))
    for _ in range(iterations):
        point, R, J13 = tip_chain(q + x[:6], lengths0 + x[6:12], tip0 + x[12])
        Rz = rotz(x[13])
        point, R, J13 = point @ Rz.T, Rz @ R, Rz @ J13
        J = np.concatenate([J13, np.cross([0.0, 0.0, 1.0], point)[..., None]], axis=-1)
        r = ((points - point) / sigma_p).ravel()
        A = J.reshape(-1, len(PARAMETERS))[:, idx] / sigma_p
        if rotations is not None:
            w = axis_angle(np.asarray(rotations) @ np.swapaxes(R, -1, -2))
            r = np.concatenate([r, (w[0] * w[1][:, None]).ravel() / sigma_r])
            Jw = np.zeros((len(q), 3, len(PARAMETERS)))
            for i in range(6):
                Jw[:, :, i] = axis_world(q + x[:6], i) @ Rz.T
            Jw[:, 2, 13] = 1.0
            A = np.vstack([A, Jw.reshape(-1, len(PARAMETERS))[:, idx] / sigma_r])
        scale = np.linalg.norm(A, axis=0)
        dead = scale <= 1e-9 * scale.max()  # a column that is zero up to rounding
        scale[dead] = np.inf  # -> a zero column, its step zero
        U, s, Vt = np.linalg.svd(A / scale, full_matrices=False)
        keep = s > rcond * s[0]
        step = (Vt[keep].T @ ((U[:, keep].T @ r) / s[keep])) / scale
        x[idx] += step
        if np.abs(step).max() < 1e-12:
            break
    dof = max(m - int(keep.sum()), 1)
    s2 = float(r @ r) / dof
    cov = (Vt[keep].T / s[keep] ** 2) @ Vt[keep] / np.outer(scale, scale) * s2
    std = np.zeros(len(PARAMETERS))
    std[idx] = np.sqrt(np.maximum(np.diag(cov), 0.0))
    names = [PARAMETERS[i] for i in idx]
    return Calibration(
        offsets=x[:6].copy(),
        lengths={n: float(v) for n, v in zip(LENGTHS, lengths0 + x[6:12])},
        tip=float(tip0 + x[12]),
        base_yaw=float(x[13]),
        std=std,
        residual=float(np.sqrt(np.mean(np.sum((points - point) ** 2, -1)))),
        rank=int(keep.sum()),
        condition=float(s[0] / s[keep][-1]),
        unidentifiable=[describe_null(v, names) for v in sparse_basis(Vt[~keep])],
    )


def validate(calibration: Calibration, q, points, rotations=None) -> dict:
    """Tool accuracy of a calibration on held-out measurements: ``position`` errors [m] (K,)
    and, with rotations, ``orientation`` eigen angles [rad] (K,), and their maxima."""
    from .rotations import eigen_angle

    calibration = _calibration(calibration)
    point, R = calibration.tool(q)
    points = as_array("points", points, (None, 3), "measured marker-tip points (K, 3) [m]")
    if points.shape != point.reshape(-1, 3).shape:
        raise InputError(
            f"points must be one measured point a configuration: {len(points)} "
            f"points for q of shape {np.shape(point)[:-1]}."
        )
    out = {"position": np.linalg.norm(points - point.reshape(-1, 3), axis=-1)}
    if rotations is not None:
        rotations = check_rotation(rotations, "rotations")
        if rotations.shape != (len(points), 3, 3):
            raise InputError(
                f"rotations must be one rotation a point, shape ({len(points)}, 3, 3); got {rotations.shape}."
            )
        out["orientation"] = eigen_angle(rotations, R.reshape(-1, 3, 3))
    if not len(points):
        raise InputError("validate needs at least one measurement; got none.")
    out.update({f"max_{k}": float(v.max()) for k, v in list(out.items())})
    return out


def apply_calibration(calibration: Calibration, model=None):
    """A calibrated ``ArmModel`` copy: the MJCF's link bodies moved to the identified lengths
    (``link1.z = lb``, ``link2.z = l1``, ``link3..5.y = l2..l4``, gripper by ``dl5``, marker tip
    site by ``dtip``) and recompiled through ``load_model``, so kinematics follows. The offsets
    are not lengths: add ``calibration.offsets`` to reported angles (``Calibration.tool``).

    The copy's MJCF is written to a temporary folder that is removed when the returned model
    is garbage-collected, or when the interpreter exits."""
    import mujoco

    calibration = _calibration(calibration)
    arm = kinematics_for(model).model
    spec = mujoco.MjSpec.from_file(str(arm.path))
    L0, tip0 = _nominal(model)
    for name, axis, key in zip(CHAIN.length_bodies, CHAIN.link_axes, CHAIN.lengths):
        if name is not None:  # lb..l4 on link1..link5; l5 moves the gripper (below)
            spec.body(name).pos[axis] = calibration.lengths[key]
    spec.body("gripper").pos[1] += calibration.lengths["l5"] - L0[5]
    spec.site("marker_tip").pos[1] += calibration.tip - tip0
    folder = pathlib.Path(tempfile.mkdtemp(prefix="meiosis-calibrated-"))
    path = folder / arm.path.name
    try:
        path.write_text(spec.to_xml())
        calibrated = load_model(path)
    except ModelError as exc:
        shutil.rmtree(folder, ignore_errors=True)
        raise ModelError(f"the calibrated model does not compile: {exc}") from exc
    except BaseException:
        shutil.rmtree(folder, ignore_errors=True)
        raise
    # the folder lives as long as the model (its ``path`` is read again, e.g. to recalibrate):
    # removed when the model is collected, or at the latest when the interpreter exits
    weakref.finalize(calibrated, shutil.rmtree, str(folder), True)
    return calibrated


def save(calibration: Calibration, path) -> pathlib.Path:
    """Write ``[offsets]`` (rad, per joint), ``[lengths]`` (m) and ``[fit]`` to a TOML file
    atomically (``atomic.write_atomic``)."""
    import tomli_w

    calibration = _calibration(calibration)
    path = as_path("path", path)
    doc = {
        "offsets": {f"joint{i + 1}": float(v) for i, v in enumerate(calibration.offsets)},
        "lengths": {
            **{k: float(v) for k, v in calibration.lengths.items()},
            "marker_tip": float(calibration.tip),
        },
        "frame": {"base_yaw": float(calibration.base_yaw)},
        "fit": {
            "residual_m": calibration.residual,
            "rank": calibration.rank,
            "condition": calibration.condition,
            "std": [float(v) for v in calibration.std],
            "unidentifiable": list(calibration.unidentifiable),
        },
    }
    write_atomic(path, tomli_w.dumps(doc))
    return path


def load(path) -> Calibration:
    """Read a calibration TOML written by ``save``; ``InputError`` names what is missing."""
    if sys.version_info >= (3, 11):
        import tomllib
    else:  # Python 3.10
        import tomli as tomllib
    path = as_path("path", path)
    try:
        doc = tomllib.loads(path.read_text())
        offsets = np.array([float(doc["offsets"][f"joint{i}"]) for i in range(1, 7)])
        lengths = {n: float(doc["lengths"][n]) for n in LENGTHS}
        tip = float(doc["lengths"]["marker_tip"])
        fit = doc.get("fit", {})
        calibration = Calibration(
            offsets,
            lengths,
            tip,
            float(doc.get("frame", {}).get("base_yaw", 0.0)),
            std=np.array(fit.get("std", [0.0] * len(PARAMETERS)), float),
            residual=float(fit.get("residual_m", 0.0)),
            rank=int(fit.get("rank", 13)),
            condition=float(fit.get("condition", 1.0)),
            unidentifiable=list(fit.get("unidentifiable", [])),
        )
    except (OSError, KeyError, ValueError, TypeError, AttributeError) as exc:
        raise InputError(
            f"{path} is not a calibration file ([offsets] joint1..joint6 in rad, "
            f"[lengths] lb..l5 and marker_tip in m): {exc!r}."
        ) from exc
    return _calibration(calibration, path)


def _calibration(calibration, where=None) -> Calibration:
    """``calibration`` if it is a ``Calibration`` of finite offsets (6,) [rad], lengths lb..l5
    and tip [m], else ``InputError`` (``where``: the file it was read from)."""
    calibration = as_instance(
        "calibration", calibration, Calibration, "a Calibration (from calibrate or load)"
    )
    source = f" read from {where}" if where is not None else ""
    as_array(f"the calibration's offsets{source}", calibration.offsets, (6,), "six joint offsets [rad]")
    if not isinstance(calibration.lengths, dict) or set(calibration.lengths) != set(LENGTHS):
        raise InputError(
            f"the calibration's lengths{source} must be a dict of {LENGTHS} [m]; got {calibration.lengths!r}."
        )
    as_array(
        f"the calibration's lengths{source}",
        [calibration.lengths[n] for n in LENGTHS],
        (6,),
        "link lengths [m]",
        largest=100.0,
    )
    as_number(f"the calibration's tip{source}", calibration.tip, "a marker tip [m]", -100, 100)
    as_number(f"the calibration's base_yaw{source}", calibration.base_yaw, "an angle [rad]")
    return calibration


def for_arm(calibration, model=None):
    """What ``RealArm`` and ``SimArm`` take of their ``kinematic_calibration`` argument.

    The arm applies it at its boundary: a commanded angle ``q`` becomes the servo goal
    ``q - offsets`` and a servo reading ``r`` becomes ``q = r + offsets`` (true = reported +
    offset, as ``calibrate`` identifies it), and its kinematics (``move_to``'s IK) use the
    identified lengths through ``apply_calibration``. ``base_yaw`` belongs to the measuring
    frame (the sheet), not to the arm, and is not applied.

    Args:
        calibration: None, a ``Calibration``, or the path of a TOML file written by ``save``.
        model: the arm's ``ArmModel`` (default: the kit's).

    Returns:
        ``(calibration or None, offsets [rad] (6,), kinematic model)``: zeros and ``model``
        itself when ``calibration`` is None.
    """
    from .model import default_model

    model = model or default_model()
    if calibration is None:
        return None, np.zeros(6), model
    if not isinstance(calibration, Calibration):
        if not isinstance(calibration, (str, os.PathLike)):
            raise InputError(
                f"kinematic_calibration must be None, a Calibration or the path of "
                f"a calibration TOML file, got {type(calibration).__name__}."
            )
        calibration = load(calibration)
    calibration = _calibration(calibration)
    offsets = np.asarray(calibration.offsets, dtype=float)
    if offsets.shape != (6,) or not np.isfinite(offsets).all():
        raise InputError(f"the calibration's offsets must be six finite angles [rad], got {offsets!r}.")
    return calibration, offsets.copy(), apply_calibration(calibration, model)


def __getattr__(name: str):
    # chain, tip_chain's name before the relayout (it collided with symbolic.chain)
    from meiosis_lab.deprecated import old_attribute  # absolute: importlib may alias this module

    return old_attribute(__name__, name)
