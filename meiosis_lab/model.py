"""The arm's MuJoCo model: the one source of every number of MEIOSIS.

``load_model`` compiles ``models/meiosis/meiosis.xml`` (or a scene that includes it) and reads
the lengths, limits, reductions and servo facts from the compiled ``mujoco.MjModel``; no
number of the arm is copied into Python. It also checks that the model still has the chain of
the report (5.2), so that a student who edits a number sees the mathematics follow, and one who
changes the structure gets a clear ``ModelError`` rather than wrong answers.
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import pathlib
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .chain_table import CHAIN, ChainTable
from .checks import as_array, as_text
from .errors import ModelError

__all__ = ["ArmModel", "load_model", "default_model", "model_path", "JOINTS", "LENGTHS"]

JOINTS = CHAIN.joints
LENGTHS = CHAIN.lengths
# The chain of the report (5.2), from the one table: each joint's axis, and the axis along which
# each body's position carries a length (link6 sits at the wrist centre r5: no length).
_AXES = tuple(CHAIN.joint_axis_vector(i) for i in range(6))
_LINK_AXIS = tuple(a if body else None for a, body in zip(CHAIN.link_axes, CHAIN.length_bodies))
_BODIES = CHAIN.bodies
_AX12A = (
    "gear_ratio",
    "stall_torque",
    "no_load_speed",
    "mass",
    "resolution",
    "rotor_inertia",
    "resistance",
    "torque_constant",
    "efficiency",
)


def model_path(name: str = "meiosis.xml") -> pathlib.Path:
    """Path of a file of the arm's model folder, in a checkout or an installed package."""
    here = pathlib.Path(__file__).resolve().parent
    for folder in (here / "models" / "meiosis", here.parent / "models" / "meiosis"):
        if (folder / name).exists():
            return folder / name
    raise ModelError(f"cannot find models/meiosis/{name} next to the package ({here}).")


@dataclasses.dataclass(frozen=True, eq=False)
class ArmModel:
    """The compiled model and the numbers the kit's mathematics reads from it.

    Attributes:
        mj_model: the compiled ``mujoco.MjModel``.
        path: the MJCF file it was compiled from.
        lengths: link lengths ``lb, l1, l2, l3, l4, l5`` [m] (report 4.3.5.a, 5.2).
        limits: joint limits [rad], shape (6, 2), rows ``(lower, upper)`` (report 4.3.6.a).
        reductions: external gear ratio after each AX-12A, shape (6,): a joint turn of 1 rad
            is a servo-horn turn of ``reduction`` rad.
        ax12a: the servo's datasheet and derived numbers, from the model's ``<custom>`` block.
        marker_tip: the marker tip in the tool frame [m], shape (3,).
        gripper_width_range: finger gap at the closed and the open limit [m], shape (2,).
        home: the ``home`` keyframe's joint angles [rad], shape (6,).
    """

    mj_model: Any
    path: pathlib.Path
    lengths: dict
    limits: np.ndarray
    reductions: np.ndarray
    ax12a: dict
    marker_tip: np.ndarray
    gripper_width_range: np.ndarray
    home: np.ndarray
    joint_ids: tuple
    qpos_ids: np.ndarray
    dof_ids: np.ndarray

    @property
    def chain(self) -> ChainTable:
        """The chain's structure (report 5.2): joint axes, bodies, where each length runs."""
        return CHAIN

    @property
    def joint_speed_limit(self) -> np.ndarray:
        """Each joint's top speed [rad/s], shape (6,): the AX-12A's no-load speed through its reduction."""
        return self.ax12a["no_load_speed"] / self.reductions

    def numeric(self, name: str, default: float | None = None) -> float | np.ndarray:
        """The model's ``<custom>`` number ``name``; ``ModelError`` if it has none (see ``custom_number``)."""
        name = as_text("name", name, "the name of a <custom> number ('ax12a_stall_torque')")
        fallback: float | np.ndarray | None = None
        if default is not None:
            given = as_array("default", default, None, "the number to return if it is missing")
            fallback = float(given) if given.ndim == 0 else given
        return custom_number(self.mj_model, name, fallback)

    @functools.cached_property
    def digest(self) -> str:
        """SHA-256 of every number of the compiled model: the key of generated-code caches."""
        import mujoco

        h = hashlib.sha256()
        for name in sorted(dir(self.mj_model)):
            if name.startswith("_"):
                continue
            value = getattr(self.mj_model, name, None)
            if isinstance(value, np.ndarray) and value.dtype.kind in "fiub":
                h.update(name.encode())
                h.update(np.ascontiguousarray(value).tobytes())
        h.update(mujoco.__version__.encode())
        return h.hexdigest()

    def width_to_finger(self, width: ArrayLike) -> np.ndarray:
        """Finger joint position [m] that gives a pad gap of ``width`` [m] (linear coupling)."""
        w0, w1 = self.gripper_width_range
        lo, hi = self._finger_range
        return lo + (as_array("width", width, None, "finger gaps [m]") - w0) * (hi - lo) / (w1 - w0)

    def finger_to_width(self, finger: ArrayLike) -> np.ndarray:
        """Pad gap [m] of the finger joint position ``finger`` [m]."""
        w0, w1 = self.gripper_width_range
        lo, hi = self._finger_range
        return w0 + (as_array("finger", finger, None, "finger positions [m]") - lo) * (w1 - w0) / (hi - lo)

    @property
    def _finger_range(self):
        return self.mj_model.jnt_range[self.mj_model.joint("finger_left").id]


def _require(model, kind, name):
    import mujoco

    index = mujoco.mj_name2id(model, getattr(mujoco.mjtObj, f"mjOBJ_{kind.upper()}"), name)
    if index < 0:
        raise ModelError(
            f"the model has no {kind} named '{name}'; the kit needs it (see models/meiosis/README.md)."
        )
    return index


def _check_chain(model, body_ids, joint_ids):
    import mujoco

    for k, (b, j) in enumerate(zip(body_ids, joint_ids)):
        if model.jnt_type[j] != mujoco.mjtJoint.mjJNT_HINGE or model.jnt_bodyid[j] != b:
            raise ModelError(f"joint{k + 1} must be the hinge of body {_BODIES[k]}.")
        if not np.allclose(model.jnt_axis[j], _AXES[k], atol=1e-12):
            raise ModelError(
                f"joint{k + 1} axis is {model.jnt_axis[j]}, the report's chain (5.2) needs {_AXES[k]}."
            )
        if not np.allclose(model.body_quat[b], (1, 0, 0, 0), atol=1e-12):
            raise ModelError(
                f"body {_BODIES[k]} is rotated (quat {model.body_quat[b]}); the "
                f"chain's frames are parallel at q = 0."
            )
        pos = model.body_pos[b].copy()
        axis = _LINK_AXIS[k]
        if axis is not None:
            pos[axis] = 0.0
        if np.abs(pos).max() > 1e-12 or not np.allclose(model.jnt_pos[j], 0, atol=1e-12):
            raise ModelError(
                f"body {_BODIES[k]} has a link offset {model.body_pos[b]}; the "
                f"report's arm has none (4.3.2.b)."
            )
        if not model.jnt_limited[j]:
            raise ModelError(f"joint{k + 1} has no range; give it the report's limits (4.3.6.a).")


def custom_number(model, name: str, default=None):
    """The model's ``<custom><numeric name=...>`` value (a float, or an array if it has several).

    The one checked way to read a ``<custom>`` number: a missing name is a ``ModelError`` (or
    ``default`` when one is given), never the wrong number.

    Args:
        model: a compiled ``mujoco.MjModel``.
        name: the numeric's name, e.g. ``"ax12a_stall_torque"``.
        default: returned when the model has no such numeric; ``None`` raises instead.
    """
    import mujoco

    index = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_NUMERIC, name)
    if index < 0:
        if default is not None:
            return default
        raise ModelError(
            f"the model's <custom> block has no numeric '{name}' (models/meiosis/"
            f"README.md lists the numbers the kit reads)."
        )
    adr, size = model.numeric_adr[index], model.numeric_size[index]
    values = model.numeric_data[adr : adr + size]
    return float(values[0]) if size == 1 else values.copy()


def load_model(path: str | pathlib.Path | None = None) -> ArmModel:
    """Compile the arm's MJCF and read its numbers.

    Args:
        path: an MJCF file (the arm, or a scene that includes it); default the kit's
            ``models/meiosis/meiosis.xml``.

    Returns:
        ArmModel with ``.mj_model``, ``.lengths`` (dict, m) and ``.limits`` ((6, 2) rad).

    Raises:
        ModelError: the file does not compile or its chain is not the report's.
    """
    import mujoco

    path = pathlib.Path(path) if path is not None else model_path()
    try:
        model = mujoco.MjModel.from_xml_path(str(path))
    except ValueError as exc:
        raise ModelError(f"MuJoCo cannot compile {path}: {exc}") from exc
    body_ids = [_require(model, "body", b) for b in _BODIES]
    joint_ids = tuple(_require(model, "joint", j) for j in JOINTS)
    _check_chain(model, body_ids, joint_ids)

    data = mujoco.MjData(model)
    qpos_ids = model.jnt_qposadr[list(joint_ids)]
    data.qpos[qpos_ids] = 0.0
    mujoco.mj_kinematics(model, data)
    tool, link6 = _require(model, "site", "tool"), body_ids[5]
    offset = data.site_xpos[tool] - data.xpos[link6]
    if abs(offset[0]) > 1e-12 or abs(offset[2]) > 1e-12:
        raise ModelError(
            f"the tool site is off the wrist's y axis by {offset} m; the chain "
            f"(5.2) puts it at [0, l5, 0] from the wrist centre."
        )
    if not np.allclose(data.site_xmat[tool], data.xmat[link6], atol=1e-12):
        raise ModelError("the tool site is rotated against link6; its frame must be T6.")
    lengths = {
        name: float(model.body_pos[b][axis])
        for name, b, axis in zip(LENGTHS, body_ids, _LINK_AXIS)
        if axis is not None
    }
    lengths["l5"] = float(offset[1])

    marker = _require(model, "site", "marker_tip")
    marker_tip = data.xmat[link6].reshape(3, 3).T @ (data.site_xpos[marker] - data.site_xpos[tool])
    home = _home(model, qpos_ids)
    return ArmModel(
        mj_model=model,
        path=path,
        lengths=lengths,
        limits=model.jnt_range[list(joint_ids)].copy(),
        reductions=np.array([custom_number(model, f"reduction_{j}") for j in JOINTS]),
        ax12a={name: custom_number(model, f"ax12a_{name}") for name in _AX12A},
        marker_tip=marker_tip,
        gripper_width_range=_gripper_widths(model),
        home=home,
        joint_ids=joint_ids,
        qpos_ids=qpos_ids,
        dof_ids=model.jnt_dofadr[list(joint_ids)].copy(),
    )


def _home(model, qpos_ids):
    import mujoco

    key = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, "home")
    if key < 0:
        raise ModelError("the model has no 'home' keyframe.")
    return model.key_qpos[key][qpos_ids].copy()


def _gripper_widths(model):
    import mujoco

    data = mujoco.MjData(model)
    pads = [_require(model, "site", s) for s in ("finger_left_pad", "finger_right_pad")]
    fingers = [_require(model, "joint", f) for f in ("finger_left", "finger_right")]
    widths = []
    for side in (0, 1):
        for f in fingers:
            data.qpos[model.jnt_qposadr[f]] = model.jnt_range[f][side]
        mujoco.mj_kinematics(model, data)
        widths.append(np.linalg.norm(data.site_xpos[pads[0]] - data.site_xpos[pads[1]]))
    return np.array(widths)


@functools.lru_cache(maxsize=1)
def default_model() -> ArmModel:
    """The kit's own model, compiled once per process."""
    return load_model()
