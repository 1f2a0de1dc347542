"""The bus after a timeout: a reply that comes late is never taken for the next request's answer
(the resync marker drains it), and ``scan`` reports a corrupt or duplicated ID instead of
aborting. Against the emulated bus, whose registers are read back through its control channel."""

import time

import pytest

from meiosis_lab.hardware import Bus, EmulatedBus, NoReplyError, scan
from meiosis_lab.hardware.driver import bus as bus_module
from meiosis_lab.hardware.driver import reply_wait
from meiosis_lab.hardware.driver.arm_setup import check_models
from meiosis_lab.hardware.driver.bringup import CORRUPT_ID, DUPLICATE_ID
from meiosis_lab.hardware.driver.control_table import ControlTable as CT

LATE = 0.12  # [s] a stalled reply: past the timeout of several attempts (about 20 ms each)


@pytest.fixture(autouse=True)
def reader_stalls_count(monkeypatch):
    """These tests need their timeouts to happen: a busy machine's stalls of the reader would
    otherwise be left out of the wait and the late reply taken (``test_reply_wait`` tests that)."""
    monkeypatch.setattr(reply_wait, "MOST_STALL", 0.0)


@pytest.fixture(scope="module")
def emu():
    with EmulatedBus() as e:
        yield e


def _stall_then_read(emu, servo_id):
    """A position read whose reply is held ``LATE`` s (one attempt: it fails), then a patient
    model-number read of the same servo; returns what that read got."""
    emu.inject(late_next={servo_id: 1}, late=LATE)
    with Bus(emu.port, retries=1) as bus:
        with pytest.raises(NoReplyError, match=f"servo {servo_id}, reading present position"):
            bus.read(servo_id, CT.PRESENT_POSITION)
        bus.retries = 12  # attempts spanning far more than LATE
        return bus.read(servo_id, CT.MODEL_NUMBER), bus.dropped


def test_a_late_reply_is_drained_and_the_next_read_gets_its_own_answer(emu):
    model = emu.register(2, CT.MODEL_NUMBER)
    assert emu.register(2, CT.PRESENT_POSITION) != model  # a stale answer would show
    value, dropped = _stall_then_read(emu, 2)
    assert value == model
    assert dropped >= 1  # the late position reply was seen, and dropped


def test_without_the_drain_the_late_reply_answers_the_next_read(emu, monkeypatch):
    """The hazard the drain removes, shown with it switched off (the marker "comes back" at
    once, and nothing is dropped)."""
    monkeypatch.setattr(bus_module, "resync", lambda port, ph, servo_id: (True, 0))
    assert emu.register(3, CT.PRESENT_POSITION) > 300  # joint 3 is far from tick 12
    value, _ = _stall_then_read(emu, 3)
    assert value > 300  # an old position (the arm may have moved since), not the model number


def test_a_servo_whose_marker_never_comes_back_is_not_asked_again(emu, monkeypatch):
    """A drain that fails (the marker's reply lost too) leaves the late reply possible: the
    next request raises ``NoReplyError`` instead of taking whatever comes."""
    tries = []
    monkeypatch.setattr(bus_module, "resync", lambda port, ph, servo_id: tries.append(servo_id) or (False, 0))
    emu.inject(late_next={6: 1}, late=LATE)
    with Bus(emu.port, retries=1) as bus:
        with pytest.raises(NoReplyError):
            bus.read(6, CT.PRESENT_POSITION)
        bus.retries = 3
        with pytest.raises(NoReplyError, match="servo 6, reading model number"):
            bus.read(6, CT.MODEL_NUMBER)
        assert tries == [6, 6, 6]  # one drain per attempt, and nothing asked of the servo
        time.sleep(LATE)  # the late reply has gone by (a serial line keeps the replies' order)
        assert bus.read(5, CT.MODEL_NUMBER) == 12  # another servo is not held up
        monkeypatch.undo()
        assert bus.read(6, CT.MODEL_NUMBER) == 12  # with a working drain it answers again


def _left_by_another_program(emu, servo_id):
    """A position read whose reply comes ``LATE`` s late, on a bus closed without draining it
    (a program that exits, or crashes, mid-wait): the reply lands on the next program's bus."""
    emu.inject(late_next={servo_id: 1}, late=LATE)
    with Bus(emu.port, retries=1) as bus:
        with pytest.raises(NoReplyError):
            bus.read(servo_id, CT.PRESENT_POSITION)
        bus._owed.clear()  # the drain ``close`` would do, skipped


def test_a_late_reply_from_another_program_is_not_taken_for_the_model_number(emu):
    """``RealArm``'s model check reads the model number with the ID register (four bytes): the
    late two-byte position reply cannot pass for it, and is dropped."""
    _left_by_another_program(emu, 1)
    with Bus(emu.port, retries=6) as bus:
        check_models(bus, [1, 2], ["joint1", "joint2"])  # no "model 5xx, not an AX-12A"


def test_a_plain_model_number_read_takes_it(emu):
    """The hazard the four-byte read removes: a two-byte read gets the old position."""
    assert emu.register(3, CT.PRESENT_POSITION) > 300
    _left_by_another_program(emu, 3)
    with Bus(emu.port, retries=6) as bus:
        assert bus.read(3, CT.MODEL_NUMBER) > 300


def test_every_request_after_a_stall_gets_its_own_answer(emu):
    """Stalls on several servos in a row, each followed by reads of every servo: each read
    returns that servo's own ID register."""
    with Bus(emu.port, retries=1) as bus:
        for servo_id in (4, 5, 4):
            emu.inject(late_next={servo_id: 1}, late=0.05)
            with pytest.raises(NoReplyError):
                bus.read(servo_id, CT.PRESENT_POSITION)
            bus.retries = 6
            assert [bus.read(i, CT.ID) for i in [servo_id, *range(1, 8)]] == [servo_id, *range(1, 8)]
            bus.retries = 1


def test_scan_reports_a_corrupt_id_and_goes_on(emu):
    emu.inject(corrupt_next={3: 50})
    try:
        hits = scan(emu.port, baudrates=[1_000_000], ids=range(1, 10))
    finally:
        emu.inject(corrupt_next={})
    assert [h.id for h in hits] == list(range(1, 8))  # the scan went on past ID 3
    bad = [h for h in hits if h.problem]
    assert [(h.id, h.problem, h.model_number) for h in bad] == [(3, CORRUPT_ID, None)]
    assert all(h.model_number == 12 for h in hits if not h.problem)


def test_scan_reports_two_servos_answering_to_one_id():
    with EmulatedBus() as emu:
        with Bus(emu.port) as bus:
            bus.write(7, CT.ID, 3)  # the gripper's servo given ID 3 too (as after a RESET)
        hits = scan(emu.port, baudrates=[1_000_000], ids=range(1, 10))
    assert [h.id for h in hits] == [1, 2, 3, 4, 5, 6]
    problems = {h.id: h.problem for h in hits if h.problem}
    assert list(problems) == [3] and problems[3] in (DUPLICATE_ID, CORRUPT_ID)
