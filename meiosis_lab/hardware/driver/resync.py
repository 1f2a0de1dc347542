"""After a timeout, the line put back in step, so that a late reply is never taken for the answer
to the next request.

A Protocol 1.0 status packet carries no sequence number: a reply that comes after the driver
stopped waiting for it (a stalled host, a USB adapter's latency, an emulator that waited for a
CPU) looks like the answer to whatever was asked next, and a model-number read returns 511, an
old position. But a servo answers the packets it receives one at a time, in order, so every
reply still on its way comes before the reply to any later request. After a timeout the bus
therefore sends a marker, a READ of the ``MARKER_LENGTH`` bytes at address 0 (model number,
firmware, ID, baud rate), and discards every packet that comes before the marker's reply: a
status packet with ``MARKER_LENGTH`` data bytes whose ID byte (control table address 3) is
the servo's own ID, which no other request of the kit asks for.
"""

from __future__ import annotations

import time

__all__ = ["resync", "MARKER_ADDRESS", "MARKER_LENGTH", "RESYNC_WAIT"]

MARKER_ADDRESS = 0  # the marker READ starts at the model number ...
MARKER_LENGTH = 5  # ... and reads model number (2), firmware, ID and baud rate
_ID_OFFSET = 3  # the ID register's place in the marker's data
RESYNC_WAIT = 0.25  # [s] longest wait for the marker's reply (a stalled emulator, a busy host)
_HEADER = 5  # bytes of a status packet before its data: FF FF ID LEN ERR


def resync(port, ph, servo_id: int, wait: float = RESYNC_WAIT) -> tuple[bool, int]:
    """Send the marker READ to ``servo_id`` and read until its reply, dropping what came first.

    Args:
        port: the ``PortHandler`` (the caller holds the bus's lock and clears ``is_using``).
        ph: the ``Protocol1PacketHandler``.
        servo_id: the servo that may still owe replies.
        wait: give up after this long [s].

    Returns:
        ``(in_step, dropped)``: whether the marker's reply came (the line is in step again),
        and how many packets before it were dropped.
    """
    from dynamixel_sdk import COMM_RX_CORRUPT, COMM_SUCCESS

    if ph.readTx(port, servo_id, MARKER_ADDRESS, MARKER_LENGTH) != COMM_SUCCESS:
        return False, 0  # readTx clears the input before it sends
    deadline, dropped = time.monotonic() + wait, 0
    while (left := deadline - time.monotonic()) > 0:
        port.setPacketTimeoutMillis(1e3 * left)
        status, comm = ph.rxPacket(port)
        if comm == COMM_SUCCESS and is_marker(status, servo_id):
            return True, dropped
        if comm not in (COMM_SUCCESS, COMM_RX_CORRUPT):
            break
        dropped += 1
    return False, dropped


def is_marker(status, servo_id: int) -> bool:
    """Whether the status packet ``status`` (bytes, header included) answers the marker."""
    return (
        len(status) == _HEADER + MARKER_LENGTH + 1
        and status[2] == servo_id
        and status[3] == MARKER_LENGTH + 2
        and status[_HEADER + _ID_OFFSET] == servo_id
    )
