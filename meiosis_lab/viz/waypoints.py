"""Waypoints: a list of arm poses to record, edit, save, load and replay (issue 14, item 3).

A waypoint is six joint angles and a gripper width, with an optional time. Two kinds of list:

* **poses** (no times): each segment between two waypoints is a quintic, ``s(u) = 10u³ - 15u⁴ +
  6u⁵``, that starts and stops at rest and takes ``T = 15/8 · max_j |Δq_j| / (fraction · v_j)``
  (a quintic peaks at 15/8 of its mean speed), so no joint exceeds ``fraction`` of its speed
  limit ``v`` [rad/s]; it is sampled every ``period`` [s];
* **a recording** (every waypoint has a time ``t`` [s], taught by hand at a fixed rate): the path
  is the samples at their own times, linear between them.

Either way ``timed_path`` returns one timed joint path ``(t, q)`` that ``Arm.follow`` checks as
a whole (limits, speed) before anything moves.

The file is JSON, for people and programs alike::

    {"format": "meiosis-lab waypoints", "version": 1,
     "units": {"q": "deg", "gripper": "mm", "t": "s"},
     "waypoints": [{"q": [0.0, 60.0, -100.0, 0.0, -50.0, 0.0], "gripper": 30.0},
                   {"q": [30.0, 60.0, -100.0, 0.0, -50.0, 0.0], "gripper": 30.0, "t": 1.5}]}

``q`` are the joint angles q1..q6 in degrees, ``gripper`` the finger gap in mm, and ``t`` (all or
none of the waypoints) the time in seconds from the first.
"""

from __future__ import annotations

import dataclasses
import json
import math
import pathlib

import numpy as np

from ..atomic import write_atomic
from ..checks import as_array, as_number, as_path
from ..errors import InputError
from ..motion_profile import quintic, shortest_duration

__all__ = ["FORMAT", "Waypoint", "Waypoints"]

FORMAT = "meiosis-lab waypoints"
_SHORTEST = 0.2  # [s] shortest segment, so a tiny step is not a jolt


@dataclasses.dataclass(frozen=True)
class Waypoint:
    """One pose: joint angles ``q`` [rad] (6,), finger gap ``gripper`` [mm], time ``t`` [s] or None."""

    q: tuple
    gripper: float
    t: float | None = None


class Waypoints:
    """An ordered list of waypoints: ``add``, ``delete``, ``move``, ``save``, ``load``,
    ``timed_path``. ``len()`` and indexing work as on a list."""

    def __init__(self, items=()):
        self.items = [self._checked(w) for w in items]

    # -- editing ---------------------------------------------------------------------------
    def add(self, q, gripper: float, t: float | None = None, at: int | None = None) -> Waypoint:
        """Insert the pose ``q`` [rad] (6,), ``gripper`` [mm] (at time ``t`` [s]) before index
        ``at`` (None: at the end); returns it."""
        q = as_array("q", q, (6,), "joint angles [rad]")
        gripper = as_number("gripper", gripper, "the finger gap [mm]")
        t = None if t is None else as_number("t", t, "a time [s]", 0.0)
        point = self._checked(Waypoint(tuple(q), gripper, t))
        self.items.insert(len(self.items) if at is None else self._index(at, insert=True), point)
        return point

    def delete(self, index: int) -> Waypoint:
        """Remove and return waypoint ``index``."""
        return self.items.pop(self._index(index))

    def move(self, index: int, to: int) -> None:
        """Move waypoint ``index`` so that it becomes waypoint ``to`` (reorder)."""
        point = self.items.pop(self._index(index))
        self.items.insert(self._index(to, insert=True), point)

    def clear(self) -> None:
        self.items.clear()

    def __len__(self) -> int:
        return len(self.items)

    def __getitem__(self, index) -> Waypoint:
        return self.items[index]

    def labels(self) -> list[str]:
        """One line per waypoint for a list widget: ``1: q = [...]°, grip 30 mm``."""
        out = []
        for k, w in enumerate(self.items):
            when = "" if w.t is None else f" at {w.t:.2f} s"
            out.append(
                f"{k + 1}: q = [{' '.join(f'{v:.1f}' for v in np.degrees(w.q))}]°, "
                f"grip {w.gripper:.1f} mm{when}"
            )
        return out

    # -- the file --------------------------------------------------------------------------
    def to_json(self) -> dict:
        points = []
        for w in self.items:
            entry = {"q": [round(float(v), 6) for v in np.degrees(w.q)], "gripper": w.gripper}
            if w.t is not None:
                entry["t"] = w.t
            points.append(entry)
        return {
            "format": FORMAT,
            "version": 1,
            "units": {"q": "deg", "gripper": "mm", "t": "s"},
            "waypoints": points,
        }

    def save(self, path) -> pathlib.Path:
        """Write the list to ``path`` as the JSON described in the module's docstring, atomically:
        a reader (or a crash mid-save) sees the old file or the new one, whole, never a part."""
        path = as_path("path", path)
        try:
            write_atomic(path, json.dumps(self.to_json(), indent=1) + "\n")
        except OSError as exc:
            raise InputError(
                f"cannot write waypoints to {str(path)!r}: {exc.strerror or exc}; "
                f"give a path in a folder that exists and that you may write."
            ) from exc
        return path

    @classmethod
    def load(cls, path) -> Waypoints:
        """Read a file written by ``save`` (or by hand in the same format)."""
        path = as_path("path", path)
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise InputError(
                f"cannot read waypoints from {path}: {exc}; give a JSON file written by Waypoints.save."
            ) from exc
        if not isinstance(data, dict) or data.get("format") != FORMAT:
            raise InputError(f"{path} is not a waypoints file: its 'format' must be '{FORMAT}'.")
        try:
            return cls(
                Waypoint(
                    tuple(np.radians(np.asarray(e["q"], dtype=float))),
                    float(e["gripper"]),
                    None if e.get("t") is None else float(e["t"]),
                )
                for e in data["waypoints"]
            )
        except (KeyError, TypeError, ValueError) as exc:
            if isinstance(exc, InputError):
                raise
            raise InputError(
                f"{path}: each waypoint needs 'q' (six angles in deg) and "
                f"'gripper' (mm); {type(exc).__name__}: {exc}."
            ) from exc

    # -- the path --------------------------------------------------------------------------
    def timed_path(self, speed, fraction: float = 0.5, period: float = 0.02):
        """The list as one timed joint path ``(t [s] (n,), q [rad] (n, 6))`` for ``Arm.follow``.

        Args:
            speed: each joint's speed limit [rad/s] (6,), e.g. ``arm.path_bounds()[1]``.
            fraction: share of ``speed`` a pose-to-pose segment may use, in (0, 1].
            period: sample spacing of the pose-to-pose segments [s].

        Returns:
            ``(t, q, grip)``: times, joint angles and, per sample, the index of the waypoint
            whose gripper width applies.
        """
        speed = as_array("speed", speed, None, "the joints' speed limits [rad/s]")
        if speed.shape not in ((), (6,)) or not (speed > 0).all():
            raise InputError(f"speed must be six speed limits > 0 [rad/s], got {speed.tolist()}.")
        fraction = as_number("fraction", fraction, "a share of the speed limit", 0.0, 1.0, True)
        period = as_number("period", period, "a sample spacing [s]", 1e-3, 10.0)
        if len(self.items) < 2:
            raise InputError(f"a replay needs at least two waypoints, the list has {len(self)}; add more.")
        if not 0 < fraction <= 1:
            raise InputError(f"fraction must be in (0, 1], got {fraction}.")
        q = np.array([w.q for w in self.items])
        times = [w.t for w in self.items]
        if all(t is not None for t in times):
            t = np.asarray(times, dtype=float) - times[0]
            return t, q, np.arange(len(q))
        if any(t is not None for t in times):
            raise InputError("some waypoints have times and some do not: give all or none.")
        v = fraction * np.broadcast_to(np.asarray(speed, dtype=float), (6,))
        ts, qs, grips, start = [np.zeros(1)], [q[:1]], [np.zeros(1, int)], 0.0
        for k in range(1, len(q)):
            T = max(_SHORTEST, shortest_duration(q[k] - q[k - 1], v))
            n = max(1, math.ceil(T / period))
            u = np.arange(1, n + 1) / n
            s = quintic(u)
            ts.append(start + u * T)
            qs.append(q[k - 1] + s[:, None] * (q[k] - q[k - 1]))
            grips.append(np.where(u < 1, k - 1, k))
            start += T
        return np.concatenate(ts), np.vstack(qs), np.concatenate(grips)

    # -- checks ----------------------------------------------------------------------------
    @staticmethod
    def _checked(w: Waypoint) -> Waypoint:
        q = np.asarray(w.q, dtype=float)
        if q.shape != (6,) or not np.isfinite(q).all():
            raise InputError(f"a waypoint's q is six finite joint angles [rad], got {w.q!r}.")
        if not np.isfinite(w.gripper):
            raise InputError(f"a waypoint's gripper width must be finite [mm], got {w.gripper!r}.")
        if w.t is not None and not np.isfinite(w.t):
            raise InputError(f"a waypoint's time must be finite [s], got {w.t!r}.")
        return Waypoint(tuple(float(v) for v in q), float(w.gripper), None if w.t is None else float(w.t))

    def _index(self, index: int, insert: bool = False) -> int:
        n = len(self.items) + (1 if insert else 0)
        if not isinstance(index, (int, np.integer)) or not -n <= index < n:
            raise InputError(
                f"waypoint index {index!r} is outside 0..{n - 1}; the list has {len(self.items)} waypoints."
            )
        return int(index) % n if n else 0
