"""Faults the emulated bus injects into its replies, configured at start and changed at run time.

Counted faults (``drop_next``, ``corrupt_next``, ``late_next``: {servo ID: replies}) are
deterministic, for tests; rates (``drop_rate``, ``corrupt_rate``) draw from a generator seeded
with ``seed``. A corrupted reply has its checksum byte flipped, so the driver sees a whole packet
that fails its checksum. A late reply is held ``late`` seconds, past the driver's timeout; a
``delay`` slows every reply but stays inside it. ``missing`` servos (by starting ID) are off
the bus.

``collide`` is what the bus carries when two servos with one ID answer together: their bits
fight on the one wire, slightly out of step, and the driver reads a garbled packet.
"""

from __future__ import annotations

import dataclasses
import random

from ...checks import as_instance, as_integer, as_items, as_number, check_known
from ...errors import InputError

__all__ = ["Faults", "collide"]

_LONGEST_WAIT = 10.0  # [s] the longest ``delay`` or ``late`` (a reply later than this is lost)
_COUNTS = ("drop_next", "corrupt_next", "late_next")
_RATES = ("drop_rate", "corrupt_rate")


def _servo_id(name: str, value) -> int:
    if isinstance(value, str) and value.isascii() and value.isdigit():
        value = int(value)  # a JSON object's key: the ID as text
    return as_integer(name, value, "a servo ID", 0, 253)


def _counts(name: str, mapping) -> dict[int, int]:
    """{servo ID: count} from a dict whose keys may be the IDs as texts (JSON's)."""
    mapping = as_instance(name, mapping, dict, "a dict {servo ID: count of replies}")
    return {
        _servo_id(f"{name} key {k!r}", k): as_integer(f"{name}[{k!r}]", v, "a count of replies", 0, 10**6)
        for k, v in mapping.items()
    }


@dataclasses.dataclass
class Faults:
    """What the emulator does to its replies.

    Attributes:
        drop_rate: probability that a reply is not sent.
        corrupt_rate: probability that a reply's checksum is flipped.
        delay: extra wait before every reply [s].
        late: how long a ``late_next`` reply is held [s].
        drop_next: {servo ID: count} of the next replies to drop.
        corrupt_next: {servo ID: count} of the next replies to corrupt.
        late_next: {servo ID: count} of the next replies to hold ``late`` seconds.
        missing: servos not on the bus (they neither answer nor obey), by the ID they started
            with, so a servo keeps its place whatever ID it is given.
        seed: seed of the generator behind the rates.
    """

    drop_rate: float = 0.0
    corrupt_rate: float = 0.0
    delay: float = 0.0
    late: float = 0.05
    drop_next: dict = dataclasses.field(default_factory=dict)
    corrupt_next: dict = dataclasses.field(default_factory=dict)
    late_next: dict = dataclasses.field(default_factory=dict)
    missing: list = dataclasses.field(default_factory=list)
    seed: int = 0

    def __post_init__(self):
        self._rng = random.Random(self.seed)
        self.update()

    def update(self, **fields) -> None:
        """Change fields (the run-time injection); unknown names raise ``InputError``."""
        known = {f.name for f in dataclasses.fields(self)}
        check_known("fault(s)", sorted(fields), sorted(known))
        new = {f: fields.get(f, getattr(self, f)) for f in known}  # checked before any is set
        for name in _COUNTS:
            new[name] = _counts(name, new[name])
        new["missing"] = sorted(
            _servo_id(f"missing[{k}]", i)
            for k, i in enumerate(as_items("missing", new["missing"], 254, "a list of servo IDs"))
        )
        for name in _RATES:
            new[name] = as_number(name, new[name], "a probability", 0.0, 1.0)
        for name in ("delay", "late"):
            new[name] = as_number(name, new[name], "a wait [s]", 0.0, _LONGEST_WAIT)
        new["seed"] = as_integer("seed", new["seed"], "a seed for the fault generator", 0, 2**32)
        for name, value in new.items():
            setattr(self, name, value)
        if "seed" in fields:
            self._rng = random.Random(self.seed)

    def as_dict(self) -> dict:
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}

    def is_missing(self, slot: int) -> bool:
        """Whether the servo that started with ID ``slot`` is off the bus."""
        return slot in self.missing

    def _take(self, counts: dict, servo_id: int) -> bool:
        if counts.get(servo_id, 0) > 0:
            counts[servo_id] -= 1
            return True
        return False

    def apply(self, servo_id: int, reply: bytes) -> tuple[bytes | None, float]:
        """What becomes of one reply: (bytes to send or None, wait before sending [s])."""
        if self._take(self.drop_next, servo_id) or self._rng.random() < self.drop_rate:
            return None, 0.0
        if self._take(self.corrupt_next, servo_id) or self._rng.random() < self.corrupt_rate:
            reply = reply[:-1] + bytes([reply[-1] ^ 0xFF])
        wait = self.delay + (self.late if self._take(self.late_next, servo_id) else 0.0)
        return reply, wait


def collide(replies: list[bytes]) -> bytes:
    """The bytes on the wire when several status packets are sent at once.

    The TTL bus idles high and a driver pulling it low wins, so the line carries the AND of the
    senders; no two servos' clocks agree, so each later sender is one bit behind the one before.
    The result never passes the checksum (its last byte is flipped if it would).
    """
    from ..driver.protocol import parse_one

    size = max(len(r) for r in replies)
    line = int.from_bytes(replies[0].ljust(size, b"\xff"), "big")
    for shift, reply in enumerate(replies[1:], start=1):
        late = int.from_bytes(reply.ljust(size, b"\xff"), "big") >> shift
        late |= ((1 << shift) - 1) << (8 * size - shift)  # the line is high before it starts
        line &= late
    wire = line.to_bytes(size, "big")
    try:
        intact = parse_one(wire).checksum_ok
    except InputError:
        intact = False
    return wire[:-1] + bytes([wire[-1] ^ 0xFF]) if intact else wire
