"""Protocol 1.0 on bytes, the control table, and one emulated AX-12A's instruction logic.

No process, no terminal: packets are built and parsed here, checked against the packets the real
dynamixel-sdk builds, and fed to ``EmulatedServo``.
"""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from meiosis_lab.errors import InputError
from meiosis_lab.hardware.driver.control_table import (
    REGISTERS,
    RESERVED,
    TABLE_SIZE,
    ErrorBit,
    baud_register_for,
    baudrate_of,
    describe_errors,
    register_at,
)
from meiosis_lab.hardware.driver.control_table import ControlTable as CT
from meiosis_lab.hardware.driver.protocol import (
    BROADCAST_ID,
    Instruction,
    PacketReader,
    checksum,
    instruction_packet,
    parse_one,
    status_packet,
    sync_write_blocks,
)
from meiosis_lab.hardware.emulator.emulated_servo import EmulatedServo


def sdk_bytes(build):
    """The bytes dynamixel-sdk's Protocol1PacketHandler writes for ``build(handler, port)``."""
    from dynamixel_sdk import Protocol1PacketHandler

    from tests.loopback import LoopbackHandler

    port = LoopbackHandler([])
    port.setupPort(1_000_000)
    build(Protocol1PacketHandler(), port)
    return port.sent


# -- packets ---------------------------------------------------------------------------------
def test_checksum_of_the_e_manual_example():
    # e-manual, Protocol 1.0: "FF FF 01 04 02 2B 01 CC" reads the internal temperature of ID 1
    assert checksum(bytes([0x01, 0x04, 0x02, 0x2B, 0x01])) == 0xCC
    assert instruction_packet(1, Instruction.READ, bytes([0x2B, 0x01])) == bytes.fromhex("ffff0104022b01cc")


@pytest.mark.parametrize(
    "name, build, ours",
    [
        ("ping", lambda ph, p: ph.ping(p, 3), instruction_packet(3, Instruction.PING)),
        ("read", lambda ph, p: ph.read2ByteTxRx(p, 5, 36), instruction_packet(5, 2, bytes([36, 2]))),
        (
            "write",
            lambda ph, p: ph.write2ByteTxRx(p, 2, 30, 0x1FF),
            instruction_packet(2, Instruction.WRITE, bytes([30, 0xFF, 0x01])),
        ),
        (
            "reg_write",
            lambda ph, p: ph.regWriteTxRx(p, 4, 30, 2, [0x00, 0x02]),
            instruction_packet(4, Instruction.REG_WRITE, bytes([30, 0x00, 0x02])),
        ),
        ("action", lambda ph, p: ph.action(p, BROADCAST_ID), instruction_packet(254, 5)),
        ("reset", lambda ph, p: ph.factoryReset(p, 6), instruction_packet(6, Instruction.RESET)),
    ],
)
def test_our_packets_are_the_sdks(name, build, ours):
    assert sdk_bytes(build)[0] == ours


def test_sync_write_packet_matches_the_sdk_and_splits_back():
    from dynamixel_sdk import GroupSyncWrite, Protocol1PacketHandler

    from tests.loopback import LoopbackHandler

    port = LoopbackHandler([])
    port.setupPort(1_000_000)
    group = GroupSyncWrite(port, Protocol1PacketHandler(), 30, 2)
    for i in range(1, 7):
        group.addParam(i, [i, 2])
    group.txPacket()
    raw = port.sent[0]
    assert len(raw) == 26  # the wire-time ceiling's sync write of six goals
    packet = parse_one(raw)
    assert packet.id == BROADCAST_ID and packet.code == Instruction.SYNC_WRITE
    start, blocks = sync_write_blocks(packet.params)
    assert start == 30 and blocks == {i: bytes([i, 2]) for i in range(1, 7)}
    with pytest.raises(InputError):
        sync_write_blocks(bytes([30, 2, 1, 0]))  # a block cut short


@settings(max_examples=200, deadline=None)
@given(
    st.integers(0, 254),
    st.integers(0, 255),
    st.binary(max_size=40),
    st.binary(max_size=12),
    st.lists(st.integers(1, 9), max_size=6),
)
def test_reader_finds_packets_in_noise_and_any_split(servo_id, code, params, noise, cuts):
    raw = instruction_packet(servo_id, code, params)
    stream = noise.replace(b"\xff", b"\x00") + raw + raw
    reader, found, i = PacketReader(), [], 0
    for c in cuts + [len(stream)]:
        found += reader.feed(stream[i : i + c])
        i += c
    found += reader.feed(stream[i:])
    assert [p.raw for p in found] == [raw, raw]
    assert all(p.checksum_ok and p.id == servo_id and p.params == params for p in found)


def test_reader_flags_a_bad_checksum_and_skips_a_triple_ff():
    raw = bytearray(instruction_packet(1, Instruction.PING))
    raw[-1] ^= 0x01
    (bad,) = PacketReader().feed(bytes(raw))
    assert not bad.checksum_ok
    (good,) = PacketReader().feed(b"\xff" + instruction_packet(2, Instruction.PING))
    assert good.id == 2 and good.checksum_ok
    with pytest.raises(InputError):
        parse_one(instruction_packet(1, 1)[:-1])


# -- control table ---------------------------------------------------------------------------
def test_control_table_is_whole_and_does_not_overlap():
    covered = [a for r in REGISTERS for a in r.addresses]
    assert len(covered) == len(set(covered))
    assert set(covered) | RESERVED == set(range(TABLE_SIZE))
    assert register_at(37) is CT.PRESENT_POSITION and register_at(10) is None
    assert CT.MODEL_NUMBER.default == 12 and CT.RETURN_DELAY_TIME.default == 250
    assert all(r.low <= r.default <= r.high for r in REGISTERS if r.default is not None)


def test_register_checks_name_value_and_range():
    assert CT.GOAL_POSITION.to_bytes(513) == b"\x01\x02"
    with pytest.raises(InputError, match=r"goal position \(address 30\) = 1024 .* 0\.\.1023"):
        CT.GOAL_POSITION.check(1024)
    with pytest.raises(InputError, match="integer"):
        CT.ID.check(2.5)


def test_error_bits_in_words_and_baud_rates():
    assert describe_errors(0) == "no error"
    assert describe_errors(0x24) == "overheating, overload"
    assert describe_errors(ErrorBit.CHECKSUM) == "checksum error in the instruction"
    assert baudrate_of(1) == 1_000_000 and baud_register_for(57_600) == 34
    with pytest.raises(InputError, match=r"250000|nearest"):
        baud_register_for(921_600)


# -- one emulated servo ----------------------------------------------------------------------
def run(servo, servo_id, instruction, params=b""):
    reply = servo.execute(parse_one(instruction_packet(servo_id, instruction, bytes(params))))
    return None if reply is None else parse_one(reply)


def test_ping_read_and_write():
    s = EmulatedServo(3)
    assert run(s, 3, Instruction.PING).code == 0
    status = run(s, 3, Instruction.READ, [0, 3])
    assert status.id == 3 and status.params == bytes([12, 0, 24])
    assert run(s, 3, Instruction.WRITE, [30, 0x00, 0x02]).code == 0
    assert s.get(CT.GOAL_POSITION) == 512


@pytest.mark.parametrize(
    "params, bit",
    [
        ([36, 0, 1], ErrorBit.RANGE),  # present position is read-only
        ([30, 0x00, 0x04], ErrorBit.RANGE),  # goal 1024
        ([10, 0], ErrorBit.RANGE),  # reserved address
        ([49, 0, 0], ErrorBit.RANGE),  # past the table
        ([16, 3], ErrorBit.RANGE),  # status return level 3
        ([30], ErrorBit.INSTRUCTION),  # no data
    ],
)
def test_bad_writes_change_nothing(params, bit):
    s = EmulatedServo(1)
    before = bytes(s.memory)
    assert run(s, 1, Instruction.WRITE, params).code == bit
    assert bytes(s.memory) == before


def test_angle_limits_refuse_goals_outside():
    s = EmulatedServo(1)
    run(s, 1, Instruction.WRITE, [6, 100, 0, 200, 0])  # CW 100, CCW 200
    goal = s.get(CT.GOAL_POSITION)
    assert run(s, 1, Instruction.WRITE, [30, 250, 0]).code == ErrorBit.ANGLE_LIMIT
    assert s.get(CT.GOAL_POSITION) == goal
    assert run(s, 1, Instruction.WRITE, [30, 150, 0]).code == 0


def test_read_errors_carry_no_data():
    s = EmulatedServo(1)
    assert run(s, 1, Instruction.READ, [48, 3]).code == ErrorBit.RANGE
    assert run(s, 1, Instruction.READ, [48, 3]).params == b""
    assert run(s, 1, Instruction.READ, [36]).code == ErrorBit.INSTRUCTION


def test_checksum_and_instruction_errors():
    s = EmulatedServo(1)
    raw = bytearray(instruction_packet(1, Instruction.WRITE, bytes([25, 1])))
    raw[-1] ^= 0xFF
    status = parse_one(s.execute(parse_one(bytes(raw))))
    assert status.code == ErrorBit.CHECKSUM and s.get(CT.LED) == 0
    assert run(s, 1, 0x92).code == ErrorBit.INSTRUCTION  # BULK_READ: not on an AX-12A
    assert run(s, 1, Instruction.ACTION).code == ErrorBit.INSTRUCTION  # nothing registered


def test_reg_write_waits_for_action():
    s = EmulatedServo(1)
    assert run(s, 1, Instruction.REG_WRITE, [25, 1]).code == 0
    assert s.get(CT.LED) == 0 and s.get(CT.REGISTERED) == 1
    assert run(s, BROADCAST_ID, Instruction.ACTION) is None  # broadcast: no status
    assert s.get(CT.LED) == 1 and s.get(CT.REGISTERED) == 0


@pytest.mark.parametrize(
    "level, answered",
    [
        (0, {Instruction.PING}),
        (1, {Instruction.PING, Instruction.READ}),
        (2, {Instruction.PING, Instruction.READ, Instruction.WRITE}),
    ],
)
def test_status_return_level(level, answered):
    s = EmulatedServo(1)
    s.put(CT.STATUS_RETURN_LEVEL, level)
    for instruction, params in (
        (Instruction.PING, []),
        (Instruction.READ, [0, 1]),
        (Instruction.WRITE, [25, 1]),
    ):
        assert (run(s, 1, instruction, params) is not None) == (instruction in answered)
    assert run(s, BROADCAST_ID, Instruction.PING) is None


def test_reset_restores_the_factory_table_after_replying():
    s = EmulatedServo(5)
    run(s, 5, Instruction.WRITE, [4, 34])  # 57 600 bit/s
    run(s, 5, Instruction.WRITE, [5, 0])
    status = run(s, 5, Instruction.RESET)
    assert status.id == 5
    assert s.id == 1 and s.get(CT.BAUD_RATE) == 1 and s.get(CT.RETURN_DELAY_TIME) == 250


def test_lock_freezes_the_eeprom():
    s = EmulatedServo(1)
    assert run(s, 1, Instruction.WRITE, [47, 1]).code == 0
    assert run(s, 1, Instruction.WRITE, [5, 0]).code == ErrorBit.RANGE
    assert run(s, 1, Instruction.WRITE, [47, 0]).code == ErrorBit.RANGE  # until power-off
    assert run(s, 1, Instruction.WRITE, [25, 1]).code == 0  # RAM still writable


def test_shutdown_zeroes_the_torque_limit_until_it_is_written():
    s = EmulatedServo(1)
    s.raise_alarm(ErrorBit.OVERLOAD)
    assert s.get(CT.TORQUE_LIMIT) == 0
    assert run(s, 1, Instruction.PING).code == ErrorBit.OVERLOAD
    assert run(s, 1, Instruction.WRITE, [34, 0xFF, 0x03]).code == 0
    assert s.get(CT.TORQUE_LIMIT) == 1023 and run(s, 1, Instruction.PING).code == 0


def test_status_packet_bytes():
    assert status_packet(1, 0x20, b"\x10") == bytes.fromhex("ffff010320") + bytes(
        [0x10, checksum(bytes([1, 3, 0x20, 0x10]))]
    )
