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
import math
from collections.abc import Callable, Iterable

from ...checks import as_callable, as_choice, as_instance, as_integer, as_items, as_number, as_text
from ...errors import HardwareError, InputError
from .bus import RETRIES, Bus
from .bus_errors import CorruptReplyError, NoReplyError
from .control_table import ControlTable as CT
from .control_table import baud_register_for
from .reply_wait import LATE_MOST, LATE_WAIT
from .servo_map import servo_spans
from .servo_mounting import SERVOS, ServoMounting, save_calibration

__all__ = [
    "ScanHit",
    "CORRUPT_ID",
    "DUPLICATE_ID",
    "ScanProgress",
    "scan",
    "scan_baudrates",
    "set_id",
    "Calibrator",
    "calibrate_direction",
    "calibrate_offset",
    "guided_calibration",
]

_SCAN_LATENCY_MS = 2  # [ms] SDK latency while scanning: a missing ID costs 2 x about 6 ms
_SCAN_PINGS = 2  # attempts per ID: one late reply on a busy host must not hide a servo
# [s] the longest wait for a late PING reply while scanning: a busy host's stalls are already left
# out of each timeout (reply_wait.stall_aware); the growing waits a servo that is there gets
# (reply_wait.late_wait) made every missing ID cost about 40 ms instead of 14
_SCAN_LATE_MOST = LATE_WAIT
_SLOWEST_BPS = 7_843  # [bit/s] the AX-12A's slowest speed, baud-rate register 254
_LONGEST_LATENCY_MS = 255  # [ms] the FTDI latency timer's largest setting
_MAX_TICK = CT.PRESENT_POSITION.high  # [ticks] the largest position reading
_REF_RANGE = 4 * math.pi  # [rad] a reference angle beyond two turns is a slip
_MAX_REDUCTION = 1000.0  # a gear ratio beyond this is a slip
_RESOLUTION = (1e-6, 2 * math.pi)  # [rad a tick] (gripper: [m a tick]) plausible resolutions


@dataclasses.dataclass(frozen=True)
class ScanHit:
    """A servo found by ``scan``: bus speed [bit/s], ID, model number (12: AX-12A; None if it
    could not be read), and ``problem``: None for a clean answer, else what is wrong in words
    (``CORRUPT_ID``, ``DUPLICATE_ID``)."""

    baudrate: int
    id: int
    model_number: int | None
    problem: str | None = None


CORRUPT_ID = (
    "its replies were corrupt every time: two servos may share this ID (their replies "
    "collide), or the line is noisy; connect the servos one at a time and give each "
    "its own ID (`meiosis-lab hw set-id`)"
)
DUPLICATE_ID = (
    "more than one servo answers to this ID; connect them one at a time and give "
    "each its own ID (`meiosis-lab hw set-id`)"
)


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
    rates = sorted({int(n[1:]) for n in dir(termios) if n.startswith("B") and n[1:].isdigit()}, reverse=True)
    return tuple(
        bps
        for bps in rates
        if 9600 <= bps <= 1_000_000 and _ax12_accepts(bps) and handler.getCFlagBaud(bps) > 0
    )


def _ax12_accepts(bps: int) -> bool:
    try:
        baud_register_for(bps)
    except InputError:
        return False
    return True


def scan(
    port: str,
    baudrates: Iterable[int] | None = None,
    ids: Iterable[int] = range(254),
    progress: Callable[[ScanProgress], None] | None = None,
    latency_ms: int = _SCAN_LATENCY_MS,
) -> list[ScanHit]:
    """Ping every ID at every bus speed.

    Args:
        port: serial device.
        baudrates: speeds to try [bit/s] (default ``scan_baudrates()``).
        ids: IDs to ping (default 0..253).
        progress: called with a ``ScanProgress`` after each ping.
        latency_ms: dynamixel-sdk latency during the scan [ms].

    Returns:
        Every servo that answered, in scan order; an ID whose replies were corrupt, or that more
        than one servo answered, is reported with its ``problem`` and the scan goes on.

    Raises:
        InputError: before the port is opened, for a port that is not a name, a speed an
            AX-12A cannot run at, an ID outside 0..253, a ``progress`` that cannot be called.
    """
    port = _port_name(port)
    rates = (
        scan_baudrates()
        if baudrates is None
        else tuple(
            _baudrate(f"baudrates[{k}]", b)
            for k, b in enumerate(as_items("baudrates", baudrates, 64, "a list of bus speeds [bit/s]"))
        )
    )
    ids = tuple(
        as_integer(f"ids[{k}]", i, "a servo ID", 0, CT.ID.high)
        for k, i in enumerate(as_items("ids", ids, 254, "a list of servo IDs"))
    )
    as_callable("progress", progress, "a function progress(ScanProgress), or None", True)
    latency_ms = as_integer("latency_ms", latency_ms, "the SDK latency [ms]", 1, _LONGEST_LATENCY_MS)
    if not rates or not ids:
        raise InputError(
            f"scan needs at least one bus speed and one ID; got baudrates {list(rates)} and ids {list(ids)}."
        )
    hits: list[ScanHit] = []
    total, done = len(rates) * len(ids), 0
    with Bus(port, rates[0], retries=_SCAN_PINGS, latency_ms=latency_ms) as bus:
        bus.late_most = _SCAN_LATE_MOST
        for bps in rates:
            bus.set_baudrate(bps)
            for servo_id in ids:
                try:
                    bus.ping(servo_id, tolerate=0x7F)  # an alarm is no reason to stop a scan
                except NoReplyError:
                    pass
                except CorruptReplyError:
                    hits.append(ScanHit(bps, servo_id, None, CORRUPT_ID))
                else:
                    problem = DUPLICATE_ID if bus.stray_bytes() else None
                    bus.retries, bus.late_most = RETRIES, LATE_MOST  # a servo is there: be patient
                    try:
                        model = bus.read(servo_id, CT.MODEL_NUMBER, tolerate=0x7F)
                    except HardwareError:
                        model = None  # status return level 0 answers PING only
                    bus.retries, bus.late_most = _SCAN_PINGS, _SCAN_LATE_MOST
                    hits.append(ScanHit(bps, servo_id, model, problem))
                done += 1
                if progress is not None:
                    progress(ScanProgress(bps, servo_id, done, total, tuple(hits)))
    return hits


def _port_name(port) -> str:
    """``port`` as a serial device name, or ``InputError``."""
    port = as_text("port", port, "the serial port's name ('/dev/ttyUSB0', 'COM3')")
    if not port.strip() or "\0" in port:
        raise InputError(f"port must name a serial device ('/dev/ttyUSB0', 'COM3'), got {port!r}.")
    return port


def _baudrate(name: str, bps) -> int:
    """``bps`` [bit/s] as an int that an AX-12A can run at (the e-manual's 7 843 bit/s ..
    1 Mbps, within 3 % of 2 000 000 / (n + 1)), or ``InputError``."""
    bps = as_integer(name, bps, "a bus speed [bit/s]", _SLOWEST_BPS, 1_000_000)
    baud_register_for(bps)
    return bps


def set_id(bus: Bus, old: int, new: int) -> None:
    """Give the servo at ID ``old`` the ID ``new`` (EEPROM), after checking ``new`` is free.

    Raises:
        InputError: ``bus`` is not a ``Bus``, or an ID is not one of 0..253 (nothing sent).
        NoReplyError: no servo answers at ``old``, or none at ``new`` afterwards.
        HardwareError: another servo already answers at ``new``.
    """
    as_instance("bus", bus, Bus, "an open Bus (meiosis_lab.hardware.Bus)")
    old = as_integer("old", old, "the servo's present ID", 0, CT.ID.high)
    new = as_integer("new", new, "the servo's new ID", 0, CT.ID.high)
    bus.ping(old)
    if new == old:
        return
    try:
        bus.ping(new)
    except NoReplyError:
        pass
    else:
        raise HardwareError(
            f"ID {new} is taken: another servo answers there. Choose a free ID "
            f"(`meiosis-lab hw scan` lists them) or unplug that servo."
        )
    try:
        bus.write(old, CT.ID, new)
    except NoReplyError:
        pass  # the servo may answer from its new ID, which the SDK does not wait for
    bus.ping(new)


def calibrate_direction(before: int, after: int, min_ticks: int = 20) -> int:
    """+1 if the ticks grew while the joint turned in its positive direction, -1 if they fell.

    Raises:
        InputError: the joint moved less than ``min_ticks``: turn it further; or a reading is
            not a tick count 0..1023.
    """
    before = as_integer("before", before, "a position reading [ticks]", 0, _MAX_TICK)
    after = as_integer("after", after, "a position reading [ticks]", 0, _MAX_TICK)
    min_ticks = as_integer("min_ticks", min_ticks, "a tick count", 1, _MAX_TICK)
    if abs(after - before) < min_ticks:
        raise InputError(
            f"the servo moved {after - before:+d} ticks; turn the joint at least "
            f"{min_ticks} ticks in "
            f"its positive direction and read again."
        )
    return 1 if after > before else -1


def calibrate_offset(ticks: int, q_ref: float, reduction: float, resolution: float, direction: int) -> float:
    """The tick reading at joint angle 0, from a reading ``ticks`` at angle ``q_ref``
    [rad; m for the gripper finger]: ``ticks - direction * reduction * q_ref / resolution``.

    Args:
        ticks: the position reading [ticks], 0..1023.
        q_ref: the joint's angle at that reading [rad] (gripper: finger [m]), within two turns.
        reduction: the gear ratio after the servo, in (0, 1000].
        resolution: the servo's angle a tick [rad] (gripper: [m]), in [1e-6, 2 pi].
        direction: +1 or -1 (``calibrate_direction``).

    Raises:
        InputError: an argument outside its range, naming it (so the offset is never NaN).
    """
    ticks = as_integer("ticks", ticks, "a position reading [ticks]", 0, _MAX_TICK)
    q_ref = as_number("q_ref", q_ref, "the reference angle [rad]", -_REF_RANGE, _REF_RANGE)
    reduction = as_number("reduction", reduction, "a gear ratio", 0.0, _MAX_REDUCTION, above=True)
    resolution = as_number("resolution", resolution, "the angle a tick [rad]", *_RESOLUTION)
    direction = as_integer("direction", direction, "the direction (+1 or -1)", -1, 1)
    if direction == 0:
        raise InputError("direction must be +1 or -1 (calibrate_direction), got 0.")
    return float(ticks - direction * reduction * q_ref / resolution)


class Calibrator:
    """Calibration steps on a bus, one servo at a time (for the CLI and the notebook).

    Args:
        bus: an open ``Bus``.
        model: the ``ArmModel``.
        calibration: where to start (IDs included); default ``ServoMounting.default(model)``.
    """

    def __init__(self, bus: Bus, model, calibration: ServoMounting | None = None) -> None:
        as_instance("bus", bus, Bus, "an open Bus (meiosis_lab.hardware.Bus)")
        as_instance("calibration", calibration, ServoMounting, "a Calibration, or None", True)
        self.bus, self.model = bus, model
        self.calibration = calibration or ServoMounting.default(model)
        self.spans = dict(zip(SERVOS, servo_spans(model)))

    def begin(self) -> None:
        """Torque off on every servo, so the joints turn by hand."""
        self.bus.sync_write(CT.TORQUE_ENABLE, dict.fromkeys(self.calibration.ids, 0))

    def read_ticks(self, name: str) -> int:
        """Present position [ticks] of servo ``name`` (``joint1`` .. ``gripper``)."""
        name = as_choice("name", name, SERVOS)
        return self.bus.read(self.calibration[name].id, CT.PRESENT_POSITION)

    def record_direction(self, name: str, before: int, after: int) -> int:
        """Step 1: store the direction measured from two readings; returns it."""
        name = as_choice("name", name, SERVOS)
        direction = calibrate_direction(before, after)
        self.calibration = self.calibration.replace(name, direction=direction)
        return direction

    def record_zero(self, name: str, q_ref: float | None = None) -> float:
        """Step 2: with the joint at ``q_ref`` [rad] (default: home keyframe; gripper: closed,
        finger 0 m), store the offset; returns it [ticks]."""
        name = as_choice("name", name, SERVOS)
        if q_ref is None:
            q_ref = 0.0 if name == "gripper" else float(self.model.home[SERVOS.index(name)])
        reduction, resolution, _, _ = self.spans[name]
        offset = calibrate_offset(
            self.read_ticks(name), q_ref, reduction, resolution, self.calibration[name].direction
        )
        self.calibration = self.calibration.replace(name, offset=round(offset, 3))
        return offset

    def save(self, path) -> None:
        """Write the calibration atomically (``save_calibration``)."""
        save_calibration(self.calibration, path)


def guided_calibration(
    calibrator: Calibrator, ask: Callable[[str, str, str], None], names: Iterable[str] = SERVOS
) -> ServoMounting:
    """Walk through both steps for each servo, as ``meiosis-lab hw calibrate`` does.

    Args:
        calibrator: a ``Calibrator`` on an open bus.
        ask: ``ask(name, step, message)`` shows ``message`` and returns once the person has
            done it; ``step`` is ``"start"`` (hold the joint still), ``"turn"`` (turn it a
            little in its positive direction) or ``"reference"`` (put it at its reference).
        names: the servos to calibrate.

    Returns:
        The new calibration (also in ``calibrator.calibration``); save it with ``save``.

    Raises:
        InputError: before anything is sent, for a ``calibrator`` that is not a ``Calibrator``,
            an ``ask`` that cannot be called, or a name not in ``SERVOS``.
    """
    as_instance("calibrator", calibrator, Calibrator, "a Calibrator(bus, model)")
    as_callable("ask", ask, "a function ask(name, step, message)")
    names = tuple(
        as_choice(f"names[{k}]", n, SERVOS)
        for k, n in enumerate(as_items("names", names, 64, "a list of servo names"))
    )
    calibrator.begin()
    for name in names:
        ask(name, "start", f"{name}: torque is off. Hold the joint still, then go on.")
        before = calibrator.read_ticks(name)
        ask(
            name,
            "turn",
            f"{name}: turn it a little in its positive direction (right-hand "
            f"rule about its axis), then go on.",
        )
        calibrator.record_direction(name, before, calibrator.read_ticks(name))
        where = (
            "close the gripper fully"
            if name == "gripper"
            else f"put it at {math.degrees(calibrator.model.home[SERVOS.index(name)]):.1f} deg, "
            f"its home angle (use the jig)"
        )
        ask(name, "reference", f"{name}: {where}, then go on.")
        calibrator.record_zero(name)
    return calibrator.calibration
