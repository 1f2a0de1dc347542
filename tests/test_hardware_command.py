"""``meiosis-lab hw``: emulate prints its port and serves; scan and set-id work on it."""

import os
import signal
import subprocess
import sys

import pytest

from meiosis_lab.cli import main
from meiosis_lab.hardware import Bus
from meiosis_lab.hardware.driver.control_table import ControlTable as CT


@pytest.fixture(scope="module")
def emulated_port():
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    process = subprocess.Popen(
        [sys.executable, "-m", "meiosis_lab", "hw", "emulate", "--faults", '{"missing": [5]}'],
        stdout=subprocess.PIPE,
        text=True,
        env=env,
    )
    try:
        line = process.stdout.readline().strip()
        assert line.startswith("port: /dev/pts/"), line
        yield line.split()[1]
    finally:
        process.send_signal(signal.SIGINT)  # Ctrl-C: a clean exit
        assert process.wait(timeout=10) == 0
        process.stdout.close()


def test_scan_lists_the_servos_that_answer(emulated_port, capsys):
    assert main(["hw", "scan", emulated_port, "--baudrate", "1000000"]) == 0
    out = capsys.readouterr().out
    assert [int(line.split()[1]) for line in out.splitlines()] == [1, 2, 3, 4, 6, 7]
    assert "AX-12A" in out


def test_set_id_moves_a_servo_and_refuses_a_taken_id(emulated_port, capsys):
    assert main(["hw", "set-id", emulated_port, "6", "5"]) == 0  # 5 is free (missing)
    with Bus(emulated_port) as bus:
        assert bus.read(5, CT.ID) == 5
    assert main(["hw", "set-id", emulated_port, "5", "1"]) == 2
    assert "ID 1 is taken" in capsys.readouterr().err
    assert main(["hw", "set-id", emulated_port, "5", "6"]) == 0
