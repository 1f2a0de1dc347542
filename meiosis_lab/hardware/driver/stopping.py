"""Stopping ``RealArm`` safely: the emergency stop, parking on the rest pose, closing.

An arm whose torque goes off where it stands falls: joint 2 dropped 280 ticks in 1.5 s, and on a
real arm the shoulder hits the table. So ``close`` first parks the arm slowly on ``REST``, where
the gears' friction holds it with the torque off, then switches the torque off and closes the
port; it never raises (an unplugged adapter, a refusal, a fault: torque off all the same).
"""

from __future__ import annotations

import numpy as np

from ...errors import HardwareError, InputError, MeiosisError
from .control_table import ControlTable as CT
from .motion import shortest_duration
from .port import TermiosError
from .protocol import BROADCAST_ID

__all__ = ["REST", "PARK_SPEED", "broadcast_torque_off", "park_duration", "close_safely"]

PARK_SPEED = 0.25  # fraction of ``max_speed`` a park uses
# The rest pose (chosen): upper arm leaning back, elbow folded onto its stop. There gravity
# presses the elbow into its stop and needs less torque at joints 2 and 5 than their gearbox
# friction holds (0.024 and 0.017 N m against 0.056 N m; arm.holding_torque), so with torque
# off the arm stays put instead of falling onto the table.
REST = np.radians([0.0, 130.0, -150.0, 0.0, -80.0, 0.0])


def broadcast_torque_off(bus, times: int = 1) -> None:
    """Torque off on every servo on the bus, one broadcast packet ``times`` times; a failed
    send is ignored (the emergency stop must not raise while the port is open)."""
    for _ in range(times):
        try:
            bus.write(BROADCAST_ID, CT.TORQUE_ENABLE, 0)
        except HardwareError:
            pass


def park_duration(q, present, max_speed) -> float:
    """How long [s] a park from ``present`` to ``q`` [rad] (6,) takes at ``PARK_SPEED`` of the
    joints' ``max_speed`` [rad/s] (6,): one second at least."""
    if np.shape(q) != (6,):
        raise InputError(f"q must be six joint angles [rad], got shape {np.shape(q)}.")
    return max(1.0, shortest_duration(np.asarray(q) - present, np.asarray(max_speed) * PARK_SPEED))


def close_safely(arm) -> None:
    """Park ``arm`` (a ``RealArm``) unless it is stopped or limp, torque off, close the port;
    never raises."""
    bus = arm.bus
    if not bus.is_open:
        return
    try:
        if not arm.stopped and all(arm._read(i, CT.TORQUE_ENABLE) for i in arm.ids[:6]):
            try:
                arm.park()
            except MeiosisError:
                pass  # parking failed (a fault, a refusal): torque off all the same
        bus.write(BROADCAST_ID, CT.TORQUE_ENABLE, 0)
    except (MeiosisError, OSError, TermiosError):
        pass
    finally:
        try:
            bus.close()
        except (MeiosisError, OSError, TermiosError):
            pass
