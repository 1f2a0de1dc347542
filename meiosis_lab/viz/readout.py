"""The pendant's read-out: the tool's pose vector, where the gripper points in words, warnings.

Shown below the pendant's controls and computed from the measured arm when one is attached
(else from the goal): the pose vector ``[x, y, z, roll, pitch, yaw]`` [mm, deg] (report
4.4.2.a), where the gripper points and how its jaws lie in words (``orientation_words``, issue
18), the manipulability ``|det J|`` and a warning near a singularity or a joint limit.
"""

from __future__ import annotations

import html

import numpy as np

from ..kinematics import fk
from ..orientation import orientation_words
from ..pose import pose_to_vector
from ..singularity import singularities

__all__ = ["NEAR_LIMIT", "readout_html"]

NEAR_LIMIT = 5.0  # [deg] a joint this close to a limit gets a warning


def readout_html(pendant) -> str:
    """The read-out of ``pendant`` (a ``Teach``) as HTML."""
    q = pendant.measured if pendant.arm is not None else pendant.goal
    p, R = fk(q, model=pendant.model)
    vector = pose_to_vector(p, R) + 0.0  # + 0.0: no "-0.0"
    s = singularities(q, model=pendant.model)
    near = [f"near the {name} singularity" for name in s.near()]
    lo, hi = np.degrees(pendant.model.limits).T
    qd = np.degrees(q)
    near += [
        f"q{k + 1} within {NEAR_LIMIT:.0f}° of its limit"
        for k in range(6)
        if min(qd[k] - lo[k], hi[k] - qd[k]) < NEAR_LIMIT and hi[k] - lo[k] < 360 - 1e-6
    ]
    where = "measured" if pendant.arm is not None else "tool pose"
    text = (
        f"{where} [x y z (mm), roll pitch yaw (°)]: <code>"
        + " ".join(f"{v:.1f}" for v in vector)
        + "</code><br>"
        + f"<b>the gripper is {html.escape(orientation_words(R, at=p * 1e3))}</b> "
        "(the yellow arrow)<br>" + f"manipulability |det J| = {float(s.manipulability) * 1e6:.1f} cm³"
    )
    if near:
        text += "<br><span style='color:#b05000'>⚠ " + "; ".join(near) + "</span>"
    return text
