"""Dynamixel Protocol 1.0 at the byte level: packets, checksum, and a streaming parser.

Instruction packet ``FF FF ID LEN INST P1..Pn CHK`` and status packet ``FF FF ID LEN ERR P1..Pn
CHK``, with ``LEN = n + 2`` and ``CHK = ~(ID + LEN + INST/ERR + sum(P)) & 0xFF``. The emulator
parses with this module; the ``Bus`` leaves the bytes to dynamixel-sdk, and the tests check
both against each other.
"""

from __future__ import annotations

import dataclasses
import enum

from ...errors import InputError

__all__ = [
    "Instruction",
    "BROADCAST_ID",
    "HEADER",
    "checksum",
    "instruction_packet",
    "status_packet",
    "Packet",
    "PacketReader",
    "parse_one",
    "sync_write_blocks",
    "wire_bytes",
]

BROADCAST_ID = 0xFE
HEADER = b"\xff\xff"
_MAX_LENGTH = 250  # LEN byte limit dynamixel-sdk uses for both directions


class Instruction(enum.IntEnum):
    """Protocol 1.0 instructions the AX-12A understands (it has no BULK_READ / SYNC_READ)."""

    PING = 0x01
    READ = 0x02
    WRITE = 0x03
    REG_WRITE = 0x04
    ACTION = 0x05
    RESET = 0x06
    SYNC_WRITE = 0x83


def checksum(body: bytes) -> int:
    """``~(sum of ID, LEN, INST/ERR and the parameters) & 0xFF``; ``body`` excludes the header."""
    return ~sum(body) & 0xFF


def _packet(servo_id: int, code: int, params: bytes) -> bytes:
    if not 0 <= servo_id <= 0xFE:
        raise InputError(f"servo ID {servo_id} is outside 0..254 (254 = broadcast).")
    if len(params) + 2 > _MAX_LENGTH:
        raise InputError(f"{len(params)} parameters do not fit one packet (at most {_MAX_LENGTH - 2}).")
    body = bytes([servo_id, len(params) + 2, code]) + bytes(params)
    return HEADER + body + bytes([checksum(body)])


def instruction_packet(servo_id: int, instruction: int, params: bytes = b"") -> bytes:
    """The bytes of an instruction packet."""
    return _packet(servo_id, int(instruction), params)


def status_packet(servo_id: int, error: int, params: bytes = b"") -> bytes:
    """The bytes of a status packet (a servo's reply)."""
    return _packet(servo_id, int(error) & 0x7F, params)


def wire_bytes(n_params: int) -> int:
    """Bytes on the wire of a packet with ``n_params`` parameters: header, ID, LEN, code, CHK."""
    return 6 + n_params


@dataclasses.dataclass(frozen=True)
class Packet:
    """A parsed packet.

    Attributes:
        id: servo ID (254 broadcast).
        code: instruction (instruction packets) or error byte (status packets).
        params: the parameter bytes.
        checksum_ok: whether the checksum byte matched.
        raw: every byte of the packet, header included.
    """

    id: int
    code: int
    params: bytes
    checksum_ok: bool
    raw: bytes


class PacketReader:
    """Cut a byte stream into packets, skipping noise before a header.

    ``feed`` keeps an incomplete packet for the next call; a LEN below 2 or above the limit is
    noise and is skipped one byte at a time, as a servo resynchronises on the next ``FF FF``.
    """

    def __init__(self) -> None:
        self._buffer = bytearray()

    @property
    def pending(self) -> int:
        """Bytes held for an incomplete packet."""
        return len(self._buffer)

    def reset(self) -> None:
        """Drop a partial packet (the servo's receive timeout)."""
        self._buffer.clear()

    def feed(self, data: bytes) -> list[Packet]:
        """Add ``data`` and return every complete packet it finishes."""
        self._buffer += data
        packets: list[Packet] = []
        while True:
            start = self._buffer.find(HEADER)
            if start < 0:
                # keep a lone trailing 0xFF: it may be the first header byte
                del self._buffer[: -1 if self._buffer.endswith(b"\xff") else len(self._buffer)]
                return packets
            del self._buffer[:start]
            if len(self._buffer) < 4:
                return packets
            if self._buffer[2] == 0xFF or not 2 <= self._buffer[3] <= _MAX_LENGTH:
                del self._buffer[0]  # FF FF FF ...: the header starts one byte later
                continue
            total = self._buffer[3] + 4
            if len(self._buffer) < total:
                return packets
            raw = bytes(self._buffer[:total])
            del self._buffer[:total]
            packets.append(
                Packet(
                    id=raw[2],
                    code=raw[4],
                    params=raw[5:-1],
                    checksum_ok=checksum(raw[2:-1]) == raw[-1],
                    raw=raw,
                )
            )


def parse_one(raw: bytes) -> Packet:
    """Parse exactly one packet.

    Raises:
        InputError: ``raw`` is not one whole packet.
    """
    reader = PacketReader()
    packets = reader.feed(bytes(raw))
    if len(packets) != 1 or reader.pending:
        raise InputError(f"expected one whole packet, got {bytes(raw).hex(' ')}.")
    return packets[0]


def sync_write_blocks(params: bytes) -> tuple[int, dict[int, bytes]]:
    """Split SYNC_WRITE parameters into the start address and each servo's data.

    Args:
        params: ``start, length, id1, d1.., id2, d2.., ...``.

    Returns:
        (start address, {servo ID: data bytes}).

    Raises:
        InputError: the parameters are not whole blocks.
    """
    if len(params) < 2 or params[1] == 0 or (len(params) - 2) % (params[1] + 1):
        raise InputError(
            f"SYNC_WRITE parameters {bytes(params).hex(' ')} are not "
            f"'start, length' followed by whole (ID, data) blocks."
        )
    start, length = params[0], params[1]
    step = length + 1
    blocks = {params[i]: bytes(params[i + 1 : i + step]) for i in range(2, len(params), step)}
    return start, blocks
