"""What a widget was last shown, so that a value the browser sends back is known as an echo.

The browser rounds what it is shown to the widget's step and may send it back, and it may do
so late: a slider drawn while the kernel was busy (Run All) sends the value it was drawn with
after the kernel has long moved on (sliders do; text boxes send only what is typed). Such a
value is an *echo*, not a person's move: it lies within half a step of a value the kernel
showed in the last ``window`` seconds, since the browser last sent one of its own. ``Shown``
keeps those values; an echo changes nothing, and a stale one gets the present value shown
again. (The price: a slider set by hand to exactly a value the kernel showed seconds before is
taken for an echo; a drag moves on with its next value.)
"""

from __future__ import annotations

import collections
import time

__all__ = ["Shown"]


class Shown:
    """The values one widget was shown since the browser last sent a value of its own.

    Args:
        half: half the widget's step (same unit as its value).
        value: the value it shows first.
        window: how long [s] a shown value may come back as a stale echo (0: only the present
            value counts, for widgets that never send stale values).
        depth: how many kernel-pushed values are remembered.
    """

    def __init__(self, half: float, value: float, window: float = 30.0, depth: int = 32):
        self.half, self.window = float(half) + 1e-9, float(window)
        self.values = collections.deque([float(value)], maxlen=depth)
        self.times = collections.deque([time.monotonic()], maxlen=depth)

    @property
    def current(self) -> float:
        """The value the widget shows now."""
        return self.values[-1]

    def show(self, value: float) -> float:
        """The kernel shows ``value``; returns it."""
        if abs(float(value) - self.current) > 1e-12:
            self.values.append(float(value))
            self.times.append(time.monotonic())
        return float(value)

    def is_current(self, value: float) -> bool:
        return abs(float(value) - self.current) <= self.half

    def is_echo(self, value: float) -> bool:
        """``value`` is the browser's rounding of something shown before: not a person's move."""
        since = time.monotonic() - self.window
        return any(abs(float(value) - v) <= self.half for v, t in zip(self.values, self.times) if t >= since)

    def sent(self, value: float) -> None:
        """The browser sent ``value`` as a person's move: it is in step from here on."""
        self.values.clear()
        self.times.clear()
        self.values.append(float(value))
        self.times.append(time.monotonic())
