"""The meshcat server: loopback only, free ports, and gone when its kernel is killed."""

import os
import signal
import subprocess
import sys
import textwrap
import time

import psutil
import pytest

pytest.importorskip("meshcat")

from meiosis_lab.viz import MeshcatServer, Viewer

LOOPBACK = ("127.0.0.1", "::1")


def listening(pids):
    """Listening inet sockets ``(pid, ip, port)`` of the processes ``pids``."""
    out = []
    for pid in pids:
        for c in psutil.Process(pid).net_connections(kind="inet"):
            if c.status == psutil.CONN_LISTEN:
                out.append((pid, c.laddr.ip, c.laddr.port))
    return out


def proc_net_listeners(port):
    """Local addresses listening on ``port`` system-wide, from /proc/net/tcp{,6}."""
    found = []
    for name in ("/proc/net/tcp", "/proc/net/tcp6"):
        if not os.path.exists(name):
            continue
        for line in open(name).read().splitlines()[1:]:
            local, state = line.split()[1], line.split()[3]
            address, hexport = local.rsplit(":", 1)
            if state == "0A" and int(hexport, 16) == port:  # 0A: TCP_LISTEN
                found.append(address)
    return found


def gone(pid, timeout=5.0):
    """True once ``pid`` has exited (or is a zombie waiting for its new parent to reap it)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            if psutil.Process(pid).status() == psutil.STATUS_ZOMBIE:
                return True
        except psutil.NoSuchProcess:
            return True
        time.sleep(0.05)
    return False


def freed(port, timeout=5.0):
    """True once nothing listens on ``port`` (a dying process closes its sockets in a moment)."""
    deadline = time.monotonic() + timeout
    while proc_net_listeners(port):
        if time.monotonic() > deadline:
            return False
        time.sleep(0.05)
    return True


def test_every_socket_the_kit_opens_listens_on_loopback_only():
    with Viewer() as viewer:
        me = psutil.Process()
        pids = [me.pid] + [p.pid for p in me.children(recursive=True)]
        sockets = listening(pids)
        assert {port for _, _, port in sockets} >= {viewer._server.port}
        assert len([s for s in sockets if s[0] == viewer._server.pid]) == 2  # zmq and web
        assert all(ip in LOOPBACK for _, ip, _ in sockets), sockets
        for _, _, port in sockets:
            assert proc_net_listeners(port) == ["0100007F"], port  # 127.0.0.1, little-endian


def test_servers_side_by_side_get_their_own_ports_and_free_them():
    a, b = MeshcatServer(), MeshcatServer()
    ports = {a.port, b.port, a.zmq_url, b.zmq_url}
    assert len(ports) == 4
    a.stop(), b.stop()
    assert not a.running and not b.running
    assert freed(a.port) and freed(b.port)
    a.stop()  # idempotent


def test_a_killed_process_leaves_no_server():
    code = textwrap.dedent("""
        import sys, time
        from meiosis_lab.viz import Viewer
        v = Viewer()
        print(v._server.pid, v._server.port, flush=True)
        time.sleep(60)
    """)
    child = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    server_pid, port = map(int, child.stdout.readline().split())
    assert psutil.Process(server_pid).is_running()
    child.send_signal(signal.SIGKILL)
    child.wait()
    assert gone(server_pid), "the meshcat server outlived its parent"
    assert freed(port)


def test_a_killed_jupyter_kernel_leaves_no_server():
    jupyter_client = pytest.importorskip("jupyter_client")
    km = jupyter_client.KernelManager(kernel_name="python3")
    km.start_kernel(env={**os.environ, "MUJOCO_GL": "egl"})
    kc = km.client()
    kc.start_channels()
    try:
        kc.wait_for_ready(timeout=60)
        out = []
        kc.execute_interactive(
            "import os\nfrom meiosis_lab.viz import Viewer\nv = Viewer()\n"
            "print(os.getpid(), v._server.pid, v._server.port)",
            timeout=60,
            output_hook=lambda msg: out.append(msg["content"].get("text", "")),
        )
        kernel_pid, server_pid, port = map(int, "".join(out).split())
        assert psutil.Process(server_pid).ppid() == kernel_pid
        os.kill(kernel_pid, signal.SIGKILL)
        assert gone(server_pid), "the meshcat server outlived its kernel"
        assert freed(port)
    finally:
        kc.stop_channels()
        km.cleanup_resources()
