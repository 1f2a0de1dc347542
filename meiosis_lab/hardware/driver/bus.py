"""``Bus``: AX-12A servos on one Protocol 1.0 port, through dynamixel-sdk.

Every call goes through ``_transact``, which owns the SDK's pitfalls (reference/ax12a.md):

- a bounded number of attempts on a missing or corrupt reply, and on the servo's checksum
  error (our instruction was garbled on the way), with the input flushed in between
  (``attempts``); a reply late on a busy machine is waited for, longer at each attempt, and
  the stalls of the reader do not count against its timeout (``reply_wait``);
- the SDK's ``is_using`` flag, left set by an exception inside a write, is cleared before and
  after every call (this object serialises its calls with a lock, so a set flag is stale);
- reads go through ``readTxRx`` and are checked for length, because ``read2ByteTxRx`` raises
  ``IndexError`` on a status packet that carries an error byte and no data;
- failures become ``HardwareError`` subclasses naming the servo, register and error bits;
- the receive loop waits on the port instead of spinning a core (``port.quiet_port_handler``);
- after a timeout, the replies a servo may still owe are drained before anything else is asked
  of it (``resync``: a marker READ, and everything before its reply dropped), so a late reply
  is never taken for the next request's answer; a servo whose marker does not come back is
  not asked anything else (``NoReplyError``), and ``close`` drains what is owed, so that the
  next program on the port does not get it.

dynamixel-sdk is imported when a ``Bus`` opens, never at ``import meiosis_lab``.
"""

from __future__ import annotations

import itertools
import threading
from collections.abc import Mapping, Sequence
from typing import Any

from ...errors import InputError
from .attempts import Tally, attempt
from .bus_errors import NoReplyError, PortError
from .control_table import ControlTable, Register
from .latency import SYSFS_USB_SERIAL, sdk_latency_for, set_sdk_latency
from .port import TermiosError, open_hint, quiet_port_handler, stray_bytes
from .protocol import BROADCAST_ID, Instruction
from .reply_wait import LATE_MOST, stall_aware
from .resync import resync

__all__ = ["Bus", "RETRIES"]

RETRIES = 5  # attempts per transaction: under two CPU burners a reply was 0.4 to 0.7 s late
# about once in 4,000 reads, past three attempts (reply_wait.late_wait: 2, 24, 300, 300, 300 ms)

_STRAY_WAIT = 0.003  # [s] for a second reply to land after the first (return delay <= 0.5 ms)


def _sdk():
    import dynamixel_sdk

    return dynamixel_sdk


class Bus:
    """A serial port with AX-12A servos on it.

    Args:
        port: serial device, e.g. ``/dev/ttyUSB0`` (Linux), ``COM3`` (Windows),
                ``/dev/tty.usbserial-*`` (macOS), or an emulated bus's ``/dev/pts/N``.
        baudrate: bus speed [bit/s]; one an AX-12A's baud register gives (default 1 000 000).
        retries: attempts per transaction on a missing or corrupt reply (at least 1); a
            missing servo is reported after about 1 s with the default ``RETRIES``.
        latency_ms: dynamixel-sdk's ``LATENCY_TIMER`` [ms]; None chooses from the adapter.
        status_return_level: what the servos answer (0 ping only, 1 ping + read, 2 all); writes
            wait for a status packet only at level 2.
        sysfs_root: sysfs folder of USB serial devices (for the FTDI latency check).
        handler: a ``dynamixel_sdk.PortHandler`` (or subclass) to use instead of opening
            ``port``; tests pass one that speaks bytes to emulated servos in memory.
        exclusive: lock the port, so that another program opening it gets a clear error
            (``RealArm`` does; bring-up tools such as ``scan`` share it).
    """

    def __init__(
        self,
        port: str,
        baudrate: int = 1_000_000,
        *,
        retries: int = RETRIES,
        latency_ms: int | None = None,
        status_return_level: int = 2,
        sysfs_root=SYSFS_USB_SERIAL,
        handler=None,
        exclusive: bool = False,
    ) -> None:
        if retries < 1:
            raise InputError(f"retries = {retries}; it must be at least 1.")
        self.port_name = port
        self.retries = retries
        self.late_most = LATE_MOST  # [s] the longest wait for a late reply (reply_wait.late_wait)
        self.status_return_level = ControlTable.STATUS_RETURN_LEVEL.check(status_return_level)
        self.latency_ms = sdk_latency_for(port, latency_ms, sysfs_root)
        self._lock = threading.RLock()
        self._port = handler
        self._ph: Any = None  # the SDK's Protocol1PacketHandler, made by open()
        self._owed: dict[int, int] = {}  # servo ID -> replies it may still send (timeouts)
        self.dropped = 0  # late replies dropped by ``resync`` so far
        self.exclusive = exclusive
        self.open(baudrate)

    # -- port ------------------------------------------------------------------------------
    def open(self, baudrate: int) -> None:
        """Open the port at ``baudrate`` [bit/s] (reopen if open)."""
        sdk = _sdk()
        set_sdk_latency(self.latency_ms)
        if self._port is None:
            self._port = quiet_port_handler(self.port_name, self.exclusive)
        stall_aware(self._port)
        self._ph = sdk.Protocol1PacketHandler()
        self.set_baudrate(baudrate)

    def set_baudrate(self, baudrate: int) -> None:
        """Change the host's bus speed [bit/s] (not the servos')."""
        if self._port.getCFlagBaud(int(baudrate)) <= 0:
            raise InputError(
                f"the port does not accept {baudrate} bit/s. An AX-12A's bus runs at "
                f"2,000,000/(n + 1) bit/s within 3 % for its baud register n from 1 to 254 "
                f"(the factory n = 1 gives 1,000,000)."
            )
        with self._lock:
            self._owed.clear()  # a reply at the old speed cannot be read at the new one
            try:
                self._port.setBaudRate(int(baudrate))
            except Exception as exc:  # serial.SerialException is an OSError subclass
                raise PortError(open_hint(self.port_name, exc)) from exc
            finally:
                self._port.is_using = False
        self.baudrate = int(baudrate)

    @property
    def is_open(self) -> bool:
        return self._port is not None and self._port.is_open

    def close(self) -> None:
        """Drain the replies servos still owe (``resync``), then close the port (idempotent;
        never raises, even with the adapter gone)."""
        with self._lock:
            if self.is_open:
                for servo_id in list(self._owed):
                    self._resync(servo_id)
                try:
                    self._port.closePort()
                except (OSError, TermiosError):
                    self._port.is_open = False

    def __enter__(self) -> Bus:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def stray_bytes(self, wait: float = _STRAY_WAIT) -> int:
        """Bytes that arrive within ``wait`` [s] after the last reply (a second servo answering
        to the same ID, a reply after its timeout), dropped; 0 on a clean line."""
        with self._lock:
            return stray_bytes(self._port, wait)

    # -- transactions ----------------------------------------------------------------------
    def ping(self, servo_id: int, *, tolerate: int = 0) -> int:
        """Ping one servo; raises ``NoReplyError`` if it does not answer.

        Returns:
            The status packet's error byte (only bits in ``tolerate`` can be set; others raise).
        """
        packet = [0, 0, _check_id(servo_id, broadcast=False), 2, Instruction.PING, 0]

        def call():
            _, comm, error = self._ph.txRxPacket(self._port, list(packet))
            return error, comm, error

        return self._transact(
            call, servo_id, None, "pinging", tolerate, late=lambda status: (status[4], status[4]), owes=False
        )

    def read(self, servo_id: int, register: Register, *, tolerate: int = 0) -> int:
        """Read one register.

        Args:
            servo_id: 0..253.
            register: a ``ControlTable`` entry.
            tolerate: error bits that do not raise (e.g. alarms, to read a temperature).

        Returns:
            The register's value (unsigned, as on the wire).
        """
        _check_id(servo_id, broadcast=False)

        def call():
            data, comm, error = self._ph.readTxRx(self._port, servo_id, register.address, register.size)
            value = register.from_bytes(bytes(data)) if len(data) == register.size else None
            if comm == _sdk().COMM_SUCCESS and value is None and not error:
                return None, _sdk().COMM_RX_CORRUPT, 0
            return value, comm, error

        def late(status):
            data, error = bytes(status[5:-1]), status[4]
            if len(data) != register.size:
                return (None, error) if error else None  # no data and no error: corrupt
            return register.from_bytes(data), error

        return self._transact(call, servo_id, register, "reading", tolerate, late=late)

    def read_span(self, servo_id: int, registers: Sequence[Register], *, tolerate: int = 0) -> list[int]:
        """Read several registers of one servo in one READ, from the first register's address
        to the end of the last (registers in address order; gaps between them are read and
        dropped). Returns one value per register (unsigned, as on the wire)."""
        _check_id(servo_id, broadcast=False)
        regs = tuple(registers)
        first = regs[0].address
        length = regs[-1].address + regs[-1].size - first
        if any(b.address < a.address + a.size for a, b in itertools.pairwise(regs)) or length > 60:
            raise InputError(
                f"read_span takes registers in address order within 60 bytes; got {[r.name for r in regs]}."
            )

        def parse(data):
            return [r.from_bytes(bytes(data[r.address - first : r.address - first + r.size])) for r in regs]

        def call():
            data, comm, error = self._ph.readTxRx(self._port, servo_id, first, length)
            if comm == _sdk().COMM_SUCCESS and len(data) != length:
                return (None, comm, error) if error else (None, _sdk().COMM_RX_CORRUPT, 0)
            return (parse(data) if comm == _sdk().COMM_SUCCESS else None), comm, error

        def late(status):
            data, error = bytes(status[5:-1]), status[4]
            if len(data) != length:
                return (None, error) if error else None
            return parse(data), error

        return self._transact(call, servo_id, regs[0], "reading", tolerate, late=late)

    def read_each(self, servo_ids: Sequence[int], register: Register) -> list[int]:
        """Read one register of several servos, one READ each (the AX-12A has no SYNC_READ)."""
        return [self.read(i, register) for i in servo_ids]

    def write(self, servo_id: int, register: Register, value: int) -> None:
        """Write one register; the value is checked against the register's range first."""
        self._write(Instruction.WRITE, servo_id, register, value)

    def reg_write(self, servo_id: int, register: Register, value: int) -> None:
        """Register a write that the next ``action`` carries out."""
        self._write(Instruction.REG_WRITE, servo_id, register, value)

    def action(self, servo_id: int = BROADCAST_ID) -> None:
        """Carry out registered writes (default: every servo at once, no reply)."""
        self._raw(_check_id(servo_id), Instruction.ACTION, [], None, "ACTION to")

    def factory_reset(self, servo_id: int) -> None:
        """RESET one servo to factory settings: ID 1, 1 Mbps, angle limits 0..1023."""
        _check_id(servo_id, broadcast=False)
        self._raw(servo_id, Instruction.RESET, [], None, "resetting")

    def sync_write(
        self, registers: Register | Sequence[Register], values: Mapping[int, int | Sequence[int]]
    ) -> None:
        """Write one or several adjacent registers of many servos in one SYNC_WRITE packet.

        Args:
            registers: a register, or adjacent registers in address order.
            values: {servo ID: value} or {servo ID: (one value per register)}.

        Raises:
            InputError: before any byte is sent, if a value is out of its register's range.
        """
        regs = (registers,) if isinstance(registers, Register) else tuple(registers)
        for a, b in itertools.pairwise(regs):
            if b.address != a.address + a.size:
                raise InputError(
                    f"{a.name} and {b.name} are not adjacent; one SYNC_WRITE writes one block of addresses."
                )
        blocks = {}
        for servo_id, value in values.items():
            servo_id = _check_id(servo_id, broadcast=False)
            row = tuple(value) if isinstance(value, Sequence) else (value,)
            if len(row) != len(regs):
                raise InputError(f"servo {servo_id}: {len(row)} values for {len(regs)} registers.")
            blocks[servo_id] = b"".join(r.to_bytes(v) for r, v in zip(regs, row))
        if not blocks:
            return
        size = sum(r.size for r in regs)
        group = _sdk().GroupSyncWrite(self._port, self._ph, regs[0].address, size)
        for servo_id, data in blocks.items():
            group.addParam(servo_id, list(data))
        self._transact(lambda: (None, group.txPacket(), 0), BROADCAST_ID, regs[0], "SYNC_WRITE of")

    # -- internals -------------------------------------------------------------------------
    def _write(self, instruction, servo_id, register, value) -> None:
        _check_id(servo_id)
        if not register.writable:
            raise InputError(f"{register.name} (address {register.address}) is read-only.")
        data = list(register.to_bytes(value))
        self._raw(
            servo_id,
            instruction,
            [register.address, *data],
            register,
            "writing" if instruction == Instruction.WRITE else "REG_WRITE of",
        )

    def _raw(self, servo_id, instruction, params, register, action) -> None:
        packet = [0, 0, servo_id, len(params) + 2, int(instruction), *params, 0]
        if servo_id == BROADCAST_ID or self.status_return_level < 2:

            def send():
                comm = self._ph.txPacket(self._port, list(packet))
                return None, comm, 0

            self._transact(send, servo_id, register, action)
            return

        def call():
            _, comm, error = self._ph.txRxPacket(self._port, list(packet))
            return None, comm, error

        self._transact(call, servo_id, register, action, late=lambda status: (None, status[4]))

    def _transact(self, call, servo_id, register, action, tolerate: int = 0, late=None, owes: bool = True):
        """Run ``call`` (returning ``value, comm result, error byte``) with the retries.

        ``late(status packet) -> (value, error byte)`` reads a status packet that arrived just
        after the SDK stopped waiting (the host, or the virtual machine it runs in, stalled):
        it is taken instead of sending the instruction again. ``owes``: whether a reply that
        never came is owed (to be drained before the next request and at ``close``); a PING's is
        not: it carries no data to mistake, and a scan's missing IDs would each cost a drain.
        """
        if not self.is_open:
            raise PortError(f"{self.port_name} is closed; open the Bus again.")
        for _ in range(self.retries):  # replies owed from an earlier timeout go first
            if self._resync(servo_id):
                break
        else:  # its marker never came back: a reply now could be an old one
            raise NoReplyError(servo_id, register, action, self.retries)
        tally = Tally()
        try:
            return attempt(self, call, servo_id, register, action, tolerate, late, tally)
        finally:
            if owes and tally.owed and servo_id != BROADCAST_ID:
                self._owed[servo_id] = self._owed.get(servo_id, 0) + tally.owed
                if tally.answered:  # the servo is there: drain now, while it answers
                    self._resync(servo_id)

    def _resync(self, servo_id: int) -> bool:
        """If ``servo_id`` may still owe replies (it timed out before), drain them with the
        marker READ (``resync``); on success it owes nothing. Replies are owed only for reads
        at status return level 1 or more (a PING's reply carries no data to mistake). Returns
        whether the line is in step with the servo (nothing owed)."""
        if not self._owed.get(servo_id) or self.status_return_level < 1:
            self._owed.pop(servo_id, None)
            return True
        with self._lock:
            self._port.is_using = False
            try:
                in_step, dropped = resync(self._port, self._ph, servo_id)
            except (OSError, TermiosError):
                return True  # the transaction that follows reports the lost adapter
            finally:
                self._port.is_using = False
        self.dropped += dropped
        if in_step:
            del self._owed[servo_id]
        return in_step


def _check_id(servo_id: int, broadcast: bool = True) -> int:
    top = BROADCAST_ID if broadcast else 253
    if isinstance(servo_id, bool) or int(servo_id) != servo_id or not 0 <= servo_id <= top:
        raise InputError(
            f"servo ID {servo_id!r} is outside 0..{top}" + (" (254 = broadcast)." if broadcast else ".")
        )
    return int(servo_id)
