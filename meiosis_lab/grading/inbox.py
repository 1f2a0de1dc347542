"""What runs inside a box: nbval on the merged notebook, then its report handed to the grader.

Copied into the box's working folder and run as ``python inbox.py`` there (``merged.ipynb``,
``pytest.ini``, ``startup.py`` and the read-only ``cache-ro/`` of generated code are beside it).
It copies the generated code to a writable ``cache/``, installs ``startup.py`` as the kernel's
IPython startup file (it hides the kit's forbidden callables before any cell runs), runs pytest
with nbval and sends ``report.xml`` (capped) through the channel. Its exit status is pytest's.
It imports only the standard library, so it starts fast and needs nothing of the kit; it is also
pytest's plugin ``-p inbox`` there, which ends pytest as soon as the report is written.
"""

import json
import os
import pathlib
import shutil
import socket
import subprocess
import sys

MAX_REPORT = 2_000_000  # bytes of report.xml; the same as channel.MAX_REPORT


def nbval_command(notebook: str, cell_timeout: float) -> list:
    """The pytest line that runs ``notebook`` with nbval in the current interpreter's kernel."""
    return [
        sys.executable,
        "-m",
        "pytest",
        notebook,
        "-p",
        "nbval.plugin",
        "-p",
        "inbox",
        "--nbval-lax",
        "--nbval-current-env",
        f"--nbval-cell-timeout={cell_timeout:g}",
        "--nbval-kernel-startup-timeout=60",
        "-p",
        "no:cacheprovider",
        "-p",
        "no:randomly",
        "-q",
        "-o",
        "addopts=",
        "--junitxml=report.xml",
        "-c",
        "pytest.ini",
        "--rootdir=.",
    ]


_STATUS: list[int] = []


def pytest_sessionfinish(session, exitstatus):
    """(pytest plugin ``-p inbox``) Remember the run's status."""
    _STATUS.append(int(exitstatus))


def pytest_unconfigure(config):
    """(pytest plugin) Leave at once once the report is written: a kernel that is slow to shut
    down would cost seconds per box; the box's end kills it anyway."""
    if _STATUS:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(_STATUS[-1])


def send_report(xml: bytes) -> None:
    """Hand the JUnit report of the run to the grader (one JSON line on the channel)."""
    message = {"op": "report", "xml": xml[:MAX_REPORT].decode("utf-8", "replace")}
    with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as sock:
        sock.settimeout(60)
        sock.connect(os.environ["MEIOSIS_GRADING_CHANNEL"])
        sock.sendall(json.dumps(message).encode() + b"\n")
        sock.recv(100)


def main() -> int:
    here = pathlib.Path.cwd()
    if (here / "cache-ro").is_dir():
        shutil.copytree(here / "cache-ro", here / "cache", dirs_exist_ok=True)
    startup = pathlib.Path(os.environ["IPYTHONDIR"]) / "profile_default" / "startup"
    startup.mkdir(parents=True, exist_ok=True)
    shutil.copy(here / "startup.py", startup / "00-meiosis-grading.py")
    timeout = float(os.environ.get("MEIOSIS_GRADING_CELL_TIMEOUT", "30"))
    env = dict(os.environ, PYTEST_DISABLE_PLUGIN_AUTOLOAD="1")  # nbval alone: seconds less per box
    status = subprocess.call(nbval_command("merged.ipynb", timeout), stdin=subprocess.DEVNULL, env=env)
    try:
        with open(here / "report.xml", "rb") as stream:
            report = stream.read(MAX_REPORT + 1)
    except OSError:
        report = b""
    if report and len(report) <= MAX_REPORT:
        send_report(report)
    return status


if __name__ == "__main__":
    sys.exit(main())
