"""One pose update, one request (``viz/batch.py``): the browser gets exactly what it got before.

A websocket client stands in for the browser on the kit's meshcat server: the messages a
batched ``set_q`` makes the server forward must be, byte for byte and in order, those of the
same ``set_q`` sent one request per command, at random poses. A malformed batch gets an error
answer (not a hang), a viewer on a server that is not the kit's is never batched, and another
thread's commands are not held back by a block it did not open.
"""

import contextlib
import itertools
import threading

import pytest

pytest.importorskip("meshcat")
pytest.importorskip("websocket")  # websocket-client

import websocket

from meiosis_lab.viz import Viewer
from meiosis_lab.viz import viewer as viewer_module
from meiosis_lab.viz.batch import batched
from tests.conftest import random_q

PROBES = itertools.count()


@pytest.fixture(scope="module")
def viewer():
    with Viewer() as v:
        yield v


@pytest.fixture
def browser(viewer):
    """A websocket on the viewer's server, with the scene it is sent on connecting read away."""
    ws = websocket.create_connection(f"ws://127.0.0.1:{viewer._server.port}/", timeout=60)
    try:
        received(viewer, ws)
        yield ws
    finally:
        ws.close()


def received(viewer, ws) -> list:
    """The messages ``ws`` gets until a probe sent now arrives (the probe itself left out); each
    probe has its own path (the server keeps every one in the scene it sends a new page)."""
    probe = f"/meiosis_probe_{next(PROBES)}"
    viewer.vis[probe].set_property("visible", True)
    messages = []
    while True:
        data = ws.recv()
        if probe.encode() in data:
            return messages
        messages.append(data)


def test_a_batched_pose_update_sends_the_browser_the_same_messages(viewer, browser, rng, monkeypatch):
    """``set_q`` batches its own commands; with batching switched off in ``viewer.py`` (one
    request a command, as before) the browser gets the same messages."""
    lo, hi = viewer.model.limits.T
    for q in random_q(viewer.model, rng, 5):
        width = float(rng.uniform(5.0, 25.0))
        viewer.set_q(lo, width_mm=width)  # somewhere else first: every body moves
        received(viewer, browser)
        with monkeypatch.context() as unbatched:
            unbatched.setattr(viewer_module, "batched", lambda viewer: contextlib.nullcontext())
            viewer.set_q(q, width_mm=width)
        one_by_one = received(viewer, browser)
        viewer.set_q(hi, width_mm=width)
        received(viewer, browser)
        viewer.set_q(q, width_mm=width)
        together = received(viewer, browser)
        assert len(one_by_one) >= 10  # a body each and the tool frame
        assert together == one_by_one


def test_a_pose_update_and_a_ghost_are_one_request_each(viewer, rng, monkeypatch):
    viewer.set_ghost(viewer.model.home)  # the ghost's bodies drawn once, before counting
    sent = []
    send = viewer.vis.window.send
    monkeypatch.setattr(viewer.vis.window, "send", lambda command: (sent.append(command), send(command)))
    for q in random_q(viewer.model, rng, 3):
        viewer.set_q(q, width_mm=float(rng.uniform(5.0, 25.0)))
        viewer.set_ghost(q)
    assert len(sent) == 6 and all(command.lower()["type"] == "batch" for command in sent)
    assert all(len(command.lower()["commands"]) >= 10 for command in sent)


def test_nested_blocks_and_an_empty_block_send_once_or_nothing(viewer, browser, rng):
    q = random_q(viewer.model, rng, 1)[0]
    with batched(viewer):
        with batched(viewer):
            viewer.set_q(q)
        viewer.set_ghost(q)
        viewer.set_ghost(None)
    assert len(received(viewer, browser)) > 10
    with batched(viewer):
        pass
    assert received(viewer, browser) == []


def test_another_threads_commands_go_out_at_once(viewer, browser, rng):
    """A command sent by another thread inside the block is not held for the block's end: the
    browser gets it before the block's own."""
    with batched(viewer):
        viewer.set_q(random_q(viewer.model, rng, 1)[0])
        other = threading.Thread(target=lambda: viewer.vis["/meiosis_other"].set_property("visible", True))
        other.start()
        other.join(timeout=60)
    messages = received(viewer, browser)
    assert len(messages) > 10 and b"/meiosis_other" in messages[0]


def test_a_malformed_batch_is_answered_with_an_error_not_a_hang(viewer):
    import umsgpack

    socket = viewer.vis.window.zmq_socket
    for bad in ({"commands": [["set_transform"]]}, {"nothing": 1}, "not a map"):
        socket.send_multipart([b"batch", b"", umsgpack.packb(bad)])
        assert socket.recv().startswith(b"error: ")
    viewer.set_q(viewer.model.home)  # the server still answers ordinary requests


def test_a_viewer_on_another_server_is_not_batched(viewer):
    """No kit server (``Viewer(zmq_url=...)``): the block changes nothing."""
    outside = Viewer.__new__(Viewer)
    outside._server, outside.vis = None, viewer.vis
    send = viewer.vis.window.send
    with batched(outside):
        assert viewer.vis.window.send is send


def test_blocks_in_two_threads_lose_nothing_and_leave_the_window_as_it_was(viewer, browser, rng):
    """The pendant's view thread and the kernel may both draw: every update arrives, and the
    window's own ``send`` is back in place afterwards."""
    send = viewer.vis.window.send
    poses = random_q(viewer.model, rng, 40)
    viewer.set_q(poses[0])
    per_update = len(received(viewer, browser))

    def draw(part):
        for q in part:
            with batched(viewer):
                viewer.set_q(q)

    threads = [threading.Thread(target=draw, args=(poses[k::2],)) for k in range(2)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(timeout=120)
    assert viewer.vis.window.send is send
    assert len(received(viewer, browser)) == len(poses) * per_update
