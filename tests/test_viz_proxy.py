"""JupyterHub's path: the viewer's page and websocket through jupyter-server-proxy."""

import os
import socket
import subprocess
import sys
import time
import urllib.request

import pytest

pytest.importorskip("jupyter_server_proxy")
pytest.importorskip("meshcat")

from meiosis_lab.viz import Viewer
from tests.test_viz_viewer import CHROMIUM, accent_pixels, screenshot

PREFIX = "/user/ada/"  # what JupyterHub puts in JUPYTERHUB_SERVICE_PREFIX


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def jupyter_server(tmp_path_factory):
    """A Jupyter server on 127.0.0.1 under the hub-like prefix, auth off, stopped afterwards."""
    port, folder = free_port(), tmp_path_factory.mktemp("jupyter")
    env = {
        **os.environ,
        "JUPYTER_RUNTIME_DIR": str(folder / "run"),
        "JUPYTER_CONFIG_DIR": str(folder / "config"),
        "JUPYTER_DATA_DIR": str(folder / "data"),
    }
    log = open(folder / "server.log", "w")
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "jupyter",
            "server",
            "--allow-root",
            "--ServerApp.ip=127.0.0.1",
            f"--ServerApp.port={port}",
            "--ServerApp.port_retries=0",
            "--ServerApp.open_browser=False",
            "--IdentityProvider.token=",
            f"--ServerApp.base_url={PREFIX}",
            f"--ServerApp.root_dir={folder}",
        ],
        env=env,
        stdout=log,
        stderr=subprocess.STDOUT,
    )
    try:
        deadline = time.monotonic() + 40
        while True:
            try:
                urllib.request.urlopen(f"http://127.0.0.1:{port}{PREFIX}api/status", timeout=1)
                break
            except OSError:
                if time.monotonic() > deadline or proc.poll() is not None:
                    log_text = (folder / "server.log").read_text()[-800:]
                    pytest.fail(f"the Jupyter server did not start: {log_text}")
                time.sleep(0.2)
        yield f"http://127.0.0.1:{port}"
    finally:
        proc.terminate()
        proc.wait(timeout=15)
        log.close()


@pytest.mark.skipif(CHROMIUM is None, reason="chromium is not installed")
def test_the_viewer_works_through_jupyter_server_proxy(jupyter_server, monkeypatch, tmp_path):
    monkeypatch.setenv("JUPYTERHUB_SERVICE_PREFIX", PREFIX)
    with Viewer() as viewer:
        assert viewer.url.startswith(f"{PREFIX}proxy/{viewer._server.port}/")
        page = urllib.request.urlopen(jupyter_server + viewer.url, timeout=10).read().decode()
        assert "MeshCat.Viewer" in page
        img = screenshot(jupyter_server + viewer.url, tmp_path / "proxied.png")
    # the arm arrives only over the websocket, so seeing it proves the proxied socket works
    assert accent_pixels(img).sum() > 300
