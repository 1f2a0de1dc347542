"""Bus speeds as the AX-12A has them: 2 000 000 / (register + 1) bit/s, most of them no standard
POSIX rate. The host sets them with termios2 (pyserial's ``BOTHER``), the pseudo-terminal keeps
them, the emulated servos answer only a host within the e-manual's 3 % of their own speed, and
the driver opens the port at any of them (or says which speed the adapter refused).

Every emulator started here is stopped by its ``with``; every terminal opened is closed."""

import json
import os
import sys
import tty

import pytest
import serial

from meiosis_lab.hardware import Bus, EmulatedBus, NoReplyError, PortError, scan
from meiosis_lab.hardware.driver import port as port_module
from meiosis_lab.hardware.driver.control_table import ControlTable as CT
from meiosis_lab.hardware.driver.port import line_speed, quiet_port_handler

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="termios2 is Linux's")


def register_speed(value: int) -> float:
    """The AX-12A e-manual's formula, written again here: the speed of a register value [bit/s]."""
    return 2_000_000 / (value + 1)


def servo_hears(servo_bps: float, host_bps: float) -> bool:
    """The e-manual's UART tolerance: the two speeds within 3 % (of the host's)."""
    return abs(servo_bps - host_bps) <= 0.03 * host_bps


@pytest.fixture
def pty():
    """A raw pseudo-terminal: (master fd, slave fd, slave path); closed after the test."""
    master, slave = os.openpty()
    tty.setraw(slave)
    yield master, slave, os.ttyname(slave)
    os.close(master)
    os.close(slave)


def test_a_pseudo_terminal_keeps_a_bother_speed_on_both_ends(pty, rng):
    master, slave, path = pty
    values = [1, 3, 16, 254, *rng.integers(1, 255, size=5)]
    for value in values:
        bps = round(register_speed(int(value)))
        with serial.Serial(path, baudrate=bps, timeout=0) as host:
            assert line_speed(host.fileno()) == bps
            assert line_speed(slave) == bps and line_speed(master) == bps
    assert line_speed(-1) is None  # not a terminal: no speed, no exception
    null = os.open(os.devnull, os.O_RDONLY)
    try:
        assert line_speed(null) is None
    finally:
        os.close(null)


def test_the_port_accepts_every_speed_a_servo_can_run_at(rng):
    handler = quiet_port_handler("/dev/null")
    for value in range(1, 255):
        bps = round(register_speed(value))
        assert handler.getCFlagBaud(bps) == bps
    for bps in rng.integers(9_600, 1_000_001, size=200):
        bps = int(bps)
        runs = any(servo_hears(register_speed(v), bps) for v in range(255))
        assert (handler.getCFlagBaud(bps) == bps) == runs, bps
    for bad in (0, -117_647, 300_000, 750_000, 117_647.0, True, "117647", None):
        assert handler.getCFlagBaud(bad) == -1, bad


def test_an_adapter_that_refuses_a_speed_is_named(pty, monkeypatch):
    _, _, path = pty
    real = serial.Serial

    def refusing(*args, **kwargs):
        if kwargs.get("baudrate") == 117_647:
            raise ValueError("Failed to set custom baud rate (117647): [Errno 22] Invalid argument")
        return real(*args, **kwargs)

    monkeypatch.setattr(serial, "Serial", refusing)
    with pytest.raises(PortError, match=r"cannot run at 117647 bit/s.*Invalid argument"):
        Bus(path, 117_647)
    monkeypatch.setattr(serial, "Serial", real)
    monkeypatch.setattr(port_module, "_termios2_speed", lambda fd: 38_400)  # the driver fell back
    with pytest.raises(PortError, match=r"cannot run at 250000 bit/s \(it runs at 38400 bit/s\)"):
        Bus(path, 250_000)
    monkeypatch.undo()
    with Bus(path, 250_000) as bus:  # the pty itself takes it
        assert bus.baudrate == 250_000


@pytest.fixture(scope="module")
def emu():
    with EmulatedBus() as e:
        yield e


@pytest.mark.parametrize(("servo_id", "value"), [(2, 3), (3, 16), (4, 7)])
def test_the_driver_talks_at_the_speed_it_wrote_and_only_at_it(emu, servo_id, value, rng):
    bps = round(register_speed(value))  # 500 000, 117 647, 250 000 bit/s
    with Bus(emu.port) as bus:
        bus.write(servo_id, CT.BAUD_RATE, value)  # answered at the speed it arrived at
        with pytest.raises(NoReplyError, match="bus speed"):
            bus.ping(servo_id)
    try:
        with Bus(emu.port, bps) as bus:  # reconnect at the new speed
            assert bus.read(servo_id, CT.MODEL_NUMBER) == 12
            assert bus.read(servo_id, CT.BAUD_RATE) == value
            assert 0 <= bus.read(servo_id, CT.PRESENT_POSITION) <= 1023
            emu.state()  # the packet log is written before a command is answered
            with open(emu.log_path) as log:
                last = json.loads(log.read().splitlines()[-1])
            assert last["bps"] == bps  # the speed the emulator heard it at
            with pytest.raises(NoReplyError, match="bus speed"):
                bus.ping(1)  # still at 1 Mbps
        for neighbour in (value - 1, value + 1):  # the next register speeds are > 3 % away
            assert not servo_hears(register_speed(value), register_speed(neighbour))
            with Bus(emu.port, round(register_speed(neighbour))) as bus:
                with pytest.raises(NoReplyError, match="bus speed"):
                    bus.ping(servo_id)
        near = int(bps * (1 + rng.uniform(-0.025, 0.025)))  # a host clock 2.5 % off at most
        assert servo_hears(register_speed(value), near)
        with Bus(emu.port, near) as bus:
            assert bus.ping(servo_id) == 0
    finally:
        with Bus(emu.port, bps) as bus:
            bus.write(servo_id, CT.BAUD_RATE, 1)
    with Bus(emu.port) as bus:
        assert bus.ping(servo_id) == 0


def test_scan_finds_a_servo_at_a_non_standard_speed(emu):
    with Bus(emu.port) as bus:
        bus.write(5, CT.BAUD_RATE, 16)  # 117 647 bit/s: no POSIX rate
        bus.write(4, CT.BAUD_RATE, 254)  # 7 843 bit/s: the slowest, the e-manual's
    try:
        hits = scan(emu.port, baudrates=[1_000_000, 117_647, 7_843], ids=range(1, 8))
        found = {(h.baudrate, h.id) for h in hits}
        assert found == {(1_000_000, i) for i in (1, 2, 3, 6, 7)} | {(117_647, 5), (7_843, 4)}
    finally:
        for servo_id, bps in ((5, 117_647), (4, 7_843)):
            with Bus(emu.port, bps) as bus:
                bus.write(servo_id, CT.BAUD_RATE, 1)


def test_every_register_speed_reaches_the_emulator_as_set(emu, rng):
    values = {int(v) for v in rng.integers(2, 34, size=4)}  # > 3 % apart below 34
    for value in sorted(values):
        with Bus(emu.port) as bus:
            bus.write(6, CT.BAUD_RATE, value)
        with Bus(emu.port, round(register_speed(value))) as bus:
            assert bus.ping(6) == 0
            bus.write(6, CT.BAUD_RATE, 1)
    with Bus(emu.port) as bus:
        assert bus.ping(6) == 0
