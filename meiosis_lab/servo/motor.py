"""The AX-12A as a DC motor behind a 254:1 gearbox under proportional-derivative voltage control.

Derived again from first principles (report 5.13, eqs. 4-9), with the report's slips corrected.
Motor angle ``theta_m``, joint angle ``theta``; the servo's gearbox ``N_g`` (254:1) and the
joint's belt reduction ``n`` make ``theta_m = N theta`` with ``N = N_g n``::

    (4)  K i = J theta_m'' + b theta_m' + tau_m          torque balance on the rotor
    (5)  V   = R i + K theta_m'                          armature circuit, back-EMF
         tau_m = tau / (N eta)                           gearbox of efficiency eta
    (6)  i = (J N / K) theta'' + (b N / K) theta' + tau / (K N eta)
         V = (R J N / K) theta'' + (R b N / K + K N) theta' + R tau / (K N eta)
         PD:  V = kp_h (theta_d,h - theta_h) - kd_h theta_h',   theta_h = n theta (horn angle)
    (7)  multiplied by eta N K / R, at the joint:
         (eta N^2 J) theta'' + (eta N^2 (b + K^2/R) + eta N n K kd_h / R) theta'
             + (eta N n K kp_h / R) theta = (eta N n K kp_h / R) theta_d - tau

so the joint sees an armature ``a = eta N^2 J``, a damping ``c`` (rotor viscous + back-EMF +
derivative), a stiffness ``k`` and a torque limit ``eta N K V_max / R`` (the voltage saturates).

Slips corrected: eq. 6 of the report drops the ``1/K`` of the ``b_a`` and ``tau`` terms of
``i_a``; eq. 7 repeats ``R_a J_a N / K`` where ``R_a b_a N / K`` belongs; its PD law
``V = K_p (theta - theta_d) + K_d theta'`` is positive feedback unless the gains are negative,
which is why its eqs. 8-9 carry ``-K K_p`` and ``-K K_d``: here both gains are positive.
"""

from __future__ import annotations

import dataclasses
import math

from ..errors import InputError

__all__ = ["ServoParams", "JointServo"]


@dataclasses.dataclass(frozen=True)
class JointServo:
    """One servo's coefficients seen at a joint (eq. 7): ``M q'' + c q' + k q = k q_d - tau``.

    Attributes:
        armature: reflected rotor inertia ``eta N^2 J`` [kg m^2].
        damping: rotor viscous + back-EMF damping ``eta N^2 (b + K^2/R)`` [N m s/rad].
        kv: damping of the derivative term ``eta N n K kd_h / R`` [N m s/rad].
        kp: stiffness ``eta N n K kp_h / R`` [N m/rad].
        force_limit: largest torque the saturated voltage gives, ``eta N K V / R`` [N m].
        friction: Coulomb friction at the joint [N m].
    """

    armature: float
    damping: float
    kv: float
    kp: float
    force_limit: float
    friction: float

    def zeta_wn(self, load_inertia: float = 0.0):
        """``(zeta, omega_n [rad/s])`` with a rigid load of ``load_inertia`` [kg m^2] (eq. 9).

        ``omega_n^2 = k / (a + J_m)``, ``2 zeta omega_n = (c + kv) / (a + J_m)``.
        """
        inertia = self.armature + load_inertia
        wn = math.sqrt(self.kp / inertia)
        return (self.damping + self.kv) / (2 * inertia * wn), wn


@dataclasses.dataclass(frozen=True)
class ServoParams:
    """The physical parameters of one AX-12A (motor side, horn angle for the gains).

    Attributes:
        rotor_inertia: J [kg m^2] at the motor shaft.
        rotor_damping: b, viscous friction [N m s/rad] at the motor shaft.
        torque_constant: K [N m/A = V s/rad].
        resistance: R [ohm].
        efficiency: eta of the gearbox, in (0, 1].
        gear_ratio: N_g, motor turns per horn turn.
        kp: proportional gain [V per rad of horn error].
        kd: derivative gain [V s/rad of horn speed].
        voltage: supply V_max [V], the saturation of the control voltage.
        friction: Coulomb friction [N m] at the horn.
    """

    rotor_inertia: float
    rotor_damping: float
    torque_constant: float
    resistance: float
    efficiency: float
    gear_ratio: float
    kp: float
    kd: float = 0.0
    voltage: float = 12.0
    friction: float = 0.0

    def __post_init__(self):
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if not math.isfinite(value):
                raise InputError(f"servo parameter {field.name} = {value}; give a finite number.")
        positive = ("rotor_inertia", "torque_constant", "resistance", "gear_ratio", "kp", "voltage")
        for name in positive:
            if getattr(self, name) <= 0:
                raise InputError(f"servo parameter {name} = {getattr(self, name)} must be > 0.")
        if not 0 < self.efficiency <= 1:
            raise InputError(f"efficiency {self.efficiency} must be in (0, 1].")

    @classmethod
    def from_model(cls, model=None, joint: str = "joint1") -> ServoParams:
        """The AX-12A defaults of the model's ``<custom>`` block (README "AX-12A numbers").

        ``kp = V / (slope * resolution)``: the compliance slope's full voltage ``slope`` ticks
        from the goal; ``kd = 0`` (the AX-12A has no D term; its damping is the back-EMF);
        ``b = 0`` (the model's damping is all back-EMF); friction = the joint's
        ``frictionloss`` / its reduction.

        Args:
            model: an ``ArmModel`` (default the kit's).
            joint: the joint whose friction is read.
        """
        from ..model import JOINTS, custom_number, default_model

        model = model or default_model()
        mj, ax = model.mj_model, model.ax12a
        voltage = custom_number(mj, "ax12a_voltage")
        slope = custom_number(mj, "ax12a_compliance_slope")
        n = model.reductions[JOINTS.index(joint)]
        friction = mj.dof_frictionloss[mj.joint(joint).dofadr[0]] / n
        return cls(
            rotor_inertia=ax["rotor_inertia"],
            rotor_damping=0.0,
            torque_constant=ax["torque_constant"],
            resistance=ax["resistance"],
            efficiency=ax["efficiency"],
            gear_ratio=ax["gear_ratio"],
            kp=voltage / (slope * ax["resolution"]),
            kd=0.0,
            voltage=voltage,
            friction=float(friction),
        )

    def at_joint(self, reduction: float = 1.0) -> JointServo:
        """The coefficients of eq. 7 at a joint behind a belt of ``reduction`` n (1: the horn)."""
        if not (math.isfinite(reduction) and reduction > 0):
            raise InputError(f"reduction {reduction} must be a positive servo/joint ratio.")
        e, K, R, n = self.efficiency, self.torque_constant, self.resistance, reduction
        N = self.gear_ratio * n
        return JointServo(
            armature=e * N**2 * self.rotor_inertia,
            damping=e * N**2 * (self.rotor_damping + K**2 / R),
            kv=e * N * n * K * self.kd / R,
            kp=e * N * n * K * self.kp / R,
            force_limit=e * N * K * self.voltage / R,
            friction=self.friction * n,
        )

    def zeta_wn(self, load_inertia: float = 0.0, reduction: float = 1.0):
        """``(zeta, omega_n [rad/s])`` under a load [kg m^2] at the joint (eqs. 8-9)."""
        return self.at_joint(reduction).zeta_wn(load_inertia)

    def replace(self, **changes) -> ServoParams:
        """A copy with some parameters changed (``dataclasses.replace``)."""
        return dataclasses.replace(self, **changes)
