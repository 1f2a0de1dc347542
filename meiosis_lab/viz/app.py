"""``meiosis-lab teach [--port PORT | --emulated]``: the teach pendant as a web page, no code.

Served by **Voilà**, the Jupyter ecosystem's way to turn a notebook's widgets into a web app: it
runs a small notebook (``connect()`` and the pendant) in its own kernel and shows only the
widgets, never the code. Chosen over a hand-written web server because the pendant *is* a set
of ipywidgets: Voilà serves exactly what a student sees in JupyterLab, with the same kernel
protocol, and needs nothing but the ``voila`` package (pinned in ``environment.txt``, in the
``lab`` extra). Like the 3-D viewer, it listens on 127.0.0.1 only: the pendant moves a real arm,
so no other computer on the network may reach it.

**Every page visit gets its own kernel** (and, with ``--emulated``, its own emulated bus, a child
of that kernel that exits with it). Closing the page shuts its kernel down (Voilà's page sends
a shutdown beacon on ``beforeunload``); a page that never says goodbye (a killed browser, a lid
closed, a dropped network) would leave its kernel running, so jupyter-server's **kernel culler**
is on: a kernel with no page connected and no activity for ``--cull-after`` seconds (default
``CULL_AFTER``) is shut down, checked every ``cull_interval(...)`` seconds. A connected page is
never culled (``cull_connected=False``), nor a kernel running code (``cull_busy=False``); a live
arm that moves sends widget updates, which count as activity, so a replay is not cut short.

The arm is chosen by the environment variable ``MEIOSIS_TEACH_ARM`` that this command sets for
the kernel: a serial port (the real arm), ``emulated`` (the emulated servo bus, started in the
kernel and stopped with it), or empty (the simulated arm).

**A page reloaded on a real port** starts its new kernel while the old one still holds the
port (``RealArm`` locks it exclusively), until the old kernel has shut down on the page's
shutdown beacon. The new kernel **waits** for it: it tries again every ``RETRY`` seconds for up
to ``HANDOVER`` seconds, saying "the arm is still held by the previous page; retrying" once, and
then gives up with an error that names the port. The old kernel's lock goes with its process
(the system drops a ``flock`` when the process ends, even killed), so a reload gets the arm as
soon as the old kernel is gone. The app does not end the old kernel instead: the kernel holding
the port may be a second tab still in use (mid-replay), or another program altogether (`hw
scan`, a notebook), which a new page must not take the arm from; waiting is right in every case,
and bounded.
"""

from __future__ import annotations

import os
import pathlib
import signal
import subprocess
import sys
import tempfile
import time

from ..checks import as_number
from ..errors import HardwareError, MeiosisError

__all__ = [
    "ARM_VARIABLE",
    "HANDOVER",
    "HELD",
    "HOST",
    "add_arguments",
    "app_notebook",
    "connect",
    "open_held",
    "run",
]

ARM_VARIABLE = "MEIOSIS_TEACH_ARM"
HOST = "127.0.0.1"
DEFAULT_PORT = 8866  # [tcp] Voilà's own default
CULL_AFTER = 60  # [s] a kernel with no page and no activity this long is shut down
HANDOVER = 30.0  # [s] how long a new page waits for the previous page's kernel to free the port
RETRY = 0.5  # [s] between two tries to open a port another kernel holds
HELD = "the arm is still held by the previous page; retrying"

_CELLS = [
    "import os\nos.environ.setdefault('MUJOCO_GL', 'egl')\n"
    "from meiosis_lab.viz.app import connect\n"
    "panel = connect()",
    "panel",
]


def connect(arm_spec: str | None = None, handover: float = HANDOVER):
    """The pendant on the arm named by ``arm_spec`` (default: ``$MEIOSIS_TEACH_ARM``): a port,
    ``"emulated"``, or ``""`` for the simulated arm; a port another kernel holds is waited for
    up to ``handover`` [s] (``open_held``). Returns the ``Teach`` pendant."""
    from ..sim import SimArm
    from .teach import teach

    spec = os.environ.get(ARM_VARIABLE, "") if arm_spec is None else arm_spec
    if not spec:
        return teach(SimArm(scene=False, record=False, compensation="offset"))
    from ..hardware import EmulatedBus, RealArm

    if spec == "emulated":
        bus = EmulatedBus().start()  # stops with this kernel (its stdin closes)
        assert bus.port is not None  # start() has read it, or raised
        pendant = teach(RealArm(bus.port))
        pendant.emulated_bus = bus  # kept alive with it
        return pendant
    return teach(open_held(spec, handover))


def open_held(port: str, handover: float = HANDOVER, **options):
    """``RealArm(port, **options)``, waiting up to ``handover`` [s] while another process holds the port
    (the module docstring: a reloaded page's old kernel); says ``HELD`` once while it waits.

    Raises:
        HardwareError: the port still held after ``handover`` seconds.
        PortError: any other reason the port would not open (at once, no retry).
    """
    from ..hardware import PortError, RealArm

    handover = as_number("handover", handover, "a time [s]", 0.0, 600.0)
    deadline, told = time.monotonic() + handover, False
    while True:
        try:
            return RealArm(port, **options)
        except PortError as exc:
            if not _held(exc):
                raise
            if time.monotonic() >= deadline:
                raise HardwareError(
                    f"the arm on {port} is still held by another page or program after "
                    f"{handover:.0f} s: close the other page (or the notebook or `meiosis-lab hw` "
                    f"command that has it open), then reload this one."
                ) from exc
            if not told:
                print(HELD, flush=True)
                told = True
            time.sleep(RETRY)


def _held(exc: BaseException) -> bool:
    """Whether a port failed to open because another process holds its lock (``flock`` with
    ``LOCK_NB`` raises ``BlockingIOError``, somewhere in the exception's causes)."""
    cause: BaseException | None = exc
    while cause is not None:
        if isinstance(cause, BlockingIOError):
            return True
        cause = cause.__cause__ or cause.__context__
    return False


def app_notebook(folder) -> pathlib.Path:
    """Write the pendant's two-cell notebook into ``folder``; returns its path."""
    import nbformat

    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(c) for c in _CELLS])
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    path = pathlib.Path(folder) / "meiosis_teach_pendant.ipynb"
    nbformat.write(nb, path)
    return path


def add_arguments(parser) -> None:
    arm = parser.add_mutually_exclusive_group()
    arm.add_argument("--port", help="the arm's serial port, e.g. /dev/ttyUSB0")
    arm.add_argument("--emulated", action="store_true", help="drive the emulated servo bus")
    parser.add_argument(
        "--http-port",
        type=int,
        default=DEFAULT_PORT,
        help=f"the web page's port on {HOST} (default {DEFAULT_PORT})",
    )
    parser.add_argument("--no-browser", action="store_true", help="do not open a browser")
    parser.add_argument(
        "--cull-after",
        type=int,
        default=CULL_AFTER,
        metavar="SECONDS",
        help=f"shut down a pendant whose page is gone after this many idle seconds (default {CULL_AFTER})",
    )


def cull_interval(cull_after: int) -> int:
    """How often [s] the culler looks: a quarter of ``cull_after`` [s], from 1 to 10 s."""
    return int(min(10, max(1, cull_after // 4)))


def command(args, notebook) -> list[str]:
    """The Voilà command line for ``args``, bound to 127.0.0.1."""
    line = [
        sys.executable,
        "-m",
        "voila",
        str(notebook),
        f"--Voila.ip={HOST}",
        f"--port={args.http_port}",
        "--Voila.port_retries=0",
        "--show_tracebacks=True",
        f"--MappingKernelManager.cull_idle_timeout={args.cull_after}",
        f"--MappingKernelManager.cull_interval={cull_interval(args.cull_after)}",
        "--MappingKernelManager.cull_connected=False",
        "--MappingKernelManager.cull_busy=False",
    ]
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
    as_number("--cull-after", args.cull_after, "a time [s] (default 60)", low=1, high=86400)
    env = dict(os.environ, MEIOSIS_TEACH_ARM="emulated" if args.emulated else (args.port or ""))
    env.setdefault("MUJOCO_GL", "egl")
    with tempfile.TemporaryDirectory(prefix="meiosis-teach-") as folder:
        notebook = app_notebook(folder)
        print(
            f"meiosis-lab teach: the pendant at http://{HOST}:{args.http_port}/ (Ctrl+C stops it)", flush=True
        )
        return _serve(command(args, notebook), env, folder)


def _serve(line: list[str], env: dict, folder: str) -> int:
    """Run Voilà until it ends; Ctrl+C or a SIGTERM to this command stops it with SIGTERM, on
    which Voilà shuts every kernel (and so every emulated bus) down before it exits."""
    proc = subprocess.Popen(line, env=env, cwd=folder)
    previous = signal.signal(signal.SIGTERM, lambda signum, frame: proc.terminate())
    try:
        while True:
            try:
                return proc.wait()
            except KeyboardInterrupt:
                proc.terminate()
    finally:
        signal.signal(signal.SIGTERM, previous)
