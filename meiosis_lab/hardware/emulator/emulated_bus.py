"""Start and stop the emulated servo bus from Python: ``EmulatedBus`` and ``emulate``.

``EmulatedBus`` runs ``python -m meiosis_lab.hardware.emulator`` as a child process with its
control channel on the child's stdin/stdout, waits for its ``port:`` line, and stops it on exit
(SIGTERM, then SIGKILL if it lingers). Because the child also exits when its stdin closes, it
cannot outlive a parent that dies without cleaning up.

    with EmulatedBus(faults={"drop_next": {3: 1}}) as emu:
        bus = Bus(emu.port)
        ...
        emu.state()["coords"]     # the simulated joint angles [rad] and finger [m]
        emu.packets()             # every instruction packet the servos received
"""

from __future__ import annotations

import json
import os
import pathlib
import subprocess
import sys
import tempfile
from typing import IO

from ...errors import HardwareError
from ..driver.protocol import Packet, parse_one
from .emu_config import check_config

__all__ = ["EmulatedBus", "emulate"]

_START_TIMEOUT = 60.0  # [s] for the child to import MuJoCo, compile the model and print its port


class EmulatedBus:
    """A running emulated bus (a context manager that yields itself; ``.port`` is its path).

    Args:
        model: MJCF path of the arm (default: the kit's model).
        ids: the seven servo IDs (joint1..joint6, gripper).
        calibration: a calibration TOML path: how the emulated servos are mounted.
        faults: ``Faults`` fields to start with.
        **config: further emulator config keys (``overload``, ``overheat``, ``overload_after``,
            ``eeprom``: a file that keeps the EEPROM across restarts, ``supply`` [V]).
    """

    def __init__(self, model=None, ids=None, calibration=None, faults=None, **config) -> None:
        self._dir = tempfile.TemporaryDirectory(prefix="meiosis-emu-")
        self.log_path = pathlib.Path(self._dir.name) / "packets.jsonl"
        config = {"control": True, "log": str(self.log_path), **config}
        for key, value in (("model", model), ("ids", ids), ("calibration", calibration), ("faults", faults)):
            if value is not None:
                config[key] = value
        try:  # a bad setting is an InputError here, not an emulator that fails to start
            self.config = check_config(config)
        except BaseException:
            self._dir.cleanup()
            raise
        self.process: subprocess.Popen | None = None
        self.port: str | None = None

    def start(self) -> EmulatedBus:
        """Start the child and wait for its port line."""
        env = dict(os.environ)
        root = str(pathlib.Path(__file__).resolve().parents[2])
        env["PYTHONPATH"] = os.pathsep.join(filter(None, [root, env.get("PYTHONPATH")]))
        self.process = subprocess.Popen(
            [sys.executable, "-m", "meiosis_lab.hardware.emulator", "--config", json.dumps(self.config)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            env=env,
            text=True,
            bufsize=1,
        )
        line = _readline(self.process.stdout, _START_TIMEOUT)
        if not line.startswith("port: "):
            self.stop()
            raise HardwareError(
                f"the emulator did not start (it printed {line!r}); run "
                f"`python -m meiosis_lab.hardware.emulator` to see why."
            )
        self.port = line.split(":", 1)[1].strip()
        return self

    def stop(self) -> None:
        """Stop the child (SIGTERM, then SIGKILL after 5 s) and remove its files."""
        if self.process is not None and self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        if self.process is not None:
            for stream in (self.process.stdin, self.process.stdout):
                try:
                    if stream is not None:
                        stream.close()
                except OSError:
                    pass
        self._dir.cleanup()

    def __enter__(self) -> EmulatedBus:
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()

    # -- control ---------------------------------------------------------------------------
    def command(self, cmd: str, **fields) -> dict:
        """Send one control command and return its answer (see ``Emulator.command``)."""
        if self.process is None or self.process.poll() is not None or self.process.stdin is None:
            raise HardwareError("the emulator is not running.")
        self.process.stdin.write(json.dumps({"cmd": cmd, **fields}) + "\n")
        self.process.stdin.flush()
        answer = json.loads(_readline(self.process.stdout, 10.0))
        if "error" in answer:
            raise HardwareError(f"emulator command {cmd!r} failed: {answer['error']}")
        return answer

    def state(self) -> dict:
        """The emulator's state: ``coords`` (7: joint angles [rad], finger [m]), ``goal``,
        ``registers`` ({ID: control table hex}), ``alarms``, ``faults``."""
        return self.command("state")

    def register(self, servo_id: int, reg) -> int:
        """A register's value in the emulator's memory (servo by the ID it started with)."""
        memory = bytes.fromhex(self.state()["registers"][str(servo_id)])
        return int.from_bytes(memory[reg.address : reg.address + reg.size], "little")

    def inject(self, **faults) -> None:
        """Change ``Faults`` fields at run time."""
        self.command("faults", **faults)

    def packets(self) -> list[Packet]:
        """Every instruction packet received so far, in order."""
        self.command("state")  # the log is written before any later command is answered
        if not self.log_path.exists():
            return []
        with open(self.log_path) as f:
            return [parse_one(bytes.fromhex(json.loads(line)["raw"])) for line in f if line.strip()]


def _readline(stream: IO[str] | None, timeout: float) -> str:
    """One line from the child's ``stream`` (its stdout), waiting at most ``timeout`` [s]."""
    import selectors

    if stream is None:  # never: the child is started with stdout=PIPE
        raise HardwareError("the emulator has no control channel.")
    with selectors.DefaultSelector() as sel:
        sel.register(stream, selectors.EVENT_READ)
        if not sel.select(timeout):
            raise HardwareError(f"the emulator did not answer within {timeout} s.")
    return stream.readline()


def emulate(config: dict | None = None) -> int:
    """Serve an emulated bus in this process until SIGINT/SIGTERM, printing ``port: ...``.

    This is what ``meiosis-lab hw emulate`` runs. Args: ``config``, the emulator's config
    (see ``meiosis_lab.hardware.emulator``).
    """
    from .pty_server import main

    return main(["--config", json.dumps(check_config(config))])
