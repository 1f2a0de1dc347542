"""One emulated AX-12A: its whole control table and how it answers each instruction.

Pure register logic, no I/O and no physics: ``execute`` takes a parsed instruction packet and
returns the status packet's bytes (or None when the servo stays silent). The emulator's physics
writes the present-value registers and reads the goals through ``get`` / ``put``.

Behaviour, after the ROBOTIS e-manual:

- Status return level 0 answers PING only, 1 answers PING and READ, 2 answers everything;
  broadcast (ID 254) never gets a status packet. The write that changes the level is answered
  at the old one (the old AX-12 manual's example: the packet is judged as it arrives).
- A write is all or nothing. It fails with the range error (0x08) if it touches a reserved or
  read-only address, carries a value outside a register's range, or touches the EEPROM (or
  ``lock`` itself) while ``lock`` is set; with the angle-limit error (0x02) if it sets a goal outside
  the CW..CCW
  angle limits (joint mode). A bad checksum gets the checksum error (0x10), an unknown
  instruction or ACTION without REG_WRITE the instruction error (0x40). In wheel mode (CW = CCW
  angle limit = 0) the moving speed takes 0-2047 (bit 10: CW), the goal is stored and ignored.
- Alarm conditions (overload, overheating, input voltage) stay in every status packet while
  they hold. One in the ``shutdown`` mask zeroes the torque limit, as a real AX-12A does; it
  stays zero until the torque limit is written again. One in the ``alarm LED`` mask blinks the
  LED (``alarm_led``).
- The EEPROM (addresses 0-23) can be saved and restored (``eeprom`` / ``load_eeprom``): a
  restart of the emulator is a power cycle that keeps it, as the real servo does.
- RESET restores the factory table, ID 1 and 1 Mbps included, after replying with the old ID.
"""

from __future__ import annotations

from ..driver.control_table import REGISTERS, RESERVED, TABLE_SIZE, ErrorBit, Memory, Register
from ..driver.control_table import ControlTable as CT
from ..driver.protocol import BROADCAST_ID, Instruction, Packet, status_packet

__all__ = ["EmulatedServo"]

_ALARMS = ErrorBit.INPUT_VOLTAGE | ErrorBit.OVERHEATING | ErrorBit.OVERLOAD
EEPROM_SIZE = CT.TORQUE_ENABLE.address  # [bytes] the EEPROM area ends where the RAM begins
_WHEEL_SPEED_MAX = 2047  # moving speed in wheel mode: 0-1023 CCW, 1024-2047 CW


class EmulatedServo:
    """The control table and instruction logic of one AX-12A.

    Args:
        servo_id: the ID to start with (the factory default is 1).
        firmware: the firmware version register's value.
    """

    def __init__(self, servo_id: int = 1, firmware: int = 24) -> None:
        self.firmware = firmware
        self.memory = bytearray(TABLE_SIZE)
        self.alarm = ErrorBit(0)
        self._pending: tuple[int, bytes] | None = None
        self.eeprom_changed = False  # set by a write to the EEPROM, cleared by whoever saves it
        self.factory_reset()
        self.put(CT.ID, servo_id)

    # -- registers -------------------------------------------------------------------------
    def get(self, reg: Register) -> int:
        """A register's value."""
        return int.from_bytes(self.memory[reg.address : reg.address + reg.size], "little")

    def put(self, reg: Register, value: int) -> None:
        """Set a register without the write rules (the servo's own updates)."""
        value = max(0, min(int(value), (1 << (8 * reg.size)) - 1))
        self.memory[reg.address : reg.address + reg.size] = value.to_bytes(reg.size, "little")

    @property
    def id(self) -> int:
        return self.get(CT.ID)

    @property
    def return_delay(self) -> float:
        """Delay before the status packet [s]: 2 us a unit."""
        return 2e-6 * self.get(CT.RETURN_DELAY_TIME)

    def factory_reset(self) -> None:
        """Every register to its factory default; goal = present position, torque limit = max."""
        present = self.get(CT.PRESENT_POSITION)
        for reg in REGISTERS:
            if reg.default is not None:
                self.put(reg, reg.default)
        self.put(CT.FIRMWARE_VERSION, self.firmware)
        self.put(CT.GOAL_POSITION, present)
        self.put(CT.TORQUE_LIMIT, self.get(CT.MAX_TORQUE))
        self._pending = None
        self.alarm = ErrorBit(0)
        self.eeprom_changed = True

    def eeprom(self) -> bytes:
        """The EEPROM area's bytes (addresses 0-23)."""
        return bytes(self.memory[:EEPROM_SIZE])

    def load_eeprom(self, data: bytes) -> None:
        """Power up with a saved EEPROM: its bytes, the model number and firmware kept, and the
        torque limit copied from max torque as at power-on."""
        data = bytes(data)[:EEPROM_SIZE]
        keep = self.memory[: CT.ID.address]
        self.memory[: len(data)] = data
        self.memory[: CT.ID.address] = keep
        self.put(CT.TORQUE_LIMIT, self.get(CT.MAX_TORQUE))
        self.eeprom_changed = False

    @property
    def alarm_led(self) -> bool:
        """Whether the LED blinks for an alarm (an alarm bit in the alarm-LED mask)."""
        return bool(self.alarm & self.get(CT.ALARM_LED))

    # -- alarms ----------------------------------------------------------------------------
    def raise_alarm(self, bits: ErrorBit) -> None:
        """Set alarm bits; those in the shutdown mask zero the torque limit."""
        self.alarm |= bits & _ALARMS
        if bits & self.get(CT.SHUTDOWN):
            self.put(CT.TORQUE_LIMIT, 0)

    def clear_alarm(self, bits: ErrorBit) -> None:
        """Clear alarm bits whose condition has passed (the torque limit stays as it is)."""
        self.alarm &= ~bits

    # -- instructions ----------------------------------------------------------------------
    def execute(self, packet: Packet) -> bytes | None:
        """Carry out an instruction packet addressed to this servo (or broadcast).

        Returns:
            The status packet's bytes, or None when no status is due.
        """
        reply_id = self.id
        answers = self._answers(packet.code)  # at the level before this packet's own write
        params = b""
        if not packet.checksum_ok:
            error = ErrorBit.CHECKSUM
        elif packet.code == Instruction.PING:
            error = ErrorBit(0)
        elif packet.code == Instruction.READ:
            error, params = self._read(packet.params)
        elif packet.code == Instruction.WRITE:
            error = self._write(packet.params, apply=True)
        elif packet.code == Instruction.REG_WRITE:
            error = self._write(packet.params, apply=False)
        elif packet.code == Instruction.ACTION:
            error = self.action()
        elif packet.code == Instruction.RESET:
            error = ErrorBit(0)
            self.factory_reset()
        else:
            error = ErrorBit.INSTRUCTION
        if packet.id == BROADCAST_ID or not answers:
            return None
        return status_packet(reply_id, int(error | self.alarm), params)

    def sync_write(self, address: int, data: bytes) -> None:
        """This servo's block of a SYNC_WRITE (no status, as with any broadcast)."""
        self._write(bytes([address]) + data, apply=True)

    def action(self) -> ErrorBit:
        """Apply the registered REG_WRITE; instruction error if none is registered."""
        if self._pending is None:
            return ErrorBit.INSTRUCTION
        address, data = self._pending
        self._pending = None
        self.put(CT.REGISTERED, 0)
        self._store(address, data)
        return ErrorBit(0)

    def _answers(self, code: int) -> bool:
        level = self.get(CT.STATUS_RETURN_LEVEL)
        return code == Instruction.PING or level >= 2 or (level == 1 and code == Instruction.READ)

    def _read(self, params: bytes) -> tuple[ErrorBit, bytes]:
        if len(params) != 2:
            return ErrorBit.INSTRUCTION, b""
        address, length = params
        if length == 0 or address + length > TABLE_SIZE:
            return ErrorBit.RANGE, b""
        return ErrorBit(0), bytes(self.memory[address : address + length])

    def _write(self, params: bytes, apply: bool) -> ErrorBit:
        if len(params) < 2:
            return ErrorBit.INSTRUCTION
        address, data = params[0], bytes(params[1:])
        error = self._check(address, data)
        if error:
            return error
        if apply:
            self._store(address, data)
        else:
            self._pending = (address, data)
            self.put(CT.REGISTERED, 1)
        return ErrorBit(0)

    def _check(self, address: int, data: bytes) -> ErrorBit:
        span = range(address, address + len(data))
        if span.stop > TABLE_SIZE or RESERVED.intersection(span):
            return ErrorBit.RANGE
        after = bytearray(self.memory)
        after[span.start : span.stop] = data
        touched = [r for r in REGISTERS if set(r.addresses) & set(span)]
        wheel = _value(after, CT.CW_ANGLE_LIMIT) == 0 == _value(after, CT.CCW_ANGLE_LIMIT)
        for reg in touched:
            high = _WHEEL_SPEED_MAX if wheel and reg is CT.MOVING_SPEED else reg.high
            if not reg.writable or not reg.low <= _value(after, reg) <= high:
                return ErrorBit.RANGE
            if self.get(CT.LOCK) and (reg.memory is Memory.EEPROM or reg is CT.LOCK):
                return ErrorBit.RANGE  # locked until power-off
        if CT.GOAL_POSITION in touched:
            cw, ccw = _value(after, CT.CW_ANGLE_LIMIT), _value(after, CT.CCW_ANGLE_LIMIT)
            if (cw or ccw) and not cw <= _value(after, CT.GOAL_POSITION) <= ccw:
                return ErrorBit.ANGLE_LIMIT
        return ErrorBit(0)

    def _store(self, address: int, data: bytes) -> None:
        self.memory[address : address + len(data)] = data
        self.eeprom_changed |= address < EEPROM_SIZE
        if address <= CT.TORQUE_LIMIT.address < address + len(data) and self.get(CT.TORQUE_LIMIT):
            self.clear_alarm(ErrorBit.OVERLOAD)  # a new torque limit ends an overload shutdown


def _value(memory: bytes | bytearray, reg: Register) -> int:
    return int.from_bytes(memory[reg.address : reg.address + reg.size], "little")
