"""``Bus`` on the real dynamixel-sdk against emulated servos in memory (``LoopbackHandler``):
every transaction, every failure mapped to an exception that names servo, register and error
bits, and the SDK's pitfalls (stuck ``is_using``, IndexError on an error status, timeouts)."""

import warnings

import pytest
import serial

from meiosis_lab.errors import HardwareError, InputError
from meiosis_lab.hardware import (
    AngleLimitError,
    Bus,
    CorruptReplyError,
    LatencyWarning,
    NoReplyError,
    OverloadError,
    PortError,
    ServoError,
)
from meiosis_lab.hardware.driver.bus import RETRIES
from meiosis_lab.hardware.driver.control_table import ControlTable as CT
from meiosis_lab.hardware.driver.control_table import ErrorBit, Register
from meiosis_lab.hardware.driver.latency import ftdi_latency_timer
from meiosis_lab.hardware.driver.protocol import BROADCAST_ID, Instruction, checksum, parse_one
from meiosis_lab.hardware.emulator.emulated_servo import EmulatedServo
from tests.loopback import LoopbackHandler


@pytest.fixture
def servos():
    return [EmulatedServo(i) for i in (1, 2, 3)]


@pytest.fixture
def handler(servos):
    return LoopbackHandler(servos)


@pytest.fixture
def bus(handler):
    with Bus("loopback", handler=handler, latency_ms=1) as b:
        yield b


def test_read_write_and_ping(bus, servos):
    bus.ping(2)
    assert bus.read(2, CT.MODEL_NUMBER) == 12
    bus.write(2, CT.GOAL_POSITION, 700)
    assert servos[1].get(CT.GOAL_POSITION) == 700 == bus.read(2, CT.GOAL_POSITION)
    assert bus.read_each([1, 2, 3], CT.ID) == [1, 2, 3]


def test_sync_write_of_two_adjacent_registers(bus, servos, handler):
    bus.sync_write((CT.GOAL_POSITION, CT.MOVING_SPEED), {1: (100, 10), 3: (300, 30)})
    assert [(s.get(CT.GOAL_POSITION), s.get(CT.MOVING_SPEED)) for s in servos] == [
        (100, 10),
        (servos[1].get(CT.GOAL_POSITION), 0),
        (300, 30),
    ]
    assert parse_one(handler.sent[-1]).code == Instruction.SYNC_WRITE


def test_values_are_checked_before_any_byte(bus, handler):
    with pytest.raises(InputError, match=r"goal position \(address 30\) = 1024 .* 0\.\.1023"):
        bus.sync_write(CT.GOAL_POSITION, {1: 10, 2: 1024})
    with pytest.raises(InputError, match="read-only"):
        bus.write(1, CT.PRESENT_POSITION, 5)
    with pytest.raises(InputError, match="not adjacent"):
        bus.sync_write((CT.GOAL_POSITION, CT.TORQUE_LIMIT), {1: (1, 2)})
    with pytest.raises(InputError, match="servo ID 300"):
        bus.read(300, CT.ID)
    assert handler.sent == []


def test_reg_write_then_broadcast_action(bus, servos):
    for i in (1, 2):
        bus.reg_write(i, CT.LED, 1)
    assert [s.get(CT.LED) for s in servos] == [0, 0, 0]
    bus.action()
    assert [s.get(CT.LED) for s in servos] == [1, 1, 0]


def test_broadcast_write_gets_no_reply_and_reaches_all(bus, servos):
    bus.write(BROADCAST_ID, CT.TORQUE_ENABLE, 1)
    assert all(s.get(CT.TORQUE_ENABLE) == 1 for s in servos)


def test_error_bits_name_servo_register_and_words(bus):
    bus.write(2, CT.CCW_ANGLE_LIMIT, 600)
    with pytest.raises(AngleLimitError) as info:
        bus.write(2, CT.GOAL_POSITION, 700)
    message = str(info.value)
    assert "servo 2" in message and "goal position (address 30)" in message
    assert "goal outside the angle limits" in message and "0x02" in message
    assert info.value.servo_id == 2 and info.value.register is CT.GOAL_POSITION


def test_error_status_without_data_is_an_error_not_an_indexerror(bus, handler):
    from dynamixel_sdk import Protocol1PacketHandler

    past_the_table = Register(49, 2, "past the table", CT.PUNCH.access, CT.PUNCH.memory, None, 0, 0xFFFF)
    with pytest.raises(IndexError):  # the SDK's own pitfall
        Protocol1PacketHandler().read2ByteTxRx(handler, 1, 49)
    handler.is_using = False
    with pytest.raises(ServoError, match="value out of range") as info:
        bus.read(1, past_the_table)
    assert info.value.bits == ErrorBit.RANGE


def test_alarms_raise_with_the_value_or_are_tolerated(bus, servos):
    servos[0].raise_alarm(ErrorBit.OVERLOAD)
    with pytest.raises(OverloadError, match=r"servo 1.*overload.*restore_torque") as info:
        bus.read(1, CT.PRESENT_TEMPERATURE)
    assert info.value.value == servos[0].get(CT.PRESENT_TEMPERATURE)
    assert bus.read(1, CT.TORQUE_LIMIT, tolerate=ErrorBit.OVERLOAD) == 0


def test_stuck_is_using_flag_is_recovered(bus, handler):
    from dynamixel_sdk import COMM_PORT_BUSY, Protocol1PacketHandler

    handler.fail_next_write = serial.SerialException("device reports readiness but no data")
    with pytest.raises(PortError, match="loopback failed while writing"):
        bus.write(1, CT.LED, 1)
    assert not handler.is_using  # the SDK alone would leave it set ...
    handler.fail_next_write = serial.SerialException("again")
    with pytest.raises(serial.SerialException):
        Protocol1PacketHandler().write1ByteTxRx(handler, 1, CT.LED.address, 1)
    assert handler.is_using  # ... and answer PORT_BUSY from then on
    assert Protocol1PacketHandler().ping(handler, 1)[1] == COMM_PORT_BUSY
    assert bus.read(1, CT.ID) == 1  # the Bus recovers


def test_missing_servo_times_out_after_the_retries(bus, handler):
    with pytest.raises(NoReplyError, match=rf"servo 9, reading ID .* after {RETRIES} attempt") as info:
        bus.read(9, CT.ID)
    assert info.value.attempts == RETRIES and len(handler.sent) == RETRIES
    assert "meiosis-lab hw scan" in str(info.value)


@pytest.mark.parametrize("transaction", ["read", "write", "ping"])
def test_a_reply_landing_just_after_the_timeout_is_taken(bus, handler, servos, transaction):
    handler.late_next = 1  # e.g. the host stalled and the reader woke past its deadline
    if transaction == "read":
        assert bus.read(2, CT.GOAL_POSITION) == servos[1].get(CT.GOAL_POSITION)
    elif transaction == "write":
        bus.write(2, CT.LED, 1)
        assert servos[1].get(CT.LED) == 1
    else:
        assert bus.ping(2) == 0
    assert len(handler.sent) == 1  # taken, not sent again


def test_corrupt_replies_are_retried_then_reported(servos):
    bad = {"left": 2}

    def corrupt(reply):
        if bad["left"]:
            bad["left"] -= 1
            return reply[:-1] + bytes([reply[-1] ^ 0xFF])
        return reply

    handler = LoopbackHandler(servos, rewrite=corrupt)
    with Bus("loopback", handler=handler, latency_ms=1, retries=3) as bus:
        assert bus.read(1, CT.ID) == 1 and len(handler.sent) == 3
        bad["left"] = 5
        with pytest.raises(CorruptReplyError, match=r"servo 2.*corrupt 3 time"):
            bus.read(2, CT.ID)


def test_a_checksum_error_from_the_servo_is_sent_again(servos):
    garbled = {"left": 1}

    def servo_saw_garbage(reply):  # as if our instruction had been garbled on the wire
        if garbled["left"]:
            garbled["left"] -= 1
            body = bytes([reply[2], 2, ErrorBit.CHECKSUM])
            return b"\xff\xff" + body + bytes([checksum(body)])
        return reply

    handler = LoopbackHandler(servos, rewrite=servo_saw_garbage)
    with Bus("loopback", handler=handler, latency_ms=1) as bus:
        bus.write(3, CT.LED, 1)
    assert servos[2].get(CT.LED) == 1 and len(handler.sent) == 2


def test_status_return_level_one_writes_without_waiting(servos, handler):
    for s in servos:
        s.put(CT.STATUS_RETURN_LEVEL, 1)
    with Bus("loopback", handler=handler, latency_ms=1, status_return_level=1) as bus:
        bus.write(1, CT.LED, 1)
        assert bus.read(1, CT.LED) == 1
    assert len(handler.sent) == 2


def test_ftdi_latency_timer_is_checked_with_a_hint(tmp_path, handler):
    (tmp_path / "ttyUSB0").mkdir()
    (tmp_path / "ttyUSB0" / "latency_timer").write_text("16\n")
    assert ftdi_latency_timer("/dev/ttyUSB0", tmp_path) == 16
    assert ftdi_latency_timer("/dev/pts/3", tmp_path) is None
    with pytest.warns(LatencyWarning, match=r"16 ms.*echo 1 \| sudo tee .*latency_timer"):
        bus = Bus("/dev/ttyUSB0", handler=handler, sysfs_root=tmp_path)
    assert bus.latency_ms == 16  # replies arrive up to 16 ms late: keep the SDK's wait
    (tmp_path / "ttyUSB0" / "latency_timer").write_text("1\n")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        Bus("/dev/ttyUSB0", handler=handler, sysfs_root=tmp_path)


def test_sdk_latency_constant_is_lowered(bus):
    from dynamixel_sdk import port_handler

    assert port_handler.LATENCY_TIMER == 1


def test_port_errors_say_what_to_do(tmp_path):
    with pytest.raises(PortError, match=r"no such device|could not open"):
        Bus(str(tmp_path / "ttyUSB9"))
    with pytest.raises(InputError, match="does not accept 250000"):
        Bus("loopback", 250_000, handler=LoopbackHandler([]))
    with pytest.raises(HardwareError, match="closed"):
        b = Bus("loopback", handler=LoopbackHandler([]))
        b.close()
        b.ping(1)


def test_importing_the_kit_does_not_import_the_sdk():
    import subprocess
    import sys

    code = (
        "import sys, meiosis_lab, meiosis_lab.hardware; "
        "print(sorted(m for m in ('dynamixel_sdk', 'serial') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
