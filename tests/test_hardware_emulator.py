"""The emulated bus as a separate process on a pseudo-terminal, driven by the real dynamixel-sdk
through ``Bus``: scan, read-backs against the emulator's own state, EEPROM settings, the packet
log, and a clean life cycle (no orphan process)."""

import json
import os
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from meiosis_lab.hardware import Bus, EmulatedBus, NoReplyError, scan, set_id
from meiosis_lab.hardware.driver.bringup import scan_baudrates
from meiosis_lab.hardware.driver.control_table import SPEED_UNIT_RPM
from meiosis_lab.hardware.driver.control_table import ControlTable as CT
from meiosis_lab.hardware.driver.protocol import Instruction
from meiosis_lab.hardware.driver.servo_map import model_numeric
from meiosis_lab.hardware.driver.servo_mounting import ServoMounting
from meiosis_lab.hardware.driver.units import rpm_to_rad_s
from meiosis_lab.model import default_model


@pytest.fixture(scope="module")
def emu():
    with EmulatedBus() as e:
        yield e


@pytest.fixture
def bus(emu):
    with Bus(emu.port) as b:
        yield b


def test_scan_finds_the_seven_servos(emu):
    seen = []
    hits = scan(emu.port, baudrates=[1_000_000], progress=seen.append)
    assert [(h.id, h.model_number) for h in hits] == [(i, 12) for i in range(1, 8)]
    assert seen[-1].done == seen[-1].total == 254 and len(seen[-1].found) == 7


def test_a_missing_servo_owes_no_reply_to_drain(bus):
    """A PING that gets no answer leaves nothing owed: its reply carries no data to mistake, and
    a scan's 247 missing IDs each drained at ``close`` made a scan of 7 servos take 67 s, not 5."""
    with pytest.raises(NoReplyError):
        bus.ping(200)
    assert not bus._owed


def test_scan_sweeps_the_baud_rates_the_sdk_accepts(emu, bus):
    rates = scan_baudrates()
    assert 1_000_000 in rates and 57_600 in rates and 250_000 not in rates
    bus.write(7, CT.BAUD_RATE, 34)  # servo 7 to 57 600 bit/s
    try:
        hits = scan(emu.port, baudrates=rates, ids=range(1, 9))
        assert {(h.baudrate, h.id) for h in hits} == {(1_000_000, i) for i in range(1, 7)} | {(57_600, 7)}
    finally:
        with Bus(emu.port, 57_600) as slow:
            slow.write(7, CT.BAUD_RATE, 1)
    bus.set_baudrate(1_000_000)  # the terminal's speed is shared by every handle on it
    bus.ping(7)


def test_goals_arrive_and_read_backs_agree_with_the_emulator(emu, bus):
    model = default_model()
    joints = ServoMounting.default(model).joints(model)
    hold = dict(zip(range(1, 8), bus.read_each(range(1, 8), CT.PRESENT_POSITION)))
    bus.sync_write(CT.GOAL_POSITION, hold)  # hold the pose the arm sagged to
    bus.sync_write(CT.TORQUE_ENABLE, dict.fromkeys(range(1, 8), 1))
    goals = {1: 600, 4: 450, 6: 530}
    bus.sync_write(CT.GOAL_POSITION, goals)
    present, deadline = None, time.monotonic() + 8
    while time.monotonic() < deadline:  # until the servos have settled
        time.sleep(0.2)
        now = bus.read_each(range(1, 8), CT.PRESENT_POSITION)
        if present is not None and np.abs(np.subtract(now, present)).max() <= 1:
            break
        present = now
    before = bus.read_each(range(1, 8), CT.PRESENT_POSITION)
    state = emu.state()
    after = bus.read_each(range(1, 8), CT.PRESENT_POSITION)
    for i, g in goals.items():
        assert abs(after[i - 1] - g) <= 4  # the compliance slope lets a servo sag a little
    truth = [joints[k].ticks_float(state["coords"][k]) for k in range(7)]
    for k in range(7):  # the emulator's truth lies between the read-backs around it
        assert min(before[k], after[k]) - 1 <= truth[k] <= max(before[k], after[k]) + 1, k
    assert all(emu.register(i, CT.GOAL_POSITION) == g for i, g in goals.items())
    bus.sync_write(CT.TORQUE_ENABLE, dict.fromkeys(range(1, 8), 0))


def test_present_load_and_speed_come_from_the_simulation(emu, bus):
    start = bus.read(2, CT.PRESENT_POSITION)
    bus.write(2, CT.GOAL_POSITION, start)
    bus.write(2, CT.TORQUE_ENABLE, 1)
    bus.write(2, CT.GOAL_POSITION, start + 150)  # lift the upper arm off its stop
    time.sleep(0.2)
    assert bus.read(2, CT.PRESENT_LOAD) & 1023 > 500  # lifting: most of the stall torque
    deadline = time.monotonic() + 3
    while bus.read(2, CT.PRESENT_SPEED) & 1023 > 2 and time.monotonic() < deadline:
        time.sleep(0.05)
    assert bus.read(2, CT.PRESENT_LOAD) & 1023 > 100  # the shoulder holds the arm up
    bus.write(2, CT.MOVING_SPEED, 100)  # 11.1 rpm at the horn
    bus.write(2, CT.GOAL_POSITION, start)
    time.sleep(0.1)
    t0, p0 = time.monotonic(), bus.read(2, CT.PRESENT_POSITION)
    time.sleep(0.3)
    rate = (p0 - bus.read(2, CT.PRESENT_POSITION)) / (time.monotonic() - t0)  # [ticks/s]
    expected = rpm_to_rad_s(100 * SPEED_UNIT_RPM) / default_model().ax12a["resolution"]
    assert 0.7 * expected < rate < 1.15 * expected
    bus.write(2, CT.TORQUE_ENABLE, 0)
    volts = model_numeric(default_model(), "ax12a_voltage")  # the supply the model assumes
    assert bus.read(2, CT.PRESENT_VOLTAGE) == round(volts * 10)  # [0.1 V]
    assert bus.read(2, CT.PRESENT_TEMPERATURE) > 0


def test_return_delay_and_status_return_level(emu, bus):
    def read_times(n):  # [s] each of n reads, request to reply
        times = []
        for _ in range(n):
            start = time.perf_counter()
            bus.read(3, CT.ID)
            times.append(time.perf_counter() - start)
        return times

    delay = 254 * 2e-6  # [s] register 254: 508 us before every reply (2 us a unit)
    bus.write(3, CT.RETURN_DELAY_TIME, 254)
    # a reply never comes before its delay: a loaded host can only make it later
    delayed = min(read_times(20))
    assert delayed >= delay
    bus.write(3, CT.RETURN_DELAY_TIME, 0)
    # without it the reply comes sooner: by more than half the delay, in the quickest of 200
    # reads (a loaded host slows some reads, not all 200)
    assert min(read_times(200)) < delayed - delay / 2
    bus.write(3, CT.RETURN_DELAY_TIME, 250)
    with Bus(emu.port, status_return_level=1) as quiet:
        bus.write(3, CT.STATUS_RETURN_LEVEL, 1)  # answered at the old level 2
        with pytest.raises(NoReplyError):
            bus.write(3, CT.LED, 1)  # level 1: writes get no status ...
        quiet.write(3, CT.LED, 1)  # ... and a bus told so does not wait for one
        assert quiet.read(3, CT.LED) == 1
        quiet.write(3, CT.STATUS_RETURN_LEVEL, 2)  # not answered: the old level is 1
    bus.write(3, CT.LED, 0)


def test_reg_write_action_and_reset(emu, bus):
    bus.reg_write(5, CT.LED, 1)
    assert bus.read(5, CT.REGISTERED) == 1 and bus.read(5, CT.LED) == 0
    bus.action()
    assert bus.read(5, CT.LED) == 1
    bus.write(6, CT.RETURN_DELAY_TIME, 0)
    set_id(bus, 6, 20)
    assert bus.read(20, CT.RETURN_DELAY_TIME) == 0
    bus.factory_reset(20)  # back to factory: ID 1, next to the real servo 1
    emu.inject(missing=[1])  # unplug servo 1 so that the reset one can be told apart
    try:
        assert bus.read(1, CT.RETURN_DELAY_TIME) == 250
        set_id(bus, 1, 6)
    finally:
        emu.inject(missing=[])
    assert bus.read_each(range(1, 8), CT.ID) == list(range(1, 8))


def test_set_id_refuses_a_taken_id(bus):
    from meiosis_lab.errors import HardwareError

    with pytest.raises(HardwareError, match="ID 2 is taken"):
        set_id(bus, 3, 2)


def test_every_instruction_is_logged(emu, bus):
    before = len(emu.packets())
    bus.ping(4)
    bus.write(4, CT.LED, 1)
    bus.sync_write(CT.LED, {4: 0, 5: 0})
    logged = emu.packets()[before:]
    assert [(p.id, p.code) for p in logged] == [
        (4, Instruction.PING),
        (4, Instruction.WRITE),
        (254, Instruction.SYNC_WRITE),
    ]


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT])
def test_a_signal_stops_the_emulator_cleanly(signum):
    emu = EmulatedBus().start()
    try:
        assert emu.port.startswith("/dev/pts/")
        emu.process.send_signal(signum)
        assert emu.process.wait(timeout=10) == 0
    finally:
        emu.stop()


_PARENT = """
import sys
from meiosis_lab.hardware import EmulatedBus
emu = EmulatedBus().start()
print(emu.process.pid, emu.log_path.parent, flush=True)
import os; os._exit(0)  # die without stopping it
"""


def test_no_orphan_when_the_parent_dies():
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    out = subprocess.run([sys.executable, "-c", _PARENT], capture_output=True, text=True, env=env, timeout=60)
    pid, folder = out.stdout.split()
    pid = int(pid)
    shutil.rmtree(folder, ignore_errors=True)  # the dead parent could not remove it
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline:
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return  # gone (its stdin closed)
        with open(f"/proc/{pid}/stat") as f:
            if f.read().split()[2] == "Z":
                return  # exited, awaiting its reaper
        time.sleep(0.05)
    os.kill(pid, signal.SIGKILL)
    pytest.fail(f"emulator {pid} outlived its parent")


def test_state_reports_faults_and_alarms(emu):
    state = emu.state()
    assert set(state["registers"]) == {str(i) for i in range(1, 8)}
    assert json.loads(json.dumps(state["faults"]))["missing"] == []
