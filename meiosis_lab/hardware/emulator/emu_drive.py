"""The emulated AX-12A's drive: the torque its controller commands and the friction of its gears.

**Joint mode** (the AX-12A e-manual, "Compliance Margin / Slope", "Punch"). The servo has no
PID: it drives its motor with a share of its torque limit that depends on the position error
``e = goal - present`` [ticks], the curve of ``meiosis_lab.servo.compliance``: nothing within the
compliance margin, then at least the punch, rising over the compliance slope to the torque
limit. The margin and slope registers come in pairs: the CW pair acts while the horn is on the
CW side of its goal (``e > 0``: it must turn CCW), the CCW pair on the other side. The slope is
used as its representative value, as the e-manual's table says: 0-3 act as 2, 4-7 as 4, ...,
128-254 as 128. At margin 0, punch 0 and slope 32 this is the model's ``kp`` exactly (README
"kp": full torque 32 ticks from the goal).

**Wheel mode** (CW = CCW angle limit = 0). The goal is ignored; the moving speed register is the
motor's output, 0-1023 of 1023, bit 10 set for CW. The servo applies that share of its stall
torque and the motor's own back-EMF damping (the model's joint damping, the datasheet's
torque-speed line) sets the speed: unloaded, that share of the no-load speed, endlessly.

**Gear friction when back-driven.** The model's gearbox efficiency ``eta`` (README
``ax12a_efficiency``) says the horn gets ``eta`` of the motor's power; the model's stall torque
already carries it. When the load drives the motor instead (the servo brakes: the torque its
motor makes, command plus back-EMF damping, opposes the motion), the gear train again passes
only ``eta`` of the power, now from the horn to the motor: the horn must give ``|tau| / eta^2``
for the ``eta |tau|``-sized torque the model assumed, so ``(1 / eta^2 - 1) |tau|`` more is lost
in the gears, as Coulomb friction on top of the model's ``frictionloss``. This is what stops an
unloaded base joint without ringing: a spur gearbox of 254:1 is hard to back-drive.
"""

from __future__ import annotations

import numpy as np

from ...servo.compliance import compliance_ramp
from ..driver.control_table import DIRECTION_BIT
from ..driver.control_table import ControlTable as CT

__all__ = ["DriveRegisters", "representative_slope", "drive_torque", "braking_friction", "is_wheel_mode"]

_SLOPE_STEPS = (1, 7)  # the e-manual's 7 slope steps: representative values 2**1 .. 2**7


def representative_slope(value):
    """The compliance slope [ticks] the servo uses for a slope register value (0-254)."""
    v = np.maximum(np.asarray(value, dtype=float), 1.0)
    return 2.0 ** np.clip(np.floor(np.log2(v)), *_SLOPE_STEPS)


def is_wheel_mode(servo) -> bool:
    """Whether a servo's angle limits put it in wheel mode (CW = CCW = 0)."""
    return servo.get(CT.CW_ANGLE_LIMIT) == 0 and servo.get(CT.CCW_ANGLE_LIMIT) == 0


class DriveRegisters:
    """The drive settings of n servos, latched from their registers (arrays of shape (n,))."""

    def __init__(self, n: int) -> None:
        self.margin = np.zeros((n, 2))  # [ticks] CW, CCW
        self.slope = np.full((n, 2), 2.0**5)  # [ticks] CW, CCW (the factory default's value)
        self.punch = np.zeros(n)  # of 1023
        self.wheel = np.zeros(n, dtype=bool)
        self.output = np.zeros(n)  # wheel mode: signed share of the stall torque, + = CCW
        self.derive(np.zeros(n), np.zeros(n))

    def derive(self, stall, limit) -> None:
        """Fix the torques for the steps to come: ``stall``, each servo's stall torque at the
        present supply (wheel mode's full output), and ``limit``, the most it may apply (its
        torque limit), in any one unit."""
        self.limit = np.asarray(limit, dtype=float)
        self.wheel_torque = np.clip(self.output * stall, -self.limit, self.limit)
        self.any_wheel = bool(self.wheel.any())

    def latch(self, k: int, servo) -> None:
        """Read servo ``k``'s compliance, punch and wheel-mode registers."""
        self.margin[k] = servo.get(CT.CW_COMPLIANCE_MARGIN), servo.get(CT.CCW_COMPLIANCE_MARGIN)
        self.slope[k] = representative_slope(
            [servo.get(CT.CW_COMPLIANCE_SLOPE), servo.get(CT.CCW_COMPLIANCE_SLOPE)]
        )
        self.punch[k] = servo.get(CT.PUNCH)
        self.wheel[k] = is_wheel_mode(servo)
        raw = servo.get(CT.MOVING_SPEED)
        share = (raw & (DIRECTION_BIT - 1)) / (DIRECTION_BIT - 1)
        self.output[k] = -share if raw & DIRECTION_BIT else share


def drive_torque(regs: DriveRegisters, error_ticks):
    """The torque each servo commands, in the units given to ``regs.derive``.

    Args:
        regs: the latched registers, derived.
        error_ticks: ``goal - present`` in the servo's ticks (+ = the goal lies CCW), shape (n,).

    Returns:
        Torque, + = CCW at the horn, ``|tau| <= limit``.
    """
    e = np.asarray(error_ticks, dtype=float)
    ccw_side = e <= 0  # on the CCW side of the goal: the CCW margin and slope act
    share = compliance_ramp(
        np.abs(e),
        np.where(ccw_side, regs.margin[:, 1], regs.margin[:, 0]),
        np.where(ccw_side, regs.slope[:, 1], regs.slope[:, 0]),
        regs.punch,
    )
    joint = np.copysign(share * regs.limit, e)
    return np.where(regs.wheel, regs.wheel_torque, joint) if regs.any_wheel else joint


def braking_friction(motor, velocity, efficiency: float, still):
    """Extra gear friction of back-driven servos (same units as ``motor``), >= 0.

    A servo is back-driven while its joint moves against its motor's torque. The loss is
    counted on the part of that torque which brakes the joint's motion, ``motor`` less what
    holds the static load: the load itself is left to the compliance curve (MuJoCo's friction
    is soft, so a load held by the gears would creep on after the servo stopped; a loaded servo
    settles where the e-manual's curve holds it, as before). At rest (at or below ``still``)
    only the model's friction acts, so a servo's own torque never sticks it.

    Args:
        motor: the braking torque each servo's motor makes at its joint (command + back-EMF
            damping, less the load it holds).
        velocity: each joint's velocity.
        efficiency: the gearbox efficiency ``eta`` (0..1].
        still: speeds at or below which a joint counts as at rest.
    """
    braking = (np.multiply(motor, velocity) < 0) & (np.abs(velocity) > still)
    return np.where(braking, (1.0 / efficiency**2 - 1.0) * np.abs(motor), 0.0)
