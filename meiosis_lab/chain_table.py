"""The chain of the report (5.2) as data: the one place its structure is written.

Joint i turns about an axis of the frame before it, and link i runs along an axis of its frame::

    T1 = Rz(q1)   T2 = T1 Rx(q2)   T3 = T2 Rx(q3)   T4 = T3 Ry(q4)   T5 = T4 Rx(q5)   T6 = T5 Ry(q6)

    r1 = [0, 0, lb]            r2 = r1 + T1 [0, 0, l1]    r3 = r2 + T2 [0, l2, 0]
    r4 = r3 + T3 [0, l3, 0]    r5 = r4 + T4 [0, l4, 0]    r6 = r5 + T5 [0, l5, 0]

The MJCF carries lengths lb ... l4 as the positions of bodies link1 ... link5 (each in its parent's
frame) and l5 as the tool site's offset from link6, which sits at the wrist centre r5.
``ArmModel.chain`` is this table; the model check, the symbolic chain and the calibration read it.
"""

from __future__ import annotations

import dataclasses

__all__ = ["ChainTable", "CHAIN"]


@dataclasses.dataclass(frozen=True)
class ChainTable:
    """The chain's structure.

    Attributes:
        joints: joint names in the MJCF, joint1 ... joint6.
        bodies: the body each joint turns, link1 ... link6.
        lengths: the link lengths' names, lb, l1, ..., l5 [m].
        joint_axes: the axis (0 = x, 1 = y, 2 = z) of the frame before joint i that it turns about.
        link_axes: the axis of frame T_{i} (T_0 the base) along which length i runs.
        length_bodies: the body whose position carries length i (``None``: the tool site's offset).
    """

    joints: tuple = ("joint1", "joint2", "joint3", "joint4", "joint5", "joint6")
    bodies: tuple = ("link1", "link2", "link3", "link4", "link5", "link6")
    lengths: tuple = ("lb", "l1", "l2", "l3", "l4", "l5")
    joint_axes: tuple = (2, 0, 0, 1, 0, 1)
    link_axes: tuple = (2, 2, 1, 1, 1, 1)
    length_bodies: tuple = ("link1", "link2", "link3", "link4", "link5", None)

    def joint_axis_vector(self, i: int) -> tuple:
        """Joint ``i`` (0-based)'s axis as a unit vector of the frame before it."""
        return tuple(1.0 if k == self.joint_axes[i] else 0.0 for k in range(3))

    def link_vector(self, i: int, value):
        """Length ``i`` (0-based) as a 3-vector ``[.., value, ..]`` along its axis (value: m or a symbol)."""
        return [value if k == self.link_axes[i] else 0 for k in range(3)]


CHAIN = ChainTable()
