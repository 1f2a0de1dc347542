"""The serial port under the ``Bus``: a ``PortHandler`` that does not spin and opens at every
speed an AX-12A can run at, what to do with replies that come late, and the hints a failed open
gets.

Bus speeds: the AX-12A's baud-rate register gives 2 000 000 / (value + 1) bit/s, and most of
those speeds (250 000, 400 000, 117 647 ...) are no standard POSIX rate. dynamixel-sdk refuses
them; this handler passes them to pyserial, which sets them on Linux with termios2 (``TCSETS2``
with ``BOTHER``), then reads back the speed the adapter really took (``line_speed``): one more
than 3 % away from the asked speed (the UART tolerance the AX-12A e-manual gives) is an error
that names both.
"""

from __future__ import annotations

try:  # POSIX locks a port with flock; Windows opens a COM port exclusively by itself
    import fcntl
except ImportError:  # pragma: no cover - Windows
    fcntl = None  # type: ignore[assignment]
import select

try:  # a POSIX serial port fails with TermiosError; Windows has no termios (the driver's one name for it)
    from termios import error as TermiosError
except ImportError:  # pragma: no cover - Windows
    TermiosError = OSError  # type: ignore[misc,assignment]
import time

from ...errors import InputError
from .control_table import baud_register_for

__all__ = [
    "quiet_port_handler",
    "line_speed",
    "SPEED_TOLERANCE",
    "late_status",
    "flush",
    "stray_bytes",
    "open_hint",
]

_READ_WAIT = 0.0005  # [s] longest wait for bytes inside one poll of the SDK's receive loop
SPEED_TOLERANCE = 0.03  # the largest baud-rate error a UART (and the AX-12A) still reads, 3 %
_TCGETS2 = 0x802C542A  # Linux ioctl: struct termios2 (44 bytes; x86, x86_64, arm, arm64, riscv)
_OSPEED = 10  # c_ospeed [bit/s]: 32-bit word 10 of termios2 (c_ispeed is word 9)


def line_speed(fd: int) -> int | None:
    """The speed [bit/s] a terminal is set to (its output speed), or None if it cannot be read.

    Linux: termios2's ``c_ospeed`` (``TCGETS2``), which holds the speed in bit/s whether it was
    set with a ``B`` constant or with ``BOTHER``; a pseudo-terminal keeps it on both of its
    ends. Elsewhere, and where ``TCGETS2`` is refused: ``tcgetattr``'s output speed, translated
    from its ``B`` constant where it is one (macOS stores the number itself).
    """
    import sys
    import termios

    exact = _termios2_speed(fd)
    if exact is not None:
        return exact
    try:
        speed = termios.tcgetattr(fd)[5]
    except (OSError, ValueError, TermiosError):
        return None
    constants = {getattr(termios, n): int(n[1:]) for n in dir(termios) if n[:1] == "B" and n[1:].isdigit()}
    if speed in constants:
        return constants[speed]
    return int(speed) if speed > 50 and not sys.platform.startswith("linux") else None


def _termios2_speed(fd: int) -> int | None:
    """termios2's ``c_ospeed`` [bit/s] (Linux), or None: another system, or not a terminal.
    The one reading to check a speed set with ``BOTHER`` by: elsewhere ``tcgetattr`` may show
    a placeholder (pyserial leaves B38400 there on macOS and sets the speed with an ioctl)."""
    import array
    import sys

    if not sys.platform.startswith("linux") or fcntl is None:
        return None
    words = array.array("I", [0] * 16)  # 64 bytes: room beyond the 44 of termios2
    try:
        fcntl.ioctl(fd, _TCGETS2, words)
    except (OSError, ValueError):  # not a terminal, or a closed or negative descriptor
        return None
    return int(words[_OSPEED]) if words[_OSPEED] > 0 else None


def _ax12_speed(bps) -> bool:
    """Whether an AX-12A can run at ``bps`` [bit/s] (its baud-rate register gives a speed
    within 3 % of it)."""
    if isinstance(bps, bool) or not isinstance(bps, int) or bps <= 0:
        return False
    try:
        baud_register_for(bps, SPEED_TOLERANCE)
    except InputError:
        return False
    return True


def quiet_port_handler(port: str, exclusive: bool = False):
    """A ``PortHandler`` whose reads wait on the descriptor instead of spinning.

    dynamixel-sdk's receive loop polls ``readPort`` without pause, keeping a core busy while
    it waits for a reply, and on a small machine that core is the one the servo emulator (or
    the USB driver's thread) needs. This handler waits up to ``_READ_WAIT`` for bytes when none
    are there, so the loop still sees every byte the moment it lands.
    """
    from dynamixel_sdk import PortHandler

    class QuietPortHandler(PortHandler):
        def getCFlagBaud(self, baudrate):
            """Every speed an AX-12A can run at, the SDK's standard ones and the rest
            (pyserial sets those with termios2); -1 for one no servo could use."""
            return baudrate if _ax12_speed(baudrate) else -1

        def setupPort(self, cflag_baud):
            """The SDK's ``setupPort``, with a lock on the port: ``exclusive`` (``RealArm``)
            takes it alone, so a second program gets a clear error instead of half of the
            replies; a shared one (``scan``, bring-up) coexists with other shared ones."""
            import serial

            if self.is_open:  # type: ignore[has-type]  # the SDK's attribute, set in its __init__
                self.closePort()
            try:
                self.ser = serial.Serial(
                    port=self.port_name, baudrate=self.baudrate, bytesize=serial.EIGHTBITS, timeout=0
                )
            except ValueError as exc:  # pyserial: the driver refused the speed (or BOTHER)
                raise serial.SerialException(_speed_refused(self.baudrate, exc)) from exc
            took = _termios2_speed(self.ser.fileno())  # None: nothing to check it by
            if took is not None and abs(took - self.baudrate) > SPEED_TOLERANCE * self.baudrate:
                self.ser.close()
                raise serial.SerialException(_speed_refused(self.baudrate, f"it runs at {took} bit/s"))
            try:  # exclusive: no one else; shared: any number of shared ones, no exclusive
                if fcntl is not None:
                    fcntl.flock(
                        self.ser.fileno(), (fcntl.LOCK_EX if exclusive else fcntl.LOCK_SH) | fcntl.LOCK_NB
                    )
            except OSError as exc:
                self.ser.close()
                raise serial.SerialException(
                    f"Could not exclusively lock port {self.port_name}: {exc}"
                ) from exc
            self.is_open = True
            self.ser.reset_input_buffer()
            self.tx_time_per_byte = (1000.0 / self.baudrate) * 10.0
            return True

        def readPort(self, length):
            if self.ser.in_waiting == 0:
                select.select([self.ser.fileno()], [], [], _READ_WAIT)
            return self.ser.read(length)

    return QuietPortHandler(port)


def late_status(port, ph, servo_id: int, pause: float):
    """A whole status packet from ``servo_id`` that landed after the SDK's timeout, or None.

    On a stalled host (or virtual machine) the reader can wake past its deadline before the
    servo's answer is read; taking that answer beats sending the instruction again.

    Args:
        port: the ``PortHandler``.
        ph: the ``Protocol1PacketHandler``.
        servo_id: who should have answered.
        pause: how long to give a reply on its way [s].
    """
    time.sleep(pause)
    try:
        if not port.getBytesAvailable():
            return None
        port.setPacketTimeoutMillis(5.0)  # [ms] the packet is there or it is not
        status, comm = ph.rxPacket(port)
    except OSError:
        return None
    finally:
        port.is_using = False
    from dynamixel_sdk import COMM_SUCCESS

    return status if comm == COMM_SUCCESS and status[2] == servo_id else None


def flush(port, pause: float) -> None:
    """Wait ``pause`` [s] for a late reply to land, then drop whatever is in the input."""
    time.sleep(pause)
    try:
        port.clearPort()
    except OSError:
        pass


def stray_bytes(port, wait: float) -> int:
    """Wait ``wait`` [s], then count and drop the bytes in the input (0 if the port failed:
    the next transaction reports it)."""
    time.sleep(wait)
    try:
        count = port.getBytesAvailable()
        port.clearPort()
    except (OSError, TermiosError):
        return 0
    return count


def _speed_refused(bps: int, why) -> str:
    return (
        f"the adapter cannot run at {bps} bit/s ({why}); this speed needs a serial driver "
        f"that takes any speed (termios2 on Linux; FTDI adapters such as the U2D2 do). Use "
        f"a standard speed the servos can run at, 1000000 or 500000 (baud-rate register 1 or 3)"
    )


def open_hint(port: str, exc: Exception) -> str:
    """What to do about a port that would not open, for the ``PortError`` message."""
    text = str(exc)
    if "the adapter cannot run at" in text:
        return f"cannot open {port} at the speed asked: {text}."
    if "ermission" in text:
        return (
            f"cannot open {port}: permission denied. Add yourself to the serial group "
            f"(`sudo usermod -aG dialout $USER`, then log out and in)."
        )
    if "exclusively lock" in text or "Resource temporarily unavailable" in text:
        return (
            f"cannot open {port}: another program has it open (a notebook kernel, `hw "
            f"scan`, a second RealArm). Close that one (arm.close()) and try again."
        )
    if "No such file" in text or "could not open" in text:
        return (
            f"cannot open {port}: no such device. Is the adapter plugged in? The port is named "
            f"/dev/ttyUSB0 on Linux, COM3 (or another COM number) on Windows and "
            f"/dev/tty.usbserial-* on macOS; list them: `python -m serial.tools.list_ports`."
        )
    return f"cannot open {port}: {exc}"
