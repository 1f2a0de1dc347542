"""The emulated servo bus: a process behind a pseudo-terminal that answers as seven AX-12A.

Run ``python -m meiosis_lab.hardware.emulator [--config JSON]``; it prints ``port: /dev/pts/N``
once ready and serves until SIGTERM or SIGINT (or, with ``"control": true``, until its standard
input closes, so it never outlives the process that started it). Any serial client opens the
port as it would a USB adapter; the emulator reads the client's baud rate off the terminal
(termios2's ``c_ospeed``, ``port.line_speed``: a pseudo-terminal keeps a non-standard speed set
with ``BOTHER`` on both of its ends) and servos whose baud-rate register, 2 000 000 / (value + 1)
bit/s, is more than 3 % away from it (the UART tolerance in the AX-12A e-manual) hear only noise
and stay silent, as on a real bus.

Config (JSON object, every key optional): ``model`` (MJCF path), ``ids`` (the seven IDs,
joint1..joint6 then gripper; default 1..7), ``calibration`` (TOML path: how the emulated
servos are mounted; default ``ServoMounting.default``), ``faults`` (``Faults`` fields),
``overload`` / ``overheat`` (IDs that start in that alarm), ``overload_after`` [s], ``log``
(file that gets one JSON line per instruction packet received: ``{"t": s, "raw": hex,
"ok": checksum ok, "bps": the host's speed}``), ``control`` (read JSON commands on stdin,
answer on stdout; see ``Emulator.command``), ``eeprom`` (JSON file that keeps the servos'
EEPROM across restarts, see ``emu_eeprom``), ``supply`` [V] (the supply voltage; default the
model's ``ax12a_voltage``), ``adapter_latency`` [s] (every reply held this long, as a USB
adapter's latency timer does), ``priority`` (``emu_priority.POLICIES``); ``emu_config``
checks them all first. Two servos given one ID both obey a packet to it and their replies
collide (``faults.collide``).
"""

from __future__ import annotations

import argparse
import json
import os
import select
import signal
import sys
import time
import tty

from ...errors import InputError
from ..driver.control_table import ControlTable as CT
from ..driver.control_table import baudrate_of
from ..driver.port import SPEED_TOLERANCE, line_speed
from ..driver.protocol import BROADCAST_ID, Instruction, PacketReader, sync_write_blocks
from .emu_config import check_config
from .emu_eeprom import load_eeproms, save_eeproms
from .emu_priority import RealtimeGuard, current_priority, raise_priority, restore_priority
from .emulated_servo import EmulatedServo
from .faults import Faults, collide

__all__ = ["Emulator", "main"]

_IDLE = 0.005  # [s] longest wait between physics updates
_BUSY_STEPS = 2  # physics steps at most before answering a packet (the rest catch up later)
_STALE = 0.05  # [s] a partial packet older than this is dropped (the servo's receive timeout)


class Emulator:
    """Seven emulated AX-12A on a pseudo-terminal, their motion simulated by MuJoCo."""

    def __init__(self, config: dict) -> None:
        from ...model import load_model
        from ..driver.servo_mounting import ServoMounting, load_calibration
        from .arm_physics import ArmPhysics

        config = check_config(config)
        self.adapter_latency = config.get("adapter_latency", 0.0)  # [s]
        model = load_model(config.get("model"))
        ids = config.get("ids", [1, 2, 3, 4, 5, 6, 7])
        cal = config.get("calibration")
        calibration = load_calibration(cal) if cal else ServoMounting.default(model, ids)
        self.servos = [EmulatedServo(i) for i in ids]
        self.slots = list(ids)  # each servo by the ID it started with
        self.eeprom = config.get("eeprom")
        if self.eeprom:
            load_eeproms(self.eeprom, self.servos, self.slots)
        self.physics = ArmPhysics(
            model,
            calibration.joints(model),
            supply=config.get("supply"),
            overload_after=config.get("overload_after", 1.0),
        )
        self.physics.publish(self.servos)
        for servo in self.servos:
            servo.put(CT.GOAL_POSITION, servo.get(CT.PRESENT_POSITION))  # power-up goal
        self.faults = Faults(**config.get("faults", {}))
        for kind in ("overload", "overheat"):
            for servo_id in config.get(kind, []):
                self.command({"cmd": kind, "id": servo_id})
        self.log = _open_log(config.get("log"))
        self.master, self.slave = os.openpty()
        tty.setraw(self.slave)  # no echo, no line discipline: bytes pass as they are
        self.port = os.ttyname(self.slave)
        self.reader = PacketReader()
        self._unlogged: list[str] = []  # written when idle, never between a packet and its reply
        self.control = bool(config.get("control"))
        self.stopping = False
        self._t0 = time.monotonic()
        self._last_byte = self._t0
        self._ctrl_buffer = b""
        self._outbox: list[tuple[float, bytes]] = []  # (due [s, perf_counter], reply), in order
        self.guard = RealtimeGuard("none")

    # -- serving ---------------------------------------------------------------------------
    def serve(self) -> None:
        """Answer packets until stopped."""
        watch = [self.master] + ([sys.stdin.fileno()] if self.control else [])
        while not self.stopping:
            try:
                ready, _, _ = select.select(watch, [], [], self._wait())
            except InterruptedError:
                continue
            self._send_due()
            self.guard.check()
            now = time.monotonic()
            self.physics.advance(now, _BUSY_STEPS if self.master in ready else None)
            if self.master in ready:
                self._last_byte = now
                self.on_bytes(os.read(self.master, 4096))
            else:
                self.flush_log()
                if self.reader.pending and now - self._last_byte > _STALE:
                    self.reader.reset()
            if self.control and watch[-1] in ready:
                self.flush_log()
                self._on_control(os.read(watch[-1], 65536))

    def close(self) -> None:
        """Close the terminal (the port disappears) and write the rest of the log."""
        for fd in (self.master, self.slave):
            try:
                os.close(fd)
            except OSError:
                pass
        if self.log:
            self.flush_log()
            self.log.close()

    def flush_log(self) -> None:
        """Write the packets logged since the last flush."""
        if self.log and self._unlogged:
            self.log.write("".join(self._unlogged))
            self.log.flush()
            self._unlogged.clear()

    def on_bytes(self, data: bytes) -> None:
        """Handle bytes from the client: parse, log, execute, reply."""
        host_bps = line_speed(self.slave)  # [bit/s] as the host set it, BOTHER speeds included
        for packet in self.reader.feed(data):
            if self.log:
                self._unlogged.append(
                    json.dumps(
                        {
                            "t": round(time.monotonic() - self._t0, 6),
                            "raw": packet.raw.hex(),
                            "ok": packet.checksum_ok,
                            "bps": host_bps,
                        }
                    )
                    + "\n"
                )
            which = [k for k, s in enumerate(self.servos) if packet.id in (s.id, BROADCAST_ID)]
            self.physics.publish(self.servos, which)
            listeners = [
                s
                for s, slot in zip(self.servos, self.slots)
                if not self.faults.is_missing(slot)
                and host_bps is not None
                and abs(baudrate_of(s.get(CT.BAUD_RATE)) - host_bps) <= SPEED_TOLERANCE * host_bps
            ]
            if packet.id == BROADCAST_ID and packet.code == Instruction.SYNC_WRITE and packet.checksum_ok:
                self._sync_write(listeners, packet.params)
            else:
                addressed = [s for s in listeners if packet.id in (s.id, BROADCAST_ID)]
                made = [(s, s.execute(packet)) for s in addressed]
                replies = [(s, r) for s, r in made if r is not None]
                if len(replies) > 1:  # one ID, several servos: they talk at once
                    replies = [(replies[0][0], collide([r for _, r in replies]))]
                for servo, reply in replies:
                    self._reply(servo, reply)
            self.physics.latch(self.servos, which)
        if self.eeprom and any(s.eeprom_changed for s in self.servos):
            save_eeproms(self.eeprom, self.servos, self.slots)
        if len(self._unlogged) > 4096:
            self.flush_log()

    def _sync_write(self, listeners, params: bytes) -> None:
        try:
            start, blocks = sync_write_blocks(params)
        except ValueError:
            return  # a malformed SYNC_WRITE is ignored: no servo can answer a broadcast
        for servo in listeners:
            if servo.id in blocks:
                servo.sync_write(start, blocks[servo.id])

    def _reply(self, servo, reply: bytes | None) -> None:
        """Send ``reply`` after the servo's return delay (waited here: it is at most 0.5 ms),
        or queue it if a fault or the adapter's latency holds it longer (the loop keeps
        stepping the physics and sends it when due; replies leave in the order they were made,
        as on a serial line)."""
        if reply is None:
            return
        reply, wait = self.faults.apply(servo.id, reply)
        if reply is None:
            return
        _sleep(servo.return_delay)
        if wait <= 0 and self.adapter_latency <= 0 and not self._outbox:
            os.write(self.master, reply)
            return
        due = time.perf_counter() + wait + self.adapter_latency
        self._outbox.append((max(due, self._outbox[-1][0]) if self._outbox else due, reply))
        self._send_due()

    def _wait(self) -> float:
        """How long the loop may sleep [s]: ``_IDLE``, or less when a queued reply is due;
        a reply due within 1.5 ms is waited for here, to the fraction of a millisecond."""
        if not self._outbox:
            return _IDLE
        left = self._outbox[0][0] - time.perf_counter()
        if left < 0.0015:
            _sleep(left)
            self._send_due()
            return 0.0 if self._outbox else _IDLE
        return min(_IDLE, left - 0.001)

    def _send_due(self) -> None:
        now = time.perf_counter()
        while self._outbox and self._outbox[0][0] <= now:
            os.write(self.master, self._outbox.pop(0)[1])

    # -- control ---------------------------------------------------------------------------
    def _on_control(self, data: bytes) -> None:
        if not data:  # the parent closed our stdin: it is gone or done
            self.stopping = True
            return
        self._ctrl_buffer += data
        *lines, self._ctrl_buffer = self._ctrl_buffer.split(b"\n")
        for line in filter(None, (x.strip() for x in lines)):
            try:
                answer = self.command(json.loads(line))
            except Exception as exc:  # report it to the caller, keep serving
                answer = {"error": f"{type(exc).__name__}: {exc}"}
            sys.stdout.write(json.dumps(answer) + "\n")
            sys.stdout.flush()

    def command(self, cmd: dict) -> dict:
        """One control command; returns its JSON answer.

        Servos are named by the ID they started with (their slot), whatever their ID now.
        Commands: ``state``; ``faults`` (+ ``Faults`` fields); ``overload`` / ``overheat`` /
        ``cool`` (+ ``id``); ``place`` (+ ``q``: seven coordinates [rad, rad.., m], ``hold``);
        ``release``; ``supply`` (+ ``volts``: the supply voltage [V]); ``stop``.
        """
        from ..driver.control_table import ErrorBit

        kind = cmd["cmd"]
        index = {slot: k for k, slot in enumerate(self.slots)}
        if kind == "state":
            self.physics.advance(time.monotonic())
            self.physics.publish(self.servos)
            return {
                "time": self.physics.data.time,
                "coords": self.physics.coords().tolist(),
                "goal": self.physics.goal.tolist(),
                "registers": {k: s.memory.hex() for k, s in zip(self.slots, self.servos)},
                "alarms": {k: int(s.alarm) for k, s in zip(self.slots, self.servos)},
                "alarm_led": {k: s.alarm_led for k, s in zip(self.slots, self.servos)},
                "supply": self.physics.supply,
                "faults": self.faults.as_dict(),
                "priority": self.guard.policy,
            }
        if kind == "faults":
            self.faults.update(**{k: v for k, v in cmd.items() if k != "cmd"})
        elif kind == "overload":
            self.servos[index[cmd["id"]]].raise_alarm(ErrorBit.OVERLOAD)
        elif kind in ("overheat", "cool"):
            k = index[cmd["id"]]
            getattr(self.physics, kind)(k, self.servos[k]) if kind == "overheat" else self.physics.cool(k)
            self.physics.publish(self.servos)
        elif kind == "place":
            self.physics.place(cmd["q"], hold=bool(cmd.get("hold", False)))
        elif kind == "release":
            self.physics.hold = None
        elif kind == "supply":
            self.physics.supply = float(cmd["volts"])
            self.physics.publish(self.servos)
        elif kind == "stop":
            self.stopping = True
        else:
            raise ValueError(f"unknown command {kind!r}")
        return {"ok": True}


def _open_log(path: str | None):
    """The packet log, opened to append (None without one)."""
    if path is None:
        return None
    try:
        return open(path, "a", encoding="utf-8")
    except OSError as exc:
        raise InputError(f"config['log'] = {path!r} cannot be written: {exc.strerror or exc}.") from exc


def _sleep(seconds: float) -> None:
    if seconds > 0:
        end = time.perf_counter() + seconds
        while (left := end - time.perf_counter()) > 0:
            time.sleep(min(left, 0.001) if left > 0.0015 else 0)


def main(argv=None) -> int:
    """Start the emulated bus, print ``port: /dev/pts/N``, serve until stopped."""
    parser = argparse.ArgumentParser(
        prog="python -m meiosis_lab.hardware.emulator", description=__doc__.split("\n\n")[0]
    )
    parser.add_argument("--config", default="{}", help="JSON object (see the module doc)")
    try:
        config = json.loads(parser.parse_args(argv).config)
    except json.JSONDecodeError as exc:
        parser.error(f"--config is not JSON: {exc}")
    emulator = Emulator(config)

    def stop(signum, frame):
        emulator.stopping = True

    # called in-process (``emulate``), the caller gets its handlers and its priority back
    handlers = {s: signal.signal(s, stop) for s in (signal.SIGTERM, signal.SIGINT)}
    scheduling = current_priority()
    try:
        emulator.guard = RealtimeGuard(raise_priority(config.get("priority", "auto")))
        print(f"port: {emulator.port}", flush=True)
        emulator.serve()
    finally:
        emulator.close()
        for signum, handler in handlers.items():
            signal.signal(signum, handler)
        restore_priority(scheduling)
    return 0


if __name__ == "__main__":
    sys.exit(main())
