"""Reply timeouts on a busy machine (``reply_wait``): the SDK's deadline leaves out the reader's
stalls (bounded), and the wait for a late reply grows with the attempts. On a simulated clock:
the reader's looks at the port are placed in time, so nothing here depends on the machine."""

import numpy as np
import pytest
from dynamixel_sdk import PortHandler

from meiosis_lab.hardware.driver import reply_wait
from meiosis_lab.hardware.driver.reply_wait import (
    LATE_MOST,
    LATE_WAIT,
    MOST_STALL,
    STALL_GAP,
    late_wait,
    stall_aware,
    wait_for_bytes,
)


class ClockPort(PortHandler):
    """A ``PortHandler`` whose clock [ms] is set by the test."""

    def __init__(self) -> None:
        super().__init__("clock")
        self.now = 1000.0
        self.tx_time_per_byte = 0.01

    def getCurrentTime(self) -> float:
        return self.now


def _timed_out_after(port, looks) -> float | None:
    """Start an 18 ms wait at ``port.now``, look at the offsets ``looks`` [ms] after it; the
    offset of the first look that says "timed out", or None."""
    start = port.now
    port.setPacketTimeoutMillis(18.0)
    for t in looks:
        port.now = start + t
        if port.isPacketTimeout():
            return t
    return None


def test_a_reader_that_looks_regularly_times_out_as_the_sdk_does():
    port = stall_aware(ClockPort())
    assert _timed_out_after(port, np.arange(0.5, 40, 0.5)) == pytest.approx(18.5)


@pytest.mark.parametrize("stall", [5.0, 60.0, 300.0])
def test_a_stall_before_the_first_look_does_not_count(stall):
    port = stall_aware(ClockPort())
    looks = np.concatenate([[stall], stall + np.arange(0.5, 40, 0.5)])
    assert _timed_out_after(port, looks) == pytest.approx(stall + 18.5)
    plain = ClockPort()  # the SDK alone: the first look after the stall ends the wait
    assert _timed_out_after(plain, looks) == (stall if stall > 18 else pytest.approx(18.5))


def test_stalls_are_left_out_up_to_the_bound_so_a_missing_reply_is_still_reported():
    port = stall_aware(ClockPort())
    every = 1e3 * STALL_GAP * 2  # [ms] a reader that only ever runs after a stall
    looks = np.arange(every, 1e3 * (MOST_STALL + 1.0), every)
    t = _timed_out_after(port, looks)
    assert t is not None and 1e3 * MOST_STALL <= t <= 1e3 * MOST_STALL + 18 + every


def test_each_wait_starts_afresh():
    port = stall_aware(ClockPort())
    _timed_out_after(port, [300.0])
    assert _timed_out_after(port, np.arange(0.5, 40, 0.5)) == pytest.approx(18.5)
    assert stall_aware(port) is port  # wrapped once


def test_the_late_wait_grows_and_is_bounded():
    waits = [late_wait(n) for n in range(1, 8)]
    assert waits[0] == LATE_WAIT and max(waits) == LATE_MOST
    assert np.all(np.diff(waits) >= 0)


class Arrival:
    """``getBytesAvailable`` that says 0 until its ``after``-th call."""

    def __init__(self, after: int) -> None:
        self.calls, self.after = 0, after

    def getBytesAvailable(self) -> int:
        self.calls += 1
        return 6 if self.calls >= self.after else 0


def test_wait_for_bytes_sees_bytes_that_come_in_time_and_gives_up_otherwise(monkeypatch):
    clock = {"t": 0.0}
    monkeypatch.setattr(reply_wait.time, "monotonic", lambda: clock["t"])
    monkeypatch.setattr(reply_wait.time, "sleep", lambda s: clock.__setitem__("t", clock["t"] + s))
    assert wait_for_bytes(Arrival(after=5), 0.01)  # 4 polls of 0.5 ms: in time
    late = Arrival(after=10**6)
    assert not wait_for_bytes(late, 0.01)
    assert late.calls == pytest.approx(0.01 / 0.0005, abs=2)  # it polled for its 10 ms, no more
