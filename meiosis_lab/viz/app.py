"""``meiosis-lab teach [--port PORT | --emulated]``: the teach pendant as a web page, no code.

Served by **Voilà**, the Jupyter ecosystem's way to turn a notebook's widgets into a web app: it
runs a small notebook (``connect()`` and the pendant) in its own kernel and shows only the
widgets, never the code. Chosen over a hand-written web server because the pendant *is* a set
of ipywidgets: Voilà serves exactly what a student sees in JupyterLab, with the same kernel
protocol, and needs nothing but the ``voila`` package (pinned in ``environment.txt``, in the
``lab`` extra). Like the 3-D viewer, it listens on 127.0.0.1 only: the pendant moves a real arm,
so no other computer on the network may reach it.

The arm is chosen by the environment variable ``MEIOSIS_TEACH_ARM`` that this command sets for
the kernel: a serial port (the real arm), ``emulated`` (the emulated servo bus, started in the
kernel and stopped with it), or empty (the simulated arm).
"""

from __future__ import annotations

import os
import pathlib
import subprocess
import sys
import tempfile

from ..errors import MeiosisError

__all__ = ["ARM_VARIABLE", "HOST", "add_arguments", "app_notebook", "connect", "run"]

ARM_VARIABLE = "MEIOSIS_TEACH_ARM"
HOST = "127.0.0.1"
DEFAULT_PORT = 8866  # [tcp] Voilà's own default

_CELLS = [
    "import os\nos.environ.setdefault('MUJOCO_GL', 'egl')\n"
    "from meiosis_lab.viz.app import connect\n"
    "panel = connect()",
    "panel",
]


def connect(arm_spec: str | None = None):
    """The pendant on the arm named by ``arm_spec`` (default: ``$MEIOSIS_TEACH_ARM``): a port,
    ``"emulated"``, or ``""`` for the simulated arm. Returns the ``Teach`` pendant."""
    from ..sim import SimArm
    from .teach import teach

    spec = os.environ.get(ARM_VARIABLE, "") if arm_spec is None else arm_spec
    if not spec:
        return teach(SimArm(scene=False, record=False, compensation="offset"))
    from ..hardware import EmulatedBus, RealArm

    if spec == "emulated":
        bus = EmulatedBus().start()  # stops with this kernel (its stdin closes)
        pendant = teach(RealArm(bus.port))
        pendant.emulated_bus = bus
        return pendant
    return teach(RealArm(spec))


def app_notebook(folder) -> pathlib.Path:
    """Write the pendant's two-cell notebook into ``folder``; returns its path."""
    import nbformat

    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(c) for c in _CELLS])
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}
    path = pathlib.Path(folder) / "meiosis_teach_pendant.ipynb"
    nbformat.write(nb, path)
    return path


def add_arguments(parser) -> None:
    arm = parser.add_mutually_exclusive_group()
    arm.add_argument("--port", help="the arm's serial port, e.g. /dev/ttyUSB0")
    arm.add_argument("--emulated", action="store_true", help="drive the emulated servo bus")
    parser.add_argument("--http-port", type=int, default=DEFAULT_PORT,
                        help=f"the web page's port on {HOST} (default {DEFAULT_PORT})")
    parser.add_argument("--no-browser", action="store_true", help="do not open a browser")


def command(args, notebook) -> list[str]:
    """The Voilà command line for ``args``, bound to 127.0.0.1."""
    line = [sys.executable, "-m", "voila", str(notebook), f"--Voila.ip={HOST}",
            f"--port={args.http_port}", "--Voila.port_retries=0", "--show_tracebacks=True"]
    if args.no_browser:
        line.append("--no-browser")
    return line


def run(args) -> int:
    """Serve the pendant until interrupted (Ctrl+C)."""
    import importlib.util

    if importlib.util.find_spec("voila") is None:
        raise MeiosisError("the teach app needs Voilà: pip install 'meiosis-lab[lab]'.")
    if not 0 <= args.http_port <= 65535:
        raise MeiosisError(f"--http-port {args.http_port} is not a port; give 1024..65535.")
    env = dict(os.environ, MEIOSIS_TEACH_ARM="emulated" if args.emulated else (args.port or ""))
    env.setdefault("MUJOCO_GL", "egl")
    with tempfile.TemporaryDirectory(prefix="meiosis-teach-") as folder:
        notebook = app_notebook(folder)
        print(f"meiosis-lab teach: the pendant at http://{HOST}:{args.http_port}/ "
              f"(Ctrl+C stops it)", flush=True)
        try:
            return subprocess.call(command(args, notebook), env=env, cwd=folder)
        except KeyboardInterrupt:
            return 0
