"""Waiting for a reply on a busy machine: the time counted is the time the reader could read.

dynamixel-sdk counts a reply's timeout from the moment the instruction was written
(``PortHandler.setPacketTimeout``): about 18 ms at 1 Mbps with ``LATENCY_TIMER`` 8. On a busy
host the reader may not get a CPU for longer than that after its write, nor may the process
behind the port (an emulator, the USB driver's thread): it wakes past its deadline and gives up
on a reply that is on its way, and three such attempts fail a read that a quiet machine answers
in a millisecond. Two remedies, so that a busy machine costs time, not a failure:

- ``stall_aware(port)``: the SDK's deadline is pushed back by every pause between two looks at
  the port longer than ``STALL_GAP`` (the reader was not running: the OS scheduled it late),
  by ``MOST_STALL`` at most, so that a missing servo is still reported;
- ``late_wait(attempt)``: after the SDK's timeout the reply still owed is waited for, longer at
  each attempt (``LATE_WAIT x LATE_GROWTH ** (attempt - 1)``, ``LATE_MOST`` at most: 2, 24,
  300, 300 and 300 ms), before the instruction is sent again; a reply that comes meanwhile is
  taken (``port.late_status``). A missing servo is reported after about 1 s (``bus.RETRIES``, 5
  attempts), not 0.06 s: the price of not failing a busy machine's slow reply.
"""

from __future__ import annotations

import time

__all__ = [
    "stall_aware",
    "late_wait",
    "wait_for_bytes",
    "STALL_GAP",
    "MOST_STALL",
    "LATE_WAIT",
    "LATE_GROWTH",
]

STALL_GAP = 0.003  # [s] a pause between two looks at the port longer than this was a stall
MOST_STALL = 1.0  # [s] the most one wait is lengthened by stalls
LATE_WAIT = 0.002  # [s] the wait for a late reply after the first attempt's timeout ...
LATE_GROWTH = 12  # ... how many times longer each later attempt waits ...
LATE_MOST = 0.3  # [s] ... and the longest (under two CPU burners, replies came up to 0.32 s late)
_POLL = 0.0005  # [s] between looks at the port while waiting for a late reply


def stall_aware(port):
    """Make ``port.isPacketTimeout`` (dynamixel-sdk's deadline check) leave out the stalls.

    The SDK's receive loop looks at the port every ``_READ_WAIT`` (half a millisecond) while it
    waits; a longer pause between two looks, the first included (from the write), is time the
    reader did not run, and the deadline moves back by it. Returns ``port``.
    """
    if getattr(port, "_stall_aware", False):
        return port
    check, set_bytes, set_ms = port.isPacketTimeout, port.setPacketTimeout, port.setPacketTimeoutMillis
    state = {"last": 0.0, "added": 0.0}  # [ms], as the SDK counts: the last look, the time left out

    def fresh(setter):
        def begin(value) -> None:  # a new wait: from now, nothing left out yet
            setter(value)
            state.update(last=port.packet_start_time, added=0.0)

        return begin

    def is_packet_timeout() -> bool:
        now = port.getCurrentTime()  # [ms]
        gap = now - state["last"]
        if gap > 1e3 * STALL_GAP and state["added"] < 1e3 * MOST_STALL:
            push = min(gap, 1e3 * MOST_STALL - state["added"])
            port.packet_start_time += push
            state["added"] += push
        state["last"] = now
        return bool(check())

    port.setPacketTimeout, port.setPacketTimeoutMillis = fresh(set_bytes), fresh(set_ms)
    port.isPacketTimeout = is_packet_timeout
    port._stall_aware = True
    return port


def late_wait(attempt: int, most: float = LATE_MOST) -> float:
    """How long [s] to wait for the reply owed after attempt ``attempt`` (1, 2, ...) timed out,
    ``most`` [s] at the longest (``Bus.late_most``; a scan keeps it short)."""
    return min(most, LATE_WAIT * LATE_GROWTH ** (attempt - 1))


def wait_for_bytes(port, wait: float) -> bool:
    """Whether bytes arrive on ``port`` within ``wait`` [s] of the reader's own time (pauses of
    the reader longer than ``STALL_GAP`` do not count, ``MOST_STALL`` at most)."""
    left, last, stalled = wait, time.monotonic(), 0.0
    while True:
        try:
            if port.getBytesAvailable():
                return True
        except OSError:
            return False  # the transaction reports the lost adapter
        now = time.monotonic()
        gap = now - last
        if gap > STALL_GAP and stalled < MOST_STALL:
            stalled += gap
        else:
            left -= gap
        last = now
        if left <= 0:
            return False
        time.sleep(min(_POLL, left))
