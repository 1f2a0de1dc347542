"""The arm's mathematics, derived with sympy from the chain of the report (5.2-5.5).

Every function keeps symbols for the arm's numbers; ``meiosis_lab.kinematics`` substitutes the
MuJoCo model's values and turns the result into cached numeric code.
"""

from . import dynamics as dynamics  # the equations of motion (report 5.5): meiosis_lab.symbolic.dynamics
from .chain import Chain, chain, jacobian, joint_symbols, kinematics_program, length_symbols
from .inverse import InverseKinematics, ik_program, inverse_kinematics, wrist_matrix

__all__ = [
    "Chain",
    "chain",
    "jacobian",
    "joint_symbols",
    "length_symbols",
    "kinematics_program",
    "InverseKinematics",
    "inverse_kinematics",
    "ik_program",
    "wrist_matrix",
]
