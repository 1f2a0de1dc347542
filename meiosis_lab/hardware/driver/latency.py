"""Reply-timeout settings: dynamixel-sdk's ``LATENCY_TIMER`` and the Linux FTDI latency timer.

dynamixel-sdk computes every reply timeout from the module constant
``dynamixel_sdk.port_handler.LATENCY_TIMER`` [ms]: ``timeout = bytes * byte_time + 2 *
LATENCY_TIMER + 2 ms``. Its default (16) makes a missing reply cost about 34 ms and a scan of 254
IDs nearly nine seconds. FTDI adapters (U2D2, USB2Dynamixel) hold received bytes for their own
latency timer, 16 ms by default, so on those the SDK constant must not be lowered below the
adapter's timer; the cure is to set the adapter's timer to 1 ms.
"""

from __future__ import annotations

import os
import pathlib
import warnings

__all__ = [
    "LatencyWarning",
    "ftdi_latency_timer",
    "latency_hint",
    "sdk_latency_for",
    "set_sdk_latency",
    "SYSFS_USB_SERIAL",
    "DEFAULT_LATENCY_MS",
]

SYSFS_USB_SERIAL = pathlib.Path("/sys/bus/usb-serial/devices")
DEFAULT_LATENCY_MS = 8  # [ms] SDK latency for ports without an FTDI timer (pty, native UART)


class LatencyWarning(UserWarning):
    """The USB serial adapter's latency timer makes every read slow."""


def ftdi_latency_timer(port: str, root: os.PathLike = SYSFS_USB_SERIAL) -> int | None:
    """The adapter's latency timer [ms] of a port such as ``/dev/ttyUSB0``, or None.

    Args:
        port: the serial device path (symlinks such as ``/dev/serial/by-id/...`` are followed).
        root: the sysfs folder of USB serial devices.
    """
    name = pathlib.Path(os.path.realpath(port)).name
    path = pathlib.Path(root) / name / "latency_timer"
    try:
        return int(path.read_text().strip())
    except (OSError, ValueError):
        return None


def latency_hint(port: str, timer_ms: int, root: os.PathLike = SYSFS_USB_SERIAL) -> str:
    """How to set the adapter's latency timer to 1 ms, for a message."""
    name = pathlib.Path(os.path.realpath(port)).name
    path = pathlib.Path(root) / name / "latency_timer"
    return (
        f"{port}: the USB adapter's latency timer is {timer_ms} ms, so every servo read "
        f"takes about {timer_ms} ms. Set it to 1 ms: `echo 1 | sudo tee {path}` (until "
        f'unplugged), or permanently with a udev rule: ACTION=="add", '
        f'SUBSYSTEM=="usb-serial", DRIVER=="ftdi_sio", ATTR{{latency_timer}}="1".'
    )


def sdk_latency_for(
    port: str, requested_ms: int | None = None, root: os.PathLike = SYSFS_USB_SERIAL, warn: bool = True
) -> int:
    """The SDK latency [ms] to use on ``port``; warns (``LatencyWarning``) on a slow adapter.

    Args:
        port: the serial device path.
        requested_ms: the caller's choice; None picks the adapter's timer if it has one, else
            ``DEFAULT_LATENCY_MS``.
        root: the sysfs folder of USB serial devices.
        warn: emit a ``LatencyWarning`` when the adapter's timer is above 1 ms.
    """
    timer = ftdi_latency_timer(port, root)
    if timer is not None and timer > 1 and warn:
        warnings.warn(latency_hint(port, timer, root), LatencyWarning, stacklevel=3)
    if requested_ms is not None:
        return max(1, int(requested_ms))
    return max(DEFAULT_LATENCY_MS, timer) if timer is not None else DEFAULT_LATENCY_MS


def set_sdk_latency(ms: int) -> int:
    """Set ``dynamixel_sdk.port_handler.LATENCY_TIMER`` [ms]; returns the previous value.

    It is a process-wide constant of the SDK: every ``PortHandler`` shares it.
    """
    from dynamixel_sdk import port_handler

    previous = port_handler.LATENCY_TIMER
    port_handler.LATENCY_TIMER = int(ms)
    return previous
