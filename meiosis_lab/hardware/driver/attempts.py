"""One bus transaction's attempts: send, wait (longer each time) for a reply that is late, send
again, and tally the replies a servo may still owe.

A missing or corrupt reply, and the servo's checksum error (our instruction was garbled on the
way), are tried again up to the bus's ``retries``. After the SDK's timeout the reply still owed
is waited for first (``reply_wait.late_wait``, growing at each attempt) and taken if it comes
(``port.late_status``): on a busy machine that beats sending the instruction again. Every
attempt that timed out may still be answered, so the tally (``Tally.owed``) goes to the bus,
which drains those replies (``resync``) before it asks the servo anything else.
"""

from __future__ import annotations

import time

from .bus_errors import CorruptReplyError, NoReplyError, PortError, ServoError
from .control_table import ErrorBit
from .port import TermiosError, flush, late_status
from .reply_wait import late_wait, wait_for_bytes

__all__ = ["Tally", "attempt", "checked", "lost_adapter", "RETRY_PAUSE"]

RETRY_PAUSE = 0.002  # [s] wait for the rest of a corrupt reply to land before flushing it


class Tally:
    """One transaction's tally: attempt number, replies still owed, whether the servo answered."""

    def __init__(self) -> None:
        self.number, self.owed, self.answered = 0, 0, False


def lost_adapter(port_name: str, action: str, servo_id: int, exc: Exception) -> PortError:
    """The ``PortError`` of a port that failed mid-transaction, in words."""
    return PortError(
        f"{port_name} failed while {action} servo {servo_id}: the adapter was unplugged or lost "
        f"power ({exc}); plug it in, power the servos, and open the arm again."
    )


def attempt(bus, call, servo_id, register, action, tolerate, late, tally: Tally):
    """Run ``call`` (returning ``value, comm result, error byte``) up to ``bus.retries`` times.

    Args:
        bus: the ``Bus`` (its port, packet handler, lock, retries).
        call: one try of the transaction.
        servo_id, register, action: for messages.
        tolerate: error bits that do not raise.
        late: ``late(status packet) -> (value, error byte)``, or None (broadcasts).
        tally: counts the attempts and the replies owed.

    Raises:
        NoReplyError, CorruptReplyError: after the last attempt; ``PortError``: the port failed;
        ``ServoError``: the reply's error byte.
    """
    from dynamixel_sdk import (
        COMM_NOT_AVAILABLE,
        COMM_RX_CORRUPT,
        COMM_RX_TIMEOUT,
        COMM_SUCCESS,
        COMM_TX_ERROR,
        COMM_TX_FAIL,
    )

    port, failure = bus._port, COMM_RX_TIMEOUT
    for tally.number in range(1, bus.retries + 1):
        with bus._lock:
            port.is_using = False  # a stale flag from an exception: recover it
            try:
                value, comm, error = call()
            except IndexError:  # read*ByteTxRx on an error status without data
                value, comm, error = None, COMM_RX_CORRUPT, 0
            except (OSError, TermiosError) as exc:  # serial.SerialException is an OSError
                raise lost_adapter(bus.port_name, action, servo_id, exc) from exc
            finally:
                port.is_using = False
        if comm == COMM_SUCCESS:
            tally.answered = True
            if error & ErrorBit.CHECKSUM and tally.number < bus.retries:
                continue  # the servo saw a garbled instruction: send it again
            return checked(value, error, servo_id, register, action, tolerate)
        if comm in (COMM_TX_FAIL, COMM_TX_ERROR, COMM_NOT_AVAILABLE):
            raise PortError(
                f"{bus.port_name}: could not send to servo {servo_id} while {action} "
                f"({bus._ph.getTxRxResult(comm)})."
            )
        failure = comm
        tally.owed += comm == COMM_RX_TIMEOUT
        with bus._lock:
            waited = comm == COMM_RX_TIMEOUT and late is not None
            taken = (
                _late_reply(port, bus._ph, servo_id, late, late_wait(tally.number, bus.late_most))
                if waited
                else None
            )
            if taken is not None:
                tally.owed -= 1
                tally.answered = True
                late_value, late_error = taken
                return checked(late_value, late_error, servo_id, register, action, tolerate)
            try:
                flush(port, 0.0 if waited else RETRY_PAUSE)
            except TermiosError as exc:
                raise lost_adapter(bus.port_name, action, servo_id, exc) from exc
    cls = CorruptReplyError if failure == COMM_RX_CORRUPT else NoReplyError
    raise cls(servo_id, register, action, bus.retries)


def _late_reply(port, ph, servo_id, late, wait: float):
    """The first status packet from ``servo_id`` within ``wait`` [s] that ``late`` accepts (a
    reply of the expected length), as ``(value, error byte)``; packets it does not accept (a
    reply to some older request) are dropped. None if none comes."""
    deadline = time.monotonic() + wait
    while wait_for_bytes(port, max(0.0, deadline - time.monotonic())):
        status = late_status(port, ph, servo_id, 0.0)
        taken = late(status) if status is not None else None
        if taken is not None:
            return taken
        if time.monotonic() >= deadline:
            break
    return None


def checked(value, error, servo_id, register, action, tolerate):
    """``value``, unless the error byte has a bit outside ``tolerate``: then its ``ServoError``."""
    if error & ~tolerate & 0x7F:
        exc = ServoError.from_status(servo_id, register, action, error)
        exc.value = value
        raise exc
    return value
