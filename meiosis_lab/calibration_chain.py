"""The arm's chain with calibration parameters: the marker tip and its parameter Jacobian.

``tip_chain`` computes ``T1 = Rz(q1) ... T6 = T5 Ry(q6)`` (report 5.2) with link lengths and a
marker tip that ``calibration.calibrate`` identifies, and the Jacobian of the tip w.r.t. them:
``d tip / d dq_i = a_i x (tip - o_i)`` (joint axis ``a_i`` through ``o_i``) and
``d tip / d l_j = `` the unit direction of link vector ``j`` in the base frame. The chain's
structure is read from ``chain_table.CHAIN``.
"""

from __future__ import annotations

import numpy as np

from .chain_table import CHAIN
from .checks import as_array, as_number
from .kinematics import check_q
from .rotations import rotx, roty, rotz

__all__ = ["axis_world", "tip_chain"]

_AXES = CHAIN.joint_axes  # joint axes z, x, x, y, x, y of the chain (report 5.2)
_ROT = tuple((rotx, roty, rotz)[a] for a in _AXES)


def tip_chain(q, lengths, tip):
    """Marker tip (..., 3) [m], rotation (..., 3, 3) and parameter Jacobian (..., 3, 13) of
    the chain ``T1 = Rz(q1) ... T6 = T5 Ry(q6)`` with ``lengths`` (6,) [m] and a tip ``tip`` [m]
    along the tool's y axis, at true angles ``q`` (..., 6) [rad]."""
    q = check_q(q)
    lengths = as_array("lengths", lengths, (6,), "link lengths lb..l5 [m]", largest=100.0)
    tip = as_number("tip", tip, "the marker tip along the tool's y axis [m]", -100.0, 100.0)
    vectors = [np.array(CHAIN.link_vector(i, float(v)), float) for i, v in enumerate(lengths)]
    T = np.broadcast_to(np.eye(3), q.shape[:-1] + (3, 3))
    frames, origins, p = [], [], np.zeros(q.shape[:-1] + (3,)) + vectors[0]  # r1
    links = vectors[1:5] + [np.zeros(3), np.zeros(3)]  # joints 5 and 6 sit at the wrist centre
    for i in range(6):
        T = T @ _ROT[i](q[..., i])
        frames.append(T)
        origins.append(p)
        p = p + T @ links[i]
    p = p + frames[4] @ vectors[5]  # r6 = r5 + T5 [0, l5, 0]
    y6 = frames[5][..., :, 1]
    point = p + tip * y6
    J = np.zeros(q.shape[:-1] + (3, 13))
    for i in range(6):
        J[..., :, i] = np.cross(frames[i][..., :, _AXES[i]], point - origins[i])
    J[..., 2, 6] = J[..., 2, 7] = 1.0  # lb, l1 along the base axis
    for j, f in zip(range(8, 12), (1, 2, 3, 4)):  # l2..l5 along y of T2..T5
        J[..., :, j] = frames[f][..., :, 1]
    J[..., :, 12] = y6
    return point, frames[5], J


def axis_world(q, i):
    """Joint ``i``'s axis (..., 3) in the base frame at angles ``q`` (..., 6) [rad]: the column
    ``a_i`` of ``T_i`` that its rotation turns about."""
    T = np.broadcast_to(np.eye(3), q.shape[:-1] + (3, 3))
    for k in range(i + 1):
        T = T @ _ROT[k](q[..., k])
    return T[..., :, _AXES[i]]
