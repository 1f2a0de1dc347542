"""Copied into a box as ``sitecustomize.py``: every Python started there locks the kit on import.

The notebook's kernel locks the kit's forbidden callables at start-up (an IPython startup file);
this covers any other Python interpreter started in the box (``subprocess``, ``os.system``): as
soon as it imports ``meiosis_lab``, ``forbidden.lock`` runs. It imports nothing of the kit itself.
The assignment is read from ``$MEIOSIS_GRADING_ASSIGNMENT``.
"""

import importlib.util
import os
import sys


class _LockOnImport:
    """A meta-path finder that wraps the loading of ``meiosis_lab`` with ``forbidden.lock``."""

    def find_spec(self, name, path=None, target=None):
        if name != "meiosis_lab":
            return None
        sys.meta_path.remove(self)
        spec = importlib.util.find_spec(name)
        if spec is None or spec.loader is None:
            return spec
        run = spec.loader.exec_module

        def exec_module(module):
            run(module)
            from meiosis_lab.grading.forbidden import lock

            lock(os.environ.get("MEIOSIS_GRADING_ASSIGNMENT", ""))

        spec.loader.exec_module = exec_module  # type: ignore[method-assign]  # wraps the loader's own
        return spec


if os.environ.get("MEIOSIS_GRADING_ASSIGNMENT") and "meiosis_lab" not in sys.modules:
    sys.meta_path.insert(0, _LockOnImport())
