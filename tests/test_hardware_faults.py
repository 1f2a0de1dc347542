"""Every fault the emulated bus injects yields the documented exception or a successful retry,
and the port stays usable afterwards. Faults are injected at run time into one emulator."""

import time

import pytest

from meiosis_lab.errors import HardwareError
from meiosis_lab.hardware import (
    Bus,
    CorruptReplyError,
    EmulatedBus,
    NoReplyError,
    OverheatingError,
    OverloadError,
    RealArm,
    scan,
)
from meiosis_lab.hardware.driver.control_table import ControlTable as CT
from meiosis_lab.hardware.driver.control_table import ErrorBit
from meiosis_lab.hardware.driver.protocol import Instruction
from meiosis_lab.hardware.driver.resync import MARKER_ADDRESS, MARKER_LENGTH


@pytest.fixture(scope="module")
def emu():
    with EmulatedBus(faults={"seed": 7}) as e:
        yield e


@pytest.fixture
def bus(emu):
    with Bus(emu.port, retries=3) as b:
        yield b
    emu.inject(
        drop_next={}, corrupt_next={}, late_next={}, drop_rate=0.0, corrupt_rate=0.0, delay=0.0, missing=[]
    )


def still_usable(bus):
    assert bus.read_each(range(1, 8), CT.ID) == list(range(1, 8))


def reads_of(emu, servo_id, since, markers=False):
    """The READ packets to ``servo_id`` since packet ``since``: the requests, or (``markers``)
    the bus's resync markers after a timeout (``resync``: 5 bytes at address 0)."""
    return [
        p
        for p in emu.packets()[since:]
        if p.id == servo_id
        and p.code == Instruction.READ
        and (list(p.params) == [MARKER_ADDRESS, MARKER_LENGTH]) == markers
    ]


def test_a_dropped_reply_is_retried(emu, bus):
    before = len(emu.packets())
    emu.inject(drop_next={3: 2})
    assert bus.read(3, CT.ID) == 3
    assert len(reads_of(emu, 3, before)) == 3  # two lost, the third answered
    assert len(reads_of(emu, 3, before, markers=True)) == 1  # then the line put in step
    still_usable(bus)


def test_replies_dropped_every_time_raise_no_reply(emu, bus):
    emu.inject(drop_next={4: 3})
    with pytest.raises(NoReplyError, match=r"servo 4, reading present position.*3 attempt"):
        bus.read(4, CT.PRESENT_POSITION)
    still_usable(bus)


def test_a_corrupted_reply_is_retried(emu, bus):
    emu.inject(corrupt_next={2: 1})
    assert bus.read(2, CT.MODEL_NUMBER) == 12
    still_usable(bus)


def test_replies_corrupted_every_time_raise_corrupt_reply(emu, bus):
    emu.inject(corrupt_next={5: 3})
    with pytest.raises(CorruptReplyError, match=r"servo 5.*corrupt 3 time"):
        bus.read(5, CT.TORQUE_LIMIT)
    still_usable(bus)


def test_a_slow_reply_inside_the_timeout_just_arrives(emu, bus):
    emu.inject(delay=0.003)
    start = time.perf_counter()
    assert bus.read(6, CT.ID) == 6
    assert time.perf_counter() - start >= 0.003
    emu.inject(delay=0.0)
    still_usable(bus)


def test_a_reply_held_past_the_timeout_is_caught_on_a_retry(emu, bus):
    timeout = (2 * bus.latency_ms + 2) / 1000  # dynamixel-sdk's reply timeout [s]
    emu.inject(late_next={1: 1}, late=1.5 * timeout)
    assert bus.read(1, CT.ID) == 1
    time.sleep(0.05)  # let the other answers land, then they must not confuse later reads
    still_usable(bus)


def test_random_loss_is_absorbed_by_the_retries(emu, bus):
    emu.inject(drop_rate=0.2, corrupt_rate=0.1, seed=3)
    with Bus(emu.port, retries=6) as patient:
        assert [patient.read(3, CT.ID) for _ in range(40)] == [3] * 40
    emu.inject(drop_rate=0.0, corrupt_rate=0.0)
    still_usable(bus)


def test_a_missing_servo(emu, bus):
    emu.inject(missing=[6])
    with pytest.raises(NoReplyError, match="servo 6, pinging"):
        bus.ping(6)
    assert [h.id for h in scan(emu.port, baudrates=[1_000_000], ids=range(1, 9))] == [1, 2, 3, 4, 5, 7]
    with pytest.raises(NoReplyError, match="joint6: servo 6"):
        RealArm(emu.port, exclusive=False)  # the test keeps its own Bus open beside it
    emu.inject(missing=[])
    bus.set_baudrate(1_000_000)
    still_usable(bus)


def test_overload_shuts_the_servo_down_until_the_torque_limit_is_restored(emu, bus):
    emu.command("overload", id=2)
    with pytest.raises(OverloadError, match=r"servo 2.*overload.*restore_torque") as info:
        bus.read(2, CT.PRESENT_POSITION)
    assert info.value.bits & ErrorBit.OVERLOAD and info.value.value is not None
    assert emu.register(2, CT.TORQUE_LIMIT) == 0  # as a real AX-12A does on shutdown
    bus.write(2, CT.TORQUE_LIMIT, bus.read(2, CT.MAX_TORQUE, tolerate=ErrorBit.OVERLOAD))
    assert bus.read(2, CT.TORQUE_LIMIT) == 1023
    still_usable(bus)


def test_overheating_raises_until_the_servo_cools(emu, bus):
    emu.command("overheat", id=4)
    with pytest.raises(OverheatingError, match=r"servo 4.*overheating.*cool"):
        bus.ping(4)
    assert bus.read(4, CT.PRESENT_TEMPERATURE, tolerate=0x7F) > bus.read(
        4, CT.TEMPERATURE_LIMIT, tolerate=0x7F
    )
    assert emu.register(4, CT.TORQUE_LIMIT) == 0
    emu.command("cool", id=4)
    bus.write(4, CT.TORQUE_LIMIT, 1023)
    still_usable(bus)


def test_real_arm_reports_overload_by_joint_and_restores_torque(emu, bus):
    with RealArm(emu.port, exclusive=False) as arm:  # beside the test's own Bus
        emu.command("overload", id=3)
        with pytest.raises(OverloadError, match=r"joint3: servo 3.*overload"):
            arm.move_joints(arm.q)
        (s3,) = [s for s in arm.status() if s.id == 3]
        assert s3.shut_down and "overload" in s3.errors
        with pytest.raises(HardwareError, match=r"torque limit 0.*restore_torque"):
            arm.torque_on()
        arm.restore_torque()
        assert all(not s.shut_down and s.errors == "no error" for s in arm.status())
        arm.torque_on()
    still_usable(bus)


def test_faults_configured_at_start():
    with EmulatedBus(faults={"missing": [7], "drop_next": {1: 1}}, overload=[2]) as emu, Bus(emu.port) as bus:
        assert bus.read(1, CT.ID) == 1  # its first reply was dropped, the retry got one
        with pytest.raises(NoReplyError, match="servo 7"):
            bus.ping(7)
        with pytest.raises(OverloadError, match="servo 2"):
            bus.ping(2)


@pytest.mark.parametrize(
    "fields, named",
    [
        ({"drop_rate": 0.5, "delay": -0.1}, r"^delay must be a wait \[s\] in \[0, 10\]"),
        ({"drop_rate": 0.5, "drop_next": {"three": 1}}, r"^drop_next key 'three' must be a servo ID"),
        ({"drop_rate": 0.5, "missing": "7"}, r"^missing must be a list of servo IDs"),
        ({"drop_rate": 0.5, "late_next": {3: float("nan")}}, r"^late_next\[3\] must be a count"),
        ({"drop_rate": 0.5, "corrupt_rate": 2}, r"^corrupt_rate must be a probability in \[0, 1\]"),
        ({"drop_rate": 0.5, "lag": 1}, r"^unknown fault\(s\) \['lag'\]"),
    ],
)
def test_a_bad_fault_is_refused_and_changes_nothing(fields, named):
    from meiosis_lab.errors import InputError
    from meiosis_lab.hardware.emulator.faults import Faults

    faults = Faults(drop_next={"3": 2}, missing=[5])  # the IDs as a JSON object's keys, taken
    before = faults.as_dict()
    assert before["drop_next"] == {3: 2}
    with pytest.raises(InputError, match=named):
        faults.update(**fields)
    assert faults.as_dict() == before  # all or nothing: drop_rate was not set either
