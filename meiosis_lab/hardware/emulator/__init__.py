"""The emulated servo bus: seven AX-12A answered byte for byte behind a pseudo-terminal.

``emulated_servo`` (one servo's control table and how it answers), ``arm_physics`` (their motion,
MuJoCo in real time), ``faults`` (injected faults), ``pty_server`` (the process behind the
pseudo-terminal: Unix only) and ``emulated_bus`` (``EmulatedBus`` and ``emulate``, which start and
stop that process from Python). Run it with ``python -m meiosis_lab.hardware.emulator``.

This package imports no Unix-only module itself, so ``import meiosis_lab.hardware`` works on
Windows; only the pty server needs ``termios``.
"""

from ...deprecated import old_attribute, warn_moved

_PTY_SERVER = ("Emulator", "main")  # pty_server.__all__: what this path held before the relayout


def __getattr__(name: str):
    if name in _PTY_SERVER:
        from . import pty_server

        warn_moved(f"{__name__}.{name}", f"{__name__}.pty_server.{name}")
        return getattr(pty_server, name)
    return old_attribute(__name__, name)
