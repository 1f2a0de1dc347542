"""One pose update, one request: the meshcat commands of a block sent to the server together.

``Viewer.set_q`` sends one ``set_transform`` per moving body and the tool frame (10 for the
kit's arm), and each is a ZeroMQ request the meshcat server must answer before the next is sent.
On a loaded machine every answer waits for the server's process to be scheduled, so the ten
waits add up: that was the pendant's slow tail (issue 14: 4.8 ms median but 76 ms at the 95th
percentile for the ten requests of one slider change, load 98, 2 cores). Inside
``with batched(viewer):`` the commands this thread sends are collected and go out as one
``batch`` request when the block ends; the kit's server (``_bridge.py``) applies them in order,
forwards each to the browser and answers once. The browser sees the same messages as before.

Only the thread that opened the block is batched (another thread's commands go out as usual),
and only on the kit's own server (``Viewer()``): meshcat's own server knows no ``batch``, so a
viewer on an external ``zmq_url`` sends one request per command, as before.
"""

from __future__ import annotations

import contextlib
import threading
from collections.abc import Iterator
from typing import Any

__all__ = ["BATCH", "batched"]

BATCH = "batch"  # the request's type; its ``commands`` are [type, path, msgpack data] triples


class _Batch:
    """A ``ViewerWindow.send`` that collects the opening thread's commands."""

    def __init__(self, send: Any):
        self.send, self.owner = send, threading.get_ident()
        self.commands: list[list[Any]] = []

    def __call__(self, command: Any) -> None:
        import umsgpack

        if threading.get_ident() != self.owner:
            self.send(command)
            return
        data = command.lower()
        self.commands.append([data["type"], data["path"], umsgpack.packb(data)])


class _Request:
    """The ``batch`` request, in the shape ``ViewerWindow.send`` sends (``lower()``)."""

    def __init__(self, commands: list[list[Any]]):
        self.commands = commands

    def lower(self) -> dict[str, Any]:
        return {"type": BATCH, "path": "", "commands": self.commands}


_SWAP = threading.Lock()  # one block at a time swaps a window's ``send`` in or out


@contextlib.contextmanager
def batched(viewer: Any) -> Iterator[None]:
    """Send the meshcat commands of the block as one request (see the module docstring);
    nested blocks join the outer one, and a block another thread opens meanwhile sends as
    usual."""
    window = viewer.vis.window
    with _SWAP:
        if getattr(viewer, "_server", None) is None or isinstance(window.send, _Batch):
            batch = None
        else:
            batch = _Batch(window.send)
            window.send = batch
    if batch is None:
        yield
        return
    try:
        yield
    finally:
        with _SWAP:
            window.send = batch.send
    if batch.commands:
        batch.send(_Request(batch.commands))
