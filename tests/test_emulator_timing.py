"""The emulated bus's timing: the scheduling priority it asks for (checked on the child process
through the operating system), the guard that drops real time, and the optional USB-adapter
latency. How replies fare on a busy machine is measured in benchmarks/emulator_under_load.py."""

import os
import subprocess
import sys
import time

import pytest

from meiosis_lab.errors import InputError
from meiosis_lab.hardware import Bus, EmulatedBus
from meiosis_lab.hardware.driver.control_table import ControlTable as CT
from meiosis_lab.hardware.emulator.emu_priority import NICE, POLICIES, RealtimeGuard, raise_priority

linux = pytest.mark.skipif(not hasattr(os, "sched_getscheduler"), reason="Linux scheduler calls")


def _allowed(policy: str) -> bool:
    """Whether a fresh process may take ``policy`` (asked of the system in a child)."""
    code = {
        "realtime": "import os; os.sched_setscheduler(0, os.SCHED_RR, os.sched_param(1))",
        "nice": f"import os; os.setpriority(os.PRIO_PROCESS, 0, {NICE})",
    }[policy]
    return subprocess.run([sys.executable, "-c", code], capture_output=True).returncode == 0


@linux
@pytest.mark.parametrize("policy", POLICIES)
def test_the_emulator_runs_at_the_priority_it_reports(policy):
    with EmulatedBus(priority=policy) as emu:
        granted = emu.state()["priority"]
        pid = emu.process.pid
        scheduler, nice = os.sched_getscheduler(pid), os.getpriority(os.PRIO_PROCESS, pid)
    wanted = {"auto": ["realtime", "nice"], "realtime": ["realtime", "nice"], "nice": ["nice"], "none": []}[
        policy
    ]
    expected = next((p for p in wanted if _allowed(p)), "none")
    assert granted == expected
    assert (scheduler == os.SCHED_RR) == (granted == "realtime")
    if granted == "nice":
        assert nice == NICE
    if granted == "none":
        assert scheduler == os.SCHED_OTHER and nice == os.getpriority(os.PRIO_PROCESS, 0)


def test_an_unknown_priority_is_refused_before_anything_changes():
    before = os.getpriority(os.PRIO_PROCESS, 0)
    with pytest.raises(ValueError, match="'fastest' is not one of auto, realtime, nice, none"):
        raise_priority("fastest")
    assert os.getpriority(os.PRIO_PROCESS, 0) == before
    with pytest.raises(InputError, match=r"^config\['priority'\] must be one of \['auto', 'nice'"):
        EmulatedBus(priority="fastest")  # refused before a child is started
    config = '{"priority": "fastest"}'  # the command line refuses it too: no port, no orphan
    run = subprocess.run(
        [sys.executable, "-m", "meiosis_lab.hardware.emulator", "--config", config],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode != 0 and "port:" not in run.stdout and "InputError" in run.stderr


def test_the_guard_drops_real_time_from_a_process_that_keeps_a_core_busy():
    # a share a spinning process gets even on a crowded machine (20 runnable on 2 cores: 0.1),
    # and that a sleeper never reaches
    share, demoted = 0.05, []
    guard = RealtimeGuard("realtime", share=share, period=0.2, demote=lambda: demoted.append(1))
    end = time.monotonic() + 10.0
    while guard.policy == "realtime" and time.monotonic() < end:  # a runaway loop: all CPU
        guard.check()
    assert guard.policy.startswith("nice") and demoted == [1]
    idle = RealtimeGuard("realtime", share=share, period=0.2, demote=lambda: demoted.append(2))
    for _ in range(25):  # a sleeper: far below the share
        time.sleep(0.02)
        idle.check()
    assert idle.policy == "realtime" and demoted == [1]
    assert RealtimeGuard("nice", share=0.0, period=0.0).check() == "nice"  # nothing to drop


@pytest.mark.parametrize("latency", [0.001, 0.016])
def test_the_adapter_latency_holds_every_reply(latency):
    # the SDK's latency as the kit sets it for such an adapter (latency.sdk_latency_for)
    with (
        EmulatedBus(adapter_latency=latency) as emu,
        Bus(emu.port, latency_ms=max(8, round(latency * 1e3))) as bus,
    ):
        model = emu.register(1, CT.MODEL_NUMBER)
        took = []
        for k in range(20):
            began = time.perf_counter()
            assert bus.read(1 + k % 7, CT.MODEL_NUMBER) == model
            took.append(time.perf_counter() - began)
    assert min(took) >= latency  # no reply comes sooner than the adapter passes it on


def test_a_latency_out_of_range_is_refused():
    from meiosis_lab.hardware.emulator.pty_server import Emulator

    with pytest.raises(InputError, match=r"^config\['adapter_latency'\] must be .* in \[0, 1\]; got 2"):
        Emulator({"adapter_latency": 2.0})
