"""What runs inside a box: nbval on the merged notebook, then its report handed to the grader.

``python -m meiosis_lab.grading.inbox`` in the box's working folder (``merged.ipynb``,
``pytest.ini``, ``startup.py`` and the read-only ``cache-ro/`` of generated code are there): it
copies the generated code to a writable ``cache/``, installs ``startup.py`` as the kernel's IPython
startup file (it hides the kit's forbidden callables before any cell runs), runs pytest with nbval
and sends ``report.xml`` (capped) through the channel. Its exit status is pytest's.
"""

from __future__ import annotations

import os
import pathlib
import shutil
import subprocess
import sys

__all__ = ["pytest_command", "main"]


def pytest_command(notebook: str, cell_timeout: float) -> list:
    """The pytest line that runs ``notebook`` with nbval in the current interpreter's kernel."""
    return [sys.executable, "-m", "pytest", notebook, "--nbval-lax", "--nbval-current-env",
            f"--nbval-cell-timeout={cell_timeout:g}", "--nbval-kernel-startup-timeout=60",
            "-p", "no:cacheprovider", "-p", "no:randomly", "-q", "-o", "addopts=",
            "--junitxml=report.xml", "-c", "pytest.ini", "--rootdir=."]


def main() -> int:
    from .channel import MAX_REPORT, send_report

    here = pathlib.Path.cwd()
    if (here / "cache-ro").is_dir():
        shutil.copytree(here / "cache-ro", here / "cache", dirs_exist_ok=True)
    startup = pathlib.Path(os.environ["IPYTHONDIR"]) / "profile_default" / "startup"
    startup.mkdir(parents=True, exist_ok=True)
    shutil.copy(here / "startup.py", startup / "00-meiosis-grading.py")
    timeout = float(os.environ.get("MEIOSIS_GRADING_CELL_TIMEOUT", "30"))
    status = subprocess.call(pytest_command("merged.ipynb", timeout), stdin=subprocess.DEVNULL)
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
