"""``meiosis-lab teach --port``: a reloaded page's new kernel waits for the old one's port.

The level below Voilà (``viz.app.open_held``, which ``connect`` opens a real port with) on the
emulated bus, a pseudo-terminal that ``RealArm`` locks exclusively as it locks a real port. The
"previous page's kernel" is a separate process holding the port; it lets go when its stdin
closes, as a kernel does when Voilà shuts it down. Every wait is for a condition.
"""

import importlib
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

pytest.importorskip("dynamixel_sdk")

from meiosis_lab import hardware as hw
from meiosis_lab.errors import HardwareError, InputError
from meiosis_lab.viz import app
from meiosis_lab.viz.app import HELD, open_held

PATIENCE = 120.0  # [s] the longest any wait here may take
HOLDER = (
    "import sys\n"
    "from meiosis_lab import hardware as hw\n"
    "arm = hw.RealArm(sys.argv[1], retries=6)\n"
    "print('held', flush=True)\n"
    "sys.stdin.read()\n"
    "arm.close()\n"
)


@pytest.fixture(scope="module")
def emu():
    with hw.EmulatedBus() as e:
        yield e


class Output:
    """What the code under test printed so far (``capsys`` read as it goes)."""

    def __init__(self, capsys):
        self.capsys, self.text = capsys, ""

    def __call__(self) -> str:
        self.text += self.capsys.readouterr().out
        return self.text


def until(condition, timeout=PATIENCE):
    end = time.monotonic() + timeout
    while not (value := condition()) and time.monotonic() < end:
        time.sleep(0.02)
    return value


def test_a_new_page_waits_for_the_previous_pages_kernel_to_let_go(emu, capsys):
    old = subprocess.Popen(
        [sys.executable, "-c", HOLDER, emu.port], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True
    )
    try:
        assert old.stdout.readline().strip() == "held"
        result = {}

        def new_page():
            try:
                result["arm"] = open_held(emu.port, handover=PATIENCE, retries=6)
            except Exception as exc:
                result["error"] = exc

        page = threading.Thread(target=new_page)
        page.start()
        output = Output(capsys)
        assert until(lambda: HELD in output()), result  # it waits, and says so
        assert page.is_alive() and not result  # still waiting while the old kernel holds it
        old.stdin.close()  # the old kernel shuts down: its lock goes with its process
        assert old.wait(timeout=PATIENCE) == 0
        page.join(timeout=PATIENCE)
        assert "arm" in result, result
        arm = result["arm"]
        try:
            assert np.all(np.isfinite(arm.q))  # it talks to the servos
        finally:
            arm.close()
        assert output().count(HELD) == 1  # said once, not at every try
    finally:
        if old.poll() is None:
            old.kill()
            old.wait()


def test_a_port_held_past_the_handover_is_an_error_naming_it(emu, capsys):
    holder = hw.RealArm(emu.port, retries=6)  # a second tab, or another program, keeps it
    try:
        with pytest.raises(HardwareError, match="still held") as info:
            open_held(emu.port, handover=1.0, retries=6)
        assert emu.port in str(info.value)
        assert capsys.readouterr().out.count(HELD) == 1
    finally:
        holder.close()
    arm = open_held(emu.port, handover=0.0, retries=6)  # free again: opens at once
    arm.close()


def test_a_port_that_fails_for_another_reason_is_not_waited_for(tmp_path, capsys):
    with pytest.raises(hw.PortError, match="no such device"):
        open_held(str(tmp_path / "ttyUSB9"), handover=PATIENCE)
    assert HELD not in capsys.readouterr().out


@pytest.mark.parametrize("bad", [-1.0, float("nan"), 1e6, "long"])
def test_a_bad_handover_is_refused(bad):
    with pytest.raises(InputError, match="handover"):
        open_held("/dev/ttyUSB0", handover=bad)


def test_connect_opens_a_port_through_the_handover(monkeypatch):
    seen = []
    monkeypatch.setattr(app, "open_held", lambda port, handover: seen.append((port, handover)) or "arm")
    pendant_module = importlib.import_module("meiosis_lab.viz.teach")  # the name is the function's
    monkeypatch.setattr(pendant_module, "teach", lambda arm: ("pendant", arm))
    assert app.connect("/dev/ttyUSB7", handover=3.0) == ("pendant", "arm")
    assert seen == [("/dev/ttyUSB7", 3.0)]
