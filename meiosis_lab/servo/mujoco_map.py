"""Write identified servo parameters into a copy of the MuJoCo model.

For joint j behind a belt of reduction n_j, ``ServoParams.at_joint(n_j)`` gives eq. 7's
coefficients at the joint, and each goes where MuJoCo has it::

    dof_armature         = eta N^2 J                      reflected rotor inertia
    dof_damping          = eta N^2 (b + K^2 / R)          viscous + back-EMF (always there)
    dof_frictionloss     = tau_f n                        Coulomb friction
    actuator_gainprm[0]  = k = eta N n K kp / R           position actuator, ctrl = goal
    actuator_biasprm[:3] = (0, -k, -kv),  kv = eta N n K kd / R
    actuator_forcerange  = +-eta N K V / R                the control voltage saturates

with N = N_g n. The back-EMF damping is on the joint, not the actuator, so the force range
does not clip it: the real servo's saturated voltage limits ``kp e - kd q'`` but not the EMF.
MuJoCo's actuator force is then ``k (goal - q) - kv q'`` clipped to the force range, plus the
joint's damping and friction: eq. 7.
"""

from __future__ import annotations

import copy
import dataclasses

from ..checks import as_instance, check_known
from ..errors import InputError
from ..model import JOINTS, ArmModel
from .motor import ServoParams

__all__ = ["apply_servos", "servo_model"]


def apply_servos(model, servos, joints=JOINTS):
    """A copy of ``model.mj_model`` whose joints respond like ``servos``.

    Args:
        model: the ``ArmModel`` (for its reductions and names); it is not changed.
        servos: one ``ServoParams`` for every joint, or a dict joint name -> ``ServoParams``.
        joints: the joints to change when ``servos`` is one ``ServoParams``.

    Returns:
        A new ``mujoco.MjModel``.
    """
    model = as_instance("model", model, ArmModel, "an ArmModel (ml.load_model())")
    if isinstance(servos, ServoParams):
        if (
            isinstance(joints, str)
            or not isinstance(joints, (list, tuple))
            or not all(isinstance(j, str) for j in joints)
        ):
            raise InputError(f"joints must be a list of joint names from {JOINTS}, got {joints!r}.")
        servos = dict.fromkeys(joints, servos)
    if not isinstance(servos, dict) or not all(
        isinstance(k, str) and isinstance(v, ServoParams) for k, v in servos.items()
    ):
        raise InputError(
            f"servos must be a ServoParams or a dict joint name -> ServoParams, got {servos!r:.60}."
        )
    check_known("joint(s)", sorted(servos), JOINTS)
    mj = copy.deepcopy(model.mj_model)
    for name, servo in servos.items():
        c = servo.at_joint(float(model.reductions[JOINTS.index(name)]))
        dof, act = mj.joint(name).dofadr[0], mj.actuator(name).id
        mj.dof_armature[dof] = c.armature
        mj.dof_damping[dof] = c.damping
        mj.dof_frictionloss[dof] = c.friction
        mj.actuator_gainprm[act, 0] = c.kp
        mj.actuator_biasprm[act, :3] = (0.0, -c.kp, -c.kv)
        mj.actuator_forcerange[act] = (-c.force_limit, c.force_limit)
        mj.actuator_forcelimited[act] = 1
    return mj


def servo_model(model, servos, joints=JOINTS):
    """A copy of the ``ArmModel`` with ``apply_servos``'s MuJoCo model (for ``SimArm(model=)``)."""
    return dataclasses.replace(model, mj_model=apply_servos(model, servos, joints))
