"""An in-memory serial port with emulated servos behind it: the byte-speaking mock for tests.

``LoopbackHandler`` is a ``dynamixel_sdk.PortHandler`` whose writes go to ``EmulatedServo``
objects in the same process and whose reads return their status packets, so ``Bus`` and the
real dynamixel-sdk packet handler run unchanged with no process, terminal or physics. It keeps
every instruction packet (``sent``), can be told to fail (``fail_next_write``), and can hold
the next replies back until someone asks how many bytes are waiting (``late_next``), as a
reply does that lands just after the SDK stopped waiting.

    servos = [EmulatedServo(i) for i in (1, 2)]
    bus = Bus("loopback", handler=LoopbackHandler(servos))
"""

from __future__ import annotations

from dynamixel_sdk import PortHandler

from meiosis_lab.hardware.driver.protocol import BROADCAST_ID, Instruction, PacketReader, sync_write_blocks

__all__ = ["LoopbackHandler"]


class LoopbackHandler(PortHandler):
    """A ``PortHandler`` wired to emulated servos.

    Args:
        servos: ``EmulatedServo`` objects on the bus.
        rewrite: optional ``f(reply bytes) -> bytes`` applied to every status packet.
    """

    def __init__(self, servos, rewrite=None) -> None:
        super().__init__("loopback")
        self.servos = list(servos)
        self.rewrite = rewrite
        self.rx = bytearray()
        self.sent: list[bytes] = []
        self.fail_next_write: Exception | None = None
        self.late_next = 0
        self._held = bytearray()
        self._reader = PacketReader()

    def setupPort(self, cflag_baud) -> bool:
        self.is_open = True
        self.tx_time_per_byte = (1000.0 / self.baudrate) * 10.0
        return True

    def closePort(self) -> None:
        self.is_open = False

    def clearPort(self) -> None:
        self.rx.clear()

    def getBytesAvailable(self) -> int:
        self.rx += self._held
        self._held.clear()
        return len(self.rx)

    def readPort(self, length: int) -> bytes:
        out = bytes(self.rx[:length])
        del self.rx[:length]
        return out

    def writePort(self, packet) -> int:
        if self.fail_next_write is not None:
            exc, self.fail_next_write = self.fail_next_write, None
            raise exc
        data = bytes(packet)
        for p in self._reader.feed(data):
            self.sent.append(p.raw)
            if p.id == BROADCAST_ID and p.code == Instruction.SYNC_WRITE and p.checksum_ok:
                start, blocks = sync_write_blocks(p.params)
                for servo in self.servos:
                    if servo.id in blocks:
                        servo.sync_write(start, blocks[servo.id])
                continue
            for servo in self.servos:
                if p.id in (servo.id, BROADCAST_ID):
                    reply = servo.execute(p)
                    if reply is not None:
                        reply = self.rewrite(reply) if self.rewrite else reply
                        if self.late_next > 0:
                            self.late_next -= 1
                            self._held += reply
                        else:
                            self.rx += reply
        return len(data)
