"""The emulated servos' EEPROM kept in a file, so that a restart of the emulator is a power cycle.

A real AX-12A keeps its EEPROM area (addresses 0-23: ID, baud rate, return delay, angle limits,
voltage and temperature limits, max torque, status return level, alarm masks) when its power
goes off, and loses the RAM. The emulator does the same with the ``eeprom`` config key: a JSON
file ``{"<slot>": "<24 bytes as hex>"}``, one entry a servo by the ID it started with (its slot),
read at start and rewritten (atomically) after every write that changed an EEPROM byte.
Keep it beside the calibration of the arm it belongs to.
"""

from __future__ import annotations

import json
import pathlib

from ...atomic import write_atomic
from ...errors import InputError

__all__ = ["load_eeproms", "save_eeproms"]


def load_eeproms(path, servos, slots) -> None:
    """Power the servos up with the EEPROM saved in ``path`` (nothing happens if it is absent)."""
    path = pathlib.Path(path)
    if not path.exists():
        return
    try:
        saved = json.loads(path.read_text(encoding="utf-8"))
        blocks = {int(slot): bytes.fromhex(data) for slot, data in saved.items()}
    except (OSError, UnicodeDecodeError, ValueError, AttributeError) as exc:
        raise InputError(
            f"{path} is not an emulator EEPROM file ({{slot: hex}}): {exc}; delete "
            f"it to start from the factory settings."
        ) from exc
    for servo, slot in zip(servos, slots):
        if slot in blocks:
            servo.load_eeprom(blocks[slot])


def save_eeproms(path, servos, slots) -> None:
    """Write every servo's EEPROM to ``path`` and clear their ``eeprom_changed`` flags."""
    data = {str(slot): servo.eeprom().hex() for servo, slot in zip(servos, slots)}
    write_atomic(pathlib.Path(path), json.dumps(data, indent=1) + "\n")
    for servo in servos:
        servo.eeprom_changed = False
