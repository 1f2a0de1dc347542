"""The AX-12A servo: its DC-motor + gearbox + PD model (report 5.13, eqs. 4-7, corrected), its
own compliance controller, step-response analysis (eq. 8), identification over several
inertial loads (eqs. 9-10) and the mapping of the result into the MuJoCo model.
"""

from .compliance import compliance_kp, compliance_torque
from .csvio import COLUMNS, read_csv, write_csv
from .fit import StepFit, fit_step
from .identify import Identification, identify
from .motor import JointServo, ServoParams
from .mujoco_map import apply_servos, servo_model
from .samples import DataError, StepData, check_samples
from .step import StepMetrics, overshoot_from_zeta, step_metrics, step_response, zeta_from_overshoot

__all__ = [
    "COLUMNS",
    "DataError",
    "Identification",
    "JointServo",
    "ServoParams",
    "StepData",
    "StepFit",
    "StepMetrics",
    "apply_servos",
    "check_samples",
    "compliance_kp",
    "compliance_torque",
    "fit_step",
    "identify",
    "overshoot_from_zeta",
    "read_csv",
    "step_metrics",
    "step_response",
    "servo_model",
    "write_csv",
    "zeta_from_overshoot",
]
