"""Full bus cycles a second against the emulated bus, beside the 1 Mbps wire-time ceiling.

A cycle is what a control loop on the AX-12A does each tick: read the six joints' present
positions one READ at a time (the AX-12A has no SYNC_READ) and send one SYNC_WRITE of the six
goals. The ceiling counts the cycle's bytes on the wire (10 bits a byte, 8N1) plus the servos'
return delay before each status packet; a USB adapter adds its own latency on top.

Run: ``python benchmarks/bus_cycle.py [seconds]``.
"""

from __future__ import annotations

import sys
import time

from meiosis_lab.hardware import Bus, EmulatedBus
from meiosis_lab.hardware.driver.control_table import ControlTable as CT
from meiosis_lab.hardware.driver.protocol import wire_bytes

BAUD = 1_000_000  # [bit/s]
BITS_PER_BYTE = 10  # start + 8 data + stop
JOINTS = range(1, 7)


def cycle_bytes(n: int = len(JOINTS)) -> int:
    """Bytes on the wire of one cycle: n READs (address, length) and their status packets
    (two data bytes), then one SYNC_WRITE (start, length, n x (ID + two bytes))."""
    reads = n * (wire_bytes(2) + wire_bytes(CT.PRESENT_POSITION.size))
    sync = wire_bytes(2 + n * (1 + CT.GOAL_POSITION.size))
    return reads + sync


def ceiling_hz(return_delay_s: float, n: int = len(JOINTS)) -> float:
    """Cycles a second the wire allows: bytes x bit time + n return delays."""
    return 1.0 / (cycle_bytes(n) * BITS_PER_BYTE / BAUD + n * return_delay_s)


def measure(bus: Bus, seconds: float) -> float:
    """Cycles a second of read-six-then-sync-write-six on ``bus``."""
    count, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        goals = bus.read_each(JOINTS, CT.PRESENT_POSITION)
        bus.sync_write(CT.GOAL_POSITION, dict(zip(JOINTS, goals)))
        count += 1
    return count / (time.perf_counter() - start)


def main(seconds: float = 3.0) -> None:
    delays = {"0 us": 0, "500 us (factory)": CT.RETURN_DELAY_TIME.default}
    with EmulatedBus() as emu, Bus(emu.port, BAUD) as bus:
        hold = dict(zip(JOINTS, bus.read_each(JOINTS, CT.PRESENT_POSITION)))
        bus.sync_write(CT.GOAL_POSITION, hold)
        bus.sync_write(CT.TORQUE_ENABLE, dict.fromkeys(JOINTS, 1))
        print(
            f"bus cycle = {len(JOINTS)} READs of present position + 1 SYNC_WRITE of "
            f"{len(JOINTS)} goals = {cycle_bytes()} bytes at {BAUD / 1e6:g} Mbps"
        )
        print(f"{'return delay':>18} | {'measured (emulated bus)':>24} | {'wire ceiling':>22} | ratio")
        for label, units in delays.items():
            for i in JOINTS:
                bus.write(i, CT.RETURN_DELAY_TIME, units)
            delay = units * 2e-6  # [s], 2 us a unit
            hz, top = measure(bus, seconds), ceiling_hz(delay)
            print(
                f"{label:>18} | {hz:9.0f} Hz ({1e3 / hz:5.2f} ms) | {top:7.0f} Hz "
                f"({1e3 / top:5.2f} ms) | {hz / top:5.2f}"
            )
        bus.sync_write(CT.TORQUE_ENABLE, dict.fromkeys(JOINTS, 0))
    print(
        "The emulator answers through a pseudo-terminal with no wire time; on a real bus add "
        "the USB adapter's latency (about 1 ms a transaction with latency_timer = 1)."
    )


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 3.0)
