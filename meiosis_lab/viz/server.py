"""The meshcat server's lifecycle: started bound to loopback, stopped with its owner.

meshcat is a real server: a process that takes drawing commands on a ZeroMQ port and serves
the three.js page and its websocket on a web port. The kit starts it from ``_bridge.py`` with
both ports bound to 127.0.0.1 on ports the operating system picks (so several notebooks run at
once), and the server watches its parent's pid: a kernel killed with SIGKILL leaves no server
holding the ports. ``stop()``, garbage collection and interpreter exit stop it too.
"""

from __future__ import annotations

import os
import pathlib
import re
import selectors
import subprocess
import sys
import threading
import time
import weakref

from ..errors import MeiosisError

__all__ = ["MeshcatServer", "ServerError", "visualizer"]

_BRIDGE = pathlib.Path(__file__).with_name("_bridge.py")
REPLY_TIMEOUT_MS = 10_000  # [ms] longest wait for the meshcat server's reply
_LINE = re.compile(r"^(zmq_url|web_url|page_url)=(.*)$")


class ServerError(MeiosisError, RuntimeError):
    """The meshcat server did not start, or has stopped."""


class MeshcatServer:
    """One meshcat server process bound to 127.0.0.1, owned by this Python process.

    Attributes:
        zmq_url: the command port, ``tcp://127.0.0.1:<port>``.
        web_url: meshcat's own page, ``http://127.0.0.1:<port>/static/``.
        page_url: the kit's page, which also works behind jupyter-server-proxy.
        port: the web port.
        pid: the server's process id.
    """

    def __init__(self, timeout: float = 20.0, poll: float = 0.25):
        """Start the server; ``timeout`` [s] to wait for its ports, ``poll`` [s] watchdog period."""
        args = [sys.executable, "-u", str(_BRIDGE), "--parent", str(os.getpid()), "--poll", str(poll)]
        self._proc = subprocess.Popen(
            args,
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            stdin=subprocess.DEVNULL,
            start_new_session=True,
        )
        self._finalizer = weakref.finalize(self, _kill, self._proc)
        urls = self._read_urls(timeout)
        self.zmq_url, self.web_url, self.page_url = urls["zmq_url"], urls["web_url"], urls["page_url"]
        self.port = int(self.web_url.rsplit(":", 1)[1].split("/")[0])

    @property
    def pid(self) -> int:
        return self._proc.pid

    @property
    def running(self) -> bool:
        return self._proc.poll() is None

    def _read_urls(self, timeout: float) -> dict[str, str]:
        """The server's ``zmq_url``, ``web_url`` and ``page_url``, read from its first lines."""
        urls: dict[str, str] = {}
        text, deadline = b"", time.monotonic() + timeout
        assert self._proc.stdout is not None  # started with stdout=PIPE
        fd = self._proc.stdout.fileno()
        with selectors.DefaultSelector() as sel:
            sel.register(fd, selectors.EVENT_READ)
            while len(urls) < 3:
                left = deadline - time.monotonic()
                if left <= 0 or not sel.select(left):
                    self.stop()
                    raise ServerError(f"the meshcat server gave no ports within {timeout} s.")
                chunk = os.read(fd, 4096)
                if not chunk:
                    code = self._proc.wait()
                    raise ServerError(
                        f"the meshcat server exited with code {code}; is meshcat "
                        f"installed (pip install 'meiosis-lab[viz]')?"
                    )
                text += chunk
                lines = text.decode().split("\n")[:-1]  # complete lines only
                urls = {m[1]: m[2] for m in map(_LINE.match, lines) if m}
        return urls

    def stop(self) -> None:
        """Stop the server and free its ports (idempotent)."""
        self._finalizer()

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.stop()

    def __repr__(self) -> str:
        state = "running" if self.running else "stopped"
        return f"<MeshcatServer {self.page_url} pid {self.pid} {state}>"


def _kill(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=3)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    if proc.stdout is not None:
        proc.stdout.close()


def visualizer(zmq_url: str):
    """A meshcat ``Visualizer`` on an existing server, without meshcat's banner print; its
    requests are serialised by a lock (a ZeroMQ REQ socket takes one request at a time)."""
    import meshcat
    import zmq
    from meshcat.visualizer import ViewerWindow

    window = ViewerWindow.__new__(ViewerWindow)
    window.server_proc, window.zmq_url = None, zmq_url
    window.connect_zmq()
    window.web_url = window.request_web_url()
    window.connect_zmq()  # meshcat reconnects after asking for the URL (visualizer.py)
    window.zmq_socket.setsockopt(zmq.RCVTIMEO, REPLY_TIMEOUT_MS)  # a dead server raises, not hangs
    window.zmq_socket.setsockopt(zmq.LINGER, 0)
    lock = threading.Lock()  # one request at a time: the pendant's worker thread draws too
    for name in ("send", "get_scene", "get_image"):
        setattr(window, name, _locked(lock, getattr(window, name)))
    return meshcat.Visualizer(window=window)


def _locked(lock, method):
    def call(*args, **kwargs):
        with lock:
            return method(*args, **kwargs)

    return call
