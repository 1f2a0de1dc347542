"""``meiosis-lab hw scan | set-id | calibrate | emulate``: bring up the real arm.

meiosis-lab hw emulate                       # prints "port: /dev/pts/N", serves until Ctrl-C
meiosis-lab hw scan /dev/ttyUSB0             # every ID at every bus speed
meiosis-lab hw set-id /dev/ttyUSB0 1 4       # the servo at ID 1 becomes ID 4
meiosis-lab hw calibrate /dev/ttyUSB0 calibration.toml
"""

from __future__ import annotations

import json
import sys

__all__ = ["add_arguments", "run"]


def add_arguments(parser) -> None:
    """The sub-commands and options of ``meiosis-lab hw``."""
    hw = parser.add_subparsers(dest="hw", required=True, metavar="ACTION")
    scan = hw.add_parser("scan", help="ping IDs 0-253 at every bus speed")
    scan.add_argument(
        "port", help="serial device: /dev/ttyUSB0 (Linux), COM3 (Windows), /dev/tty.usbserial-* (macOS)"
    )
    scan.add_argument(
        "--baudrate",
        type=int,
        action="append",
        help="bus speed to try [bit/s] (repeatable; default: all an AX-12A has)",
    )
    set_id = hw.add_parser("set-id", help="give one servo a new ID (plug in that servo alone)")
    set_id.add_argument("port")
    set_id.add_argument("old", type=int)
    set_id.add_argument("new", type=int)
    set_id.add_argument("--baudrate", type=int, default=1_000_000)
    cal = hw.add_parser("calibrate", help="measure zero offsets and directions, save a TOML")
    cal.add_argument("port")
    cal.add_argument("out", help="calibration file to write (atomically)")
    cal.add_argument("--baudrate", type=int, default=1_000_000)
    cal.add_argument("--servo", action="append", help="calibrate only this one (repeatable)")
    emulate = hw.add_parser("emulate", help="start the emulated servo bus; print its port")
    emulate.add_argument("--faults", default="{}", help="JSON of Faults fields to inject")
    emulate.add_argument("--calibration", help="TOML: how the emulated servos are mounted")
    emulate.add_argument("--log", help="file that gets every instruction packet (JSON lines)")


def run(args) -> int:
    """Carry out one ``hw`` action; returns the exit status."""
    return {"scan": _scan, "set-id": _set_id, "calibrate": _calibrate, "emulate": _emulate}[args.hw](args)


def _scan(args) -> int:
    from .driver.bringup import scan

    def progress(p):
        if p.id == 253 or p.done == p.total:
            print(f"  {p.baudrate:>8} bit/s: scanned, {len(p.found)} found so far", file=sys.stderr)

    hits = scan(args.port, baudrates=args.baudrate, progress=progress)
    for hit in hits:
        model = "AX-12A" if hit.model_number == 12 else f"model {hit.model_number}"
        print(
            f"ID {hit.id:3d}  {hit.baudrate:>8} bit/s  {model}"
            + (f"  PROBLEM: {hit.problem}" if hit.problem else "")
        )
    if not hits:
        print("no servo answered: check power (9-12 V), the cable, and the port.")
    return 0 if hits else 1


def _set_id(args) -> int:
    from .driver.bringup import set_id
    from .driver.bus import Bus

    with Bus(args.port, args.baudrate) as bus:
        set_id(bus, args.old, args.new)
    print(f"servo {args.old} is now ID {args.new}.")
    return 0


def _calibrate(args) -> int:
    from ..model import default_model
    from .driver.bringup import Calibrator, guided_calibration
    from .driver.bus import Bus
    from .driver.servo_mounting import SERVOS

    def ask(name, step, message):
        input(f"{message} [Enter] ")

    with Bus(args.port, args.baudrate) as bus:
        calibrator = Calibrator(bus, default_model())
        calibration = guided_calibration(calibrator, ask, args.servo or SERVOS)
        calibrator.save(args.out)
    for name in args.servo or SERVOS:
        s = calibration[name]
        print(f"{name:8s} ID {s.id}: offset {s.offset:8.2f} ticks, direction {s.direction:+d}")
    print(f"saved {args.out}")
    return 0


def _emulate(args) -> int:
    from .emulator.emulated_bus import emulate

    config = {"faults": json.loads(args.faults)}
    for key in ("calibration", "log"):
        if getattr(args, key):
            config[key] = getattr(args, key)
    return emulate(config)
