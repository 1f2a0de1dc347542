"""The meshcat server process the kit starts: meshcat 0.3.2's bridge, bound to loopback.

Run as a script (``python _bridge.py --parent PID``), never imported by the kit. meshcat's own
``meshcat-server`` binds its web port on every interface (``app.listen(port)`` with no
address); this one binds the ZeroMQ command port and the web port to 127.0.0.1 only, on free
ports the operating system picks, and exits within ``--poll`` seconds once its parent process
(the Jupyter kernel or the Python that started it) is gone, even after a SIGKILL.

A ``batch`` request (``viz/batch.py``) carries several meshcat commands as one msgpack list of
``[type, path, data]``; they are applied in order, as if sent one by one, with one answer.

It prints ``zmq_url=...``, ``web_url=...`` and ``page_url=...`` on stdout, one a line.
"""

import argparse
import os
import sys
from typing import Any

import tornado.httpserver
import tornado.ioloop
import tornado.netutil
import tornado.web
import umsgpack
import zmq
from meshcat.servers import zmqserver

HOST = "127.0.0.1"

# A page that connects to the websocket beside it, also behind a path prefix such as
# jupyter-server-proxy's /user/<name>/proxy/<port>/ (meshcat's own page connects to the host root).
PAGE = """<!DOCTYPE html>
<html><head><meta charset=utf-8><title>MEIOSIS - meshcat</title>
<style>body {margin: 0;} #meshcat-pane {width: 100vw; height: 100vh; overflow: hidden;}</style>
</head><body><div id="meshcat-pane"></div>
<script type="text/javascript" src="static/main.min.js"></script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
var base = location.pathname.replace(/viewer\\/?$/, "");
var scheme = location.protocol == "https:" ? "wss:" : "ws:";
viewer.connect(scheme + "//" + location.host + base);
</script></body></html>
"""


class PageHandler(tornado.web.RequestHandler):
    def get(self):
        self.set_header("Cache-Control", "no-store")
        self.write(PAGE)


class LoopbackApp(tornado.web.Application):
    """``listen`` binds 127.0.0.1 only and records the port the OS chose for port 0."""

    bound_port = None

    def listen(self, port, address=HOST, **kwargs):
        sockets = tornado.netutil.bind_sockets(port, address)
        server = tornado.httpserver.HTTPServer(self, **kwargs)
        server.add_sockets(sockets)
        self.bound_port = sockets[0].getsockname()[1]
        return server


class LoopbackBridge(zmqserver.ZMQWebSocketBridge):
    zmq_socket: Any  # set by meshcat's bridge (setup_zmq); a batch swaps in _Mute for a moment

    def make_app(self):
        return LoopbackApp(
            [
                (
                    r"/static/(.*)",
                    zmqserver.StaticFileHandlerNoCache,
                    {"path": zmqserver.VIEWER_ROOT, "default_filename": zmqserver.VIEWER_HTML},
                ),
                (r"/viewer/?", PageHandler),
                (r"/", zmqserver.WebSocketHandler, {"bridge": self}),
            ]
        )

    def handle_zmq(self, frames):
        if frames[0] != b"batch":
            return super().handle_zmq(frames)
        socket, self.zmq_socket = self.zmq_socket, _Mute()
        try:
            for kind, path, data in umsgpack.unpackb(frames[2])["commands"]:
                super().handle_zmq([kind.encode("utf-8"), path.encode("utf-8"), data])
        except Exception as exc:  # a malformed batch: the client gets an error, not a hang
            socket.send(f"error: {type(exc).__name__}: {exc}".encode())
        else:
            socket.send(b"ok")
        finally:
            self.zmq_socket = socket

    def setup_zmq(self, url):
        socket, stream, _ = super().setup_zmq(url)
        return socket, stream, socket.getsockopt_string(zmq.LAST_ENDPOINT)


class _Mute:
    """Stands in for the ZeroMQ socket while a batch's commands are applied: one answer only."""

    def send(self, data):
        pass


def parent_alive(pid):
    if os.getppid() != pid:  # re-parented: the parent is gone
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        pass
    return True


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--parent", type=int, required=True, help="exit when this pid is gone")
    parser.add_argument("--poll", type=float, default=0.25, help="watchdog period [s]")
    args = parser.parse_args()
    bridge = LoopbackBridge(zmq_url=f"tcp://{HOST}:*", host=HOST, port=0)
    bridge.fileserver_port = bridge.app.bound_port
    bridge.web_url = f"http://{HOST}:{bridge.fileserver_port}/static/"
    print(f"zmq_url={bridge.zmq_url}")
    print(f"web_url={bridge.web_url}")
    print(f"page_url=http://{HOST}:{bridge.fileserver_port}/viewer")
    sys.stdout.flush()

    def watchdog():
        if not parent_alive(args.parent):
            os._exit(0)

    tornado.ioloop.PeriodicCallback(watchdog, args.poll * 1e3).start()
    bridge.run()


if __name__ == "__main__":
    main()
