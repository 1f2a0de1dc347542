"""Stopping safely and the port as a USB adapter (issue 13, items 5 and 6), on the emulated bus:
Ctrl-C in ``follow`` leaves the arm holding, ``close`` parks it slowly before torque off, an
unplugged adapter is a ``HardwareError`` in words, and a second program gets a clear error."""

import threading
import time

import numpy as np
import pytest

from meiosis_lab.errors import HardwareError
from meiosis_lab.hardware import EmulatedBus, RealArm
from meiosis_lab.hardware.driver.bus import Bus
from meiosis_lab.hardware.driver.control_table import ControlTable as CT
from meiosis_lab.hardware.driver.real_arm import REST
from meiosis_lab.marker.writing import plan_writing

Q_A = np.radians([20, 70, -100, 10, -60, 15])


def coords(emu):
    return np.array(emu.state()["coords"][:6])


def test_ctrl_c_in_follow_leaves_the_arm_holding_then_close_parks_it_slowly():
    plan = plan_writing("I", speed=0.05)
    with EmulatedBus() as emu:
        arm = RealArm(emu.port)
        arm.move_joints(plan.q[0])
        send, calls = arm.bus.sync_write, []

        def interrupted(*args, **kwargs):
            calls.append(1)
            if len(calls) == 40:
                raise KeyboardInterrupt
            return send(*args, **kwargs)

        arm.bus.sync_write = interrupted
        with pytest.raises(KeyboardInterrupt):
            arm.follow(plan.t, plan.q)
        arm.bus.sync_write = send
        assert all(arm.bus.read(i, CT.TORQUE_ENABLE) for i in arm.ids)  # torque still on
        time.sleep(0.3)
        here = coords(emu)
        time.sleep(0.5)
        tick = np.array([s.resolution / s.reduction for s in arm.servos[:6]])
        assert np.all(np.abs(coords(emu) - here) <= 1.5 * tick)  # holding where it is

        samples, stop = [], threading.Event()

        def watch():
            while not stop.is_set():
                samples.append((time.monotonic(), coords(emu)))
                time.sleep(0.05)

        watcher = threading.Thread(target=watch)
        watcher.start()
        arm.close()
        time.sleep(1.0)  # torque is off: does anything fall?
        stop.set()
        watcher.join()
        assert not arm.bus.is_open
        t = np.array([s[0] for s in samples])
        q = np.array([s[1] for s in samples])
        speed = np.abs(np.diff(q, axis=0)) / np.diff(t)[:, None]
        slow = 0.5 * arm.max_speed  # [rad/s] half the arm's own speed limit: a slow move
        assert np.all(speed <= slow), speed.max(axis=0)
        assert np.all(np.abs(q[-1] - REST) <= np.radians(3.0))  # parked on the rest pose


def test_unplugging_mid_move_is_a_hardware_error_in_words_and_close_does_not_raise():
    emu = EmulatedBus().start()
    arm = RealArm(emu.port)
    try:
        timer = threading.Timer(0.5, emu.process.kill)
        timer.start()
        with pytest.raises(HardwareError, match="unplugged or lost power"):
            arm.move_joints(Q_A, duration=3.0)
        timer.join()
        arm.close()  # never raises
        assert not arm.bus.is_open
    finally:
        emu.stop()


def test_a_second_program_on_the_port_gets_a_clear_error():
    with EmulatedBus() as emu, RealArm(emu.port) as arm:
        with pytest.raises(HardwareError, match="another program has it open"):
            Bus(emu.port)
        arm.move_joints(Q_A)  # the first is undisturbed
