"""The emulated servos' bus-level behaviour, through the real dynamixel-sdk on the pseudo-terminal:
the EEPROM kept across an emulator restart, two servos with one ID colliding, and the input
voltage alarm from a settable supply. Every emulator started here is stopped by its ``with``."""

import json

import pytest

from meiosis_lab.hardware import Bus, CorruptReplyError, EmulatedBus, NoReplyError, set_id
from meiosis_lab.hardware.driver.bus_errors import InputVoltageError
from meiosis_lab.hardware.driver.control_table import ControlTable as CT
from meiosis_lab.hardware.driver.control_table import ErrorBit


def test_the_eeprom_survives_a_restart_and_the_ram_does_not(tmp_path):
    path = tmp_path / "eeprom.json"
    with EmulatedBus(eeprom=str(path)) as emu, Bus(emu.port) as bus:
        bus.write(3, CT.RETURN_DELAY_TIME, 0)
        bus.write(3, CT.CW_ANGLE_LIMIT, 40)
        bus.write(5, CT.MAX_TORQUE, 600)
        set_id(bus, 6, 16)
        bus.write(3, CT.LED, 1)  # RAM
    assert set(json.loads(path.read_text())) == {str(i) for i in range(1, 8)}
    with EmulatedBus(eeprom=str(path)) as emu, Bus(emu.port) as bus:
        assert bus.read(3, CT.RETURN_DELAY_TIME) == 0 and bus.read(3, CT.CW_ANGLE_LIMIT) == 40
        assert bus.read(5, CT.MAX_TORQUE) == 600 and bus.read(5, CT.TORQUE_LIMIT) == 600
        assert bus.read(16, CT.MODEL_NUMBER) == 12
        with pytest.raises(NoReplyError):
            bus.ping(6)
        assert bus.read(3, CT.LED) == 0
    with EmulatedBus() as emu, Bus(emu.port) as bus:  # without the option: factory settings
        assert bus.read(3, CT.RETURN_DELAY_TIME) == 250 and bus.ping(6) == 0


def test_two_servos_with_one_id_garble_their_replies():
    with EmulatedBus() as emu, Bus(emu.port) as bus:
        bus.factory_reset(6)  # servo 6 is now ID 1, next to servo 1
        with pytest.raises((CorruptReplyError, NoReplyError)):
            bus.read(1, CT.PRESENT_POSITION)
        emu.inject(missing=[1])  # unplug servo 1: the other ID-1 servo answers cleanly
        assert bus.read(1, CT.RETURN_DELAY_TIME) == 250
        set_id(bus, 1, 6)
        emu.inject(missing=[])
        assert bus.read_each(range(1, 8), CT.ID) == list(range(1, 8))


def test_a_low_supply_sets_the_input_voltage_bit_in_every_status():
    with EmulatedBus(supply=8.0) as emu, Bus(emu.port) as bus:
        assert bus.read(2, CT.PRESENT_VOLTAGE) == 80  # inside 6.0..14.0 V: no alarm
        emu.command("supply", volts=5.0)
        with pytest.raises(InputVoltageError):
            bus.read(2, CT.PRESENT_VOLTAGE)
        assert bus.read(2, CT.PRESENT_VOLTAGE, tolerate=ErrorBit.INPUT_VOLTAGE) == 50
        with pytest.raises(InputVoltageError):  # the write is done; its status carries the alarm
            bus.write(2, CT.ALARM_LED, ErrorBit.INPUT_VOLTAGE)
        assert emu.state()["alarm_led"]["2"] and not emu.state()["alarm_led"]["3"]
        with pytest.raises(InputVoltageError):
            bus.write(2, CT.MIN_VOLTAGE_LIMIT, 50)  # 5.0 V is now allowed
        assert bus.read(2, CT.PRESENT_VOLTAGE) == 50
