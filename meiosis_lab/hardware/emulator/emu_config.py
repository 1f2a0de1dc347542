"""The emulated bus's config checked before anything starts: every key through the one input
check, so a bad one gets an ``InputError`` naming it, what it got and what it expects.

``check_config`` returns the config as plain JSON values (numbers, texts, lists, dicts), ready
for ``json.dumps`` on its way to the emulator's process. The keys are those the ``pty_server``
module doc lists; an unknown key is refused with the list of known ones.
"""

from __future__ import annotations

from ...checks import as_choice, as_flag, as_instance, as_integer, as_items, as_number, as_path, check_known
from ...errors import InputError
from ..driver.control_table import ControlTable as CT
from .emu_priority import POLICIES
from .faults import Faults

__all__ = ["check_config", "CONFIG_KEYS"]

CONFIG_KEYS = (
    "model",
    "ids",
    "calibration",
    "faults",
    "overload",
    "overheat",
    "overload_after",
    "log",
    "control",
    "eeprom",
    "supply",
    "adapter_latency",
    "priority",
)
SERVO_COUNT = 7  # joint1..joint6, then the gripper
LONGEST_OVERLOAD = 3600.0  # [s] the longest ``overload_after`` (an hour: "never", in a lab)
HIGHEST_SUPPLY = 30.0  # [V] the highest supply the emulator takes (the AX-12A's limit is 14 V)
LONGEST_LATENCY = 1.0  # [s] an FTDI adapter's latency timer is 0.001..0.255 s


def check_config(config) -> dict:
    """``config`` (a dict of emulator settings, or None) checked and made plain.

    Raises:
        InputError: not a dict, an unknown key, or a value outside what its key takes.
    """
    config = dict(as_instance("config", config, dict, "a dict of emulator settings", allow_none=True) or {})
    check_known("emulator setting(s)", sorted(map(str, config)), CONFIG_KEYS)
    out: dict = {}
    for key in ("model", "calibration", "log", "eeprom"):
        if config.get(key) is not None:
            out[key] = str(as_path(f"config['{key}']", config[key]))
    ids = config.get("ids", range(1, SERVO_COUNT + 1))
    out["ids"] = [
        as_integer(f"config['ids'][{k}]", i, "a servo ID", 0, CT.ID.high)
        for k, i in enumerate(as_items("config['ids']", ids, SERVO_COUNT, "the seven servo IDs"))
    ]
    if len(out["ids"]) != SERVO_COUNT or len(set(out["ids"])) != SERVO_COUNT:
        raise InputError(
            f"config['ids'] must be seven different servo IDs (joint1..joint6, then the gripper), "
            f"got {out['ids']}."
        )
    if config.get("faults") is not None:
        faults = as_instance("config['faults']", config["faults"], dict, "a dict of Faults fields")
        checked = Faults()
        checked.update(**{str(k): v for k, v in faults.items()})  # unknown names: InputError
        out["faults"] = checked.as_dict()
    for key in ("overload", "overheat"):
        if config.get(key) is not None:
            out[key] = [
                _slot(f"config['{key}'][{k}]", i, out["ids"]) for k, i in enumerate(_list(key, config))
            ]
    numbers = (
        ("overload_after", "a time [s]", 0.0, LONGEST_OVERLOAD, True),
        ("supply", "a supply voltage [V]", 0.0, HIGHEST_SUPPLY, False),
        ("adapter_latency", "the adapter's latency [s]", 0.0, LONGEST_LATENCY, False),
    )
    for key, expects, low, high, above in numbers:
        if config.get(key) is not None:
            out[key] = as_number(f"config['{key}']", config[key], expects, low, high, above)
    if "control" in config:
        out["control"] = as_flag("config['control']", config["control"])
    if "priority" in config:
        out["priority"] = as_choice("config['priority']", config["priority"], POLICIES)
    return out


def _list(key: str, config: dict) -> tuple:
    return as_items(f"config['{key}']", config[key], SERVO_COUNT, "a list of servo IDs")


def _slot(name: str, value, ids: list) -> int:
    """A servo named by the ID it starts with: one of ``ids``."""
    slot = as_integer(name, value, "a servo ID", 0, CT.ID.high)
    if slot not in ids:
        raise InputError(f"{name} must be one of the emulated servos' IDs {ids}, got {slot}.")
    return slot
