"""Bring-up, as ``meiosis-lab hw scan | set-id | calibrate`` runs it: find servos, give them
IDs, and measure each servo's zero offset and direction.

Calibration is two steps per servo, with torque off so the joints move by hand:

1. direction: read the ticks, turn the joint a little in its positive direction (the model's
   axis, right-hand rule; the viewer shows it), read again: ``calibrate_direction``;
2. offset: put the joint at a known angle ``q_ref`` (the ``home`` keyframe's, with the jig; the
   gripper closed) and read the ticks: ``calibrate_offset`` gives the ticks at angle 0,
   ``offset = ticks - direction * reduction * q_ref / resolution``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Iterable

from ...errors import HardwareError, InputError
from .bus import Bus
from .bus_errors import NoReplyError
from .servo_mounting import SERVOS, ServoMounting, save_calibration
from .control_table import ControlTable as CT, baud_register_for
from .servo_map import servo_spans

__all__ = ["ScanHit", "ScanProgress", "scan", "scan_baudrates", "set_id", "Calibrator",
           "calibrate_direction", "calibrate_offset", "guided_calibration"]

_SCAN_LATENCY_MS = 2  # [ms] SDK latency while scanning: a missing ID costs 2 x about 6 ms
_SCAN_PINGS = 2  # attempts per ID: one late reply on a busy host must not hide a servo


@dataclasses.dataclass(frozen=True)
class ScanHit:
    """A servo found by ``scan``: bus speed [bit/s], ID, model number (12: AX-12A)."""

    baudrate: int
    id: int
    model_number: int | None


@dataclasses.dataclass(frozen=True)
class ScanProgress:
    """Passed to ``scan``'s callback after each ping: where the scan is and what it found."""

    baudrate: int
    id: int
    done: int
    total: int
    found: tuple


# Bus speeds [bit/s] an AX-12A can be set to that every serial adapter driver offers; used where
# the termios module (Linux and macOS) is not there to list the system's speeds (Windows).
_COMMON_BAUDRATES = (1_000_000, 500_000, 400_000, 250_000, 200_000, 115_200, 57_600, 19_200, 9_600)


def scan_baudrates() -> tuple[int, ...]:
    """Bus speeds [bit/s] both an AX-12A (2 Mbps / (n + 1), at most 1 Mbps, within 3 %) and
    dynamixel-sdk accept, fastest first (on Windows: the common ones, ``_COMMON_BAUDRATES``)."""
    try:
        import termios  # Linux and macOS only; imported here so the package imports on Windows
    except ImportError:
        return tuple(r for r in _COMMON_BAUDRATES if _ax12_accepts(r))
    from dynamixel_sdk import PortHandler

    handler = PortHandler("")
    rates = sorted({int(n[1:]) for n in dir(termios) if n.startswith("B") and n[1:].isdigit()},
                   reverse=True)
    return tuple(bps for bps in rates
                 if 9600 <= bps <= 1_000_000 and _ax12_accepts(bps) and handler.getCFlagBaud(bps) > 0)


def _ax12_accepts(bps: int) -> bool:
    try:
        baud_register_for(bps)
    except InputError:
        return False
    return True


def scan(port: str, baudrates: Iterable[int] | None = None, ids: Iterable[int] = range(254),
         progress: Callable[[ScanProgress], None] | None = None,
         latency_ms: int = _SCAN_LATENCY_MS) -> list[ScanHit]:
    """Ping every ID at every bus speed.

    Args:
        port: serial device.
        baudrates: speeds to try [bit/s] (default ``scan_baudrates()``).
        ids: IDs to ping (default 0..253).
        progress: called with a ``ScanProgress`` after each ping.
        latency_ms: dynamixel-sdk latency during the scan [ms].

    Returns:
        Every servo that answered, in scan order.
    """
    rates = tuple(baudrates) if baudrates is not None else scan_baudrates()
    ids = tuple(ids)
    hits: list[ScanHit] = []
    total, done = len(rates) * len(ids), 0
    with Bus(port, rates[0], retries=_SCAN_PINGS, latency_ms=latency_ms) as bus:
        for bps in rates:
            bus.set_baudrate(bps)
            for servo_id in ids:
                try:
                    bus.ping(servo_id)
                except NoReplyError:
                    pass
                else:
                    bus.retries = 3  # a servo is there: be patient with it
                    try:
                        model = bus.read(servo_id, CT.MODEL_NUMBER, tolerate=0x7F)
                    except HardwareError:
                        model = None  # status return level 0 answers PING only
                    bus.retries = _SCAN_PINGS
                    hits.append(ScanHit(bps, servo_id, model))
                done += 1
                if progress is not None:
                    progress(ScanProgress(bps, servo_id, done, total, tuple(hits)))
    return hits


def set_id(bus: Bus, old: int, new: int) -> None:
    """Give the servo at ID ``old`` the ID ``new`` (EEPROM), after checking ``new`` is free.

    Raises:
        NoReplyError: no servo answers at ``old``, or none at ``new`` afterwards.
        HardwareError: another servo already answers at ``new``.
    """
    CT.ID.check(new)
    bus.ping(old)
    if new == old:
        return
    try:
        bus.ping(new)
    except NoReplyError:
        pass
    else:
        raise HardwareError(f"ID {new} is taken: another servo answers there. Choose a free ID "
                            f"(`meiosis-lab hw scan` lists them) or unplug that servo.")
    try:
        bus.write(old, CT.ID, new)
    except NoReplyError:
        pass  # the servo may answer from its new ID, which the SDK does not wait for
    bus.ping(new)


def calibrate_direction(before: int, after: int, min_ticks: int = 20) -> int:
    """+1 if the ticks grew while the joint turned in its positive direction, -1 if they fell.

    Raises:
        InputError: the joint moved less than ``min_ticks``: turn it further.
    """
    if abs(after - before) < min_ticks:
        raise InputError(f"the servo moved {after - before:+d} ticks; turn the joint at least "
                         f"{min_ticks} ticks in "
                         f"its positive direction and read again.")
    return 1 if after > before else -1


def calibrate_offset(ticks: int, q_ref: float, reduction: float, resolution: float,
                     direction: int) -> float:
    """The tick reading at joint angle 0, from a reading ``ticks`` at angle ``q_ref``
    [rad; m for the gripper finger]: ``ticks - direction * reduction * q_ref / resolution``."""
    return float(ticks - direction * reduction * q_ref / resolution)


class Calibrator:
    """Calibration steps on a bus, one servo at a time (for the CLI and the notebook).

    Args:
        bus: an open ``Bus``.
        model: the ``ArmModel``.
        calibration: where to start (IDs included); default ``ServoMounting.default(model)``.
    """

    def __init__(self, bus: Bus, model, calibration: ServoMounting | None = None) -> None:
        self.bus, self.model = bus, model
        self.calibration = calibration or ServoMounting.default(model)
        self.spans = dict(zip(SERVOS, servo_spans(model)))

    def begin(self) -> None:
        """Torque off on every servo, so the joints turn by hand."""
        self.bus.sync_write(CT.TORQUE_ENABLE, {i: 0 for i in self.calibration.ids})

    def read_ticks(self, name: str) -> int:
        """Present position [ticks] of servo ``name`` (``joint1`` .. ``gripper``)."""
        return self.bus.read(self.calibration[name].id, CT.PRESENT_POSITION)

    def record_direction(self, name: str, before: int, after: int) -> int:
        """Step 1: store the direction measured from two readings; returns it."""
        direction = calibrate_direction(before, after)
        self.calibration = self.calibration.replace(name, direction=direction)
        return direction

    def record_zero(self, name: str, q_ref: float | None = None) -> float:
        """Step 2: with the joint at ``q_ref`` [rad] (default: home keyframe; gripper: closed,
        finger 0 m), store the offset; returns it [ticks]."""
        if q_ref is None:
            q_ref = 0.0 if name == "gripper" else float(self.model.home[SERVOS.index(name)])
        reduction, resolution, _, _ = self.spans[name]
        offset = calibrate_offset(self.read_ticks(name), q_ref, reduction, resolution,
                                  self.calibration[name].direction)
        self.calibration = self.calibration.replace(name, offset=round(offset, 3))
        return offset

    def save(self, path) -> None:
        """Write the calibration atomically (``save_calibration``)."""
        save_calibration(self.calibration, path)


def guided_calibration(calibrator: Calibrator, ask: Callable[[str, str, str], None],
                       names: Iterable[str] = SERVOS) -> ServoMounting:
    """Walk through both steps for each servo, as ``meiosis-lab hw calibrate`` does.

    Args:
        calibrator: a ``Calibrator`` on an open bus.
        ask: ``ask(name, step, message)`` shows ``message`` and returns once the person has
            done it; ``step`` is ``"start"`` (hold the joint still), ``"turn"`` (turn it a
            little in its positive direction) or ``"reference"`` (put it at its reference).
        names: the servos to calibrate.

    Returns:
        The new calibration (also in ``calibrator.calibration``); save it with ``save``.
    """
    import math

    calibrator.begin()
    for name in names:
        ask(name, "start", f"{name}: torque is off. Hold the joint still, then go on.")
        before = calibrator.read_ticks(name)
        ask(name, "turn", f"{name}: turn it a little in its positive direction (right-hand "
                          f"rule about its axis), then go on.")
        calibrator.record_direction(name, before, calibrator.read_ticks(name))
        where = ("close the gripper fully" if name == "gripper" else
                 f"put it at {math.degrees(calibrator.model.home[SERVOS.index(name)]):.1f} deg, "
                 f"its home angle (use the jig)")
        ask(name, "reference", f"{name}: {where}, then go on.")
        calibrator.record_zero(name)
    return calibrator.calibration
