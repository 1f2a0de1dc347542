"""Old import paths and names (before the relayout of issue 11), kept for one release as aliases.
relayout: keep (this table names the old paths on purpose)

``MODULES`` maps each old dotted module path to its new one, ``NAMES`` each renamed name to its
new name. ``install()``, run by ``import meiosis_lab``, puts a finder on ``sys.meta_path`` that
serves an old module path as the new module itself (``import meiosis_lab.hardware.bus`` gives
``meiosis_lab.hardware.driver.bus``); a package or module with moved or renamed names forwards
them from its ``__getattr__`` through ``old_attribute``. Each alias warns once with a
``MeiosisDeprecationWarning`` that names the new path.
"""

from __future__ import annotations

import importlib
import importlib.machinery
import sys
import warnings
from typing import Any

from .errors import InputError, MeiosisDeprecationWarning

__all__ = [
    "MODULES",
    "NAMES",
    "install",
    "old_attribute",
    "renamed_attribute",
    "warn_moved",
    "warn_outside",
    "metres_from_mm",
]

_H, _D, _E, _M = (
    "meiosis_lab.hardware",
    "meiosis_lab.hardware.driver",
    "meiosis_lab.hardware.emulator",
    "meiosis_lab.marker",
)
MODULES = {
    **{
        f"{_H}.{n}": f"{_D}.{n}"
        for n in (
            "port",
            "protocol",
            "bus",
            "bus_errors",
            "control_table",
            "units",
            "status",
            "servo_map",
            "motion",
            "real_arm",
            "bringup",
            "latency",
        )
    },
    f"{_H}.calibration": f"{_D}.servo_mounting",
    # meiosis_lab.hardware.emulator, the module, is now the package: its names are forwarded
    # by the package's __getattr__ from pty_server.
    **{f"{_H}.{n}": f"{_E}.{n}" for n in ("emulated_bus", "emulated_servo", "arm_physics", "faults")},
    f"{_H}.loopback": "tests.loopback",  # a test double: reachable from a checkout only
    "meiosis_lab.simulate": "meiosis_lab.open_loop",
    **{f"meiosis_lab.{n}": f"{_M}.{n}" for n in ("writing", "write_sim", "ink", "grip", "pick_place")},
}
# (module, old name) -> new name, in that module.
NAMES = {
    (f"{_D}.servo_mounting", "Calibration"): "ServoMounting",
    (_H, "Calibration"): "ServoMounting",
    ("meiosis_lab.open_loop", "Trajectory"): "StateHistory",
    ("meiosis_lab.calibration", "chain"): "tip_chain",
    ("meiosis_lab.accuracy", "ToolError"): "ToolErrorEstimate",
}


def _warn(old: str, new: str, stacklevel: int = 4) -> None:
    warnings.warn(
        f"{old} is deprecated: use {new} (the old name goes in the next release)",
        MeiosisDeprecationWarning,
        stacklevel=stacklevel,
    )


class _OldPaths:
    """A meta path finder and loader (importlib's protocol; its ABCs are slow to import): finds an
    old module path and loads it as the new module (the same object)."""

    def find_spec(self, fullname, path=None, target=None):
        if fullname not in MODULES:
            return None
        return importlib.machinery.ModuleSpec(fullname, self)  # type: ignore[arg-type]  # a loader by protocol (create_module/exec_module), not by base class

    def create_module(self, spec):
        _warn(spec.name, MODULES[spec.name])
        module = importlib.import_module(MODULES[spec.name])
        spec.loader_state = module.__spec__  # importlib sets the alias's spec on it: put it back
        return module

    def exec_module(self, module) -> None:
        module.__spec__ = module.__spec__.loader_state


def install() -> None:
    """Serve the old module paths (once per interpreter)."""
    if not any(isinstance(finder, _OldPaths) for finder in sys.meta_path):
        sys.meta_path.append(_OldPaths())


def warn_moved(old: str, new: str) -> None:
    """Warn that ``old`` (a dotted name) is now ``new``."""
    _warn(old, new)


def old_attribute(module: str, name: str):
    """What a module's ``__getattr__`` returns for a name it no longer has: a moved submodule or
    a renamed name, with a warning; otherwise ``AttributeError``."""
    if f"{module}.{name}" in MODULES:
        return importlib.import_module(f"{module}.{name}")  # the finder warns
    if (module, name) in NAMES:
        new = NAMES[(module, name)]
        _warn(f"{module}.{name}", f"{module}.{new}")
        return getattr(sys.modules[module], new)
    raise AttributeError(f"module {module!r} has no attribute {name!r}")


def warn_outside(old: str, new: str, depth: int = 2) -> None:
    """Warn that ``old`` is now ``new`` if the code ``depth`` frames up (1: the caller of the
    function calling this) is outside the package; the kit's own modules are moved with it."""
    if not sys._getframe(depth + 1).f_globals.get("__name__", "").startswith("meiosis_lab."):
        _warn(old, new, stacklevel=depth + 3)


def renamed_attribute(old: str, new: str, owner: str) -> property:
    """A read-only property ``old`` that returns the attribute ``new``: code outside the package
    gets a warning naming ``owner.new``; the kit's own modules read it silently."""

    def get(self) -> Any:
        warn_outside(f"{owner}.{old}", f"{owner}.{new}", depth=1)
        return getattr(self, new)

    return property(get, doc=f"The old name of ``{new}`` (deprecated).")


def metres_from_mm(metres, mm, spelling: str):
    """A length [m] from ``mm`` [mm], the unit people see (``Arm.grip``), or from the old
    spelling ``metres`` [m], which warns outside the kit. ``spelling``: ``"Viewer.set_q(width"``
    names the old argument; the new one is the same with ``_mm``."""
    old, new = f"{spelling}=... [m])", f"{spelling}_mm=... [mm])"
    if mm is None:
        if metres is not None:
            warn_outside(old, new, depth=2)
        return metres
    if metres is not None:
        raise InputError(f"give {new} or the old {old}, not both.")
    from .checks import as_array  # here: ``import meiosis_lab`` (which imports this) stays light

    name = spelling.split("(", 1)[1] + "_mm"
    return as_array(name, mm, None, "a finger gap [mm] (or one per sample)", largest=1e4) * 1e-3
