"""The marker: writing and drawing with it, its ink, gripping it, and picking and placing it.

``writing`` (text and drawings to strokes on the sheet, and the joint plan that writes them),
``write_sim`` (a plan written in MuJoCo with the marker in the gripper; the ink measured),
``ink`` (where the nib touched the sheet), ``grip`` (the grip budget that keeps the marker from
turning) and ``pick_place`` (the marker picked up and put down). A submodule loads on first use:
``ml.marker.writing.plan_writing("MIT")``.
"""

import importlib

__all__ = ["grip", "ink", "pick_place", "write_sim", "writing"]


def __getattr__(name: str):
    if name in __all__:
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}; its modules are {__all__}")


def __dir__():
    return sorted(set(globals()) | set(__all__))
