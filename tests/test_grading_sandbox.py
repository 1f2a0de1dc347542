"""The grading package imports where Unix's process modules are missing (Windows), and a box run
there says why it cannot run (issue 11.5: imports that work on Windows and macOS).

A fresh interpreter whose import of ``resource``, ``fcntl``, ``termios``, ``pty`` and ``tty``
fails, as on Windows, imports every module of ``meiosis_lab.grading``.
"""

import pathlib
import re
import subprocess
import sys
import types

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
UNIX_ONLY = ("resource", "fcntl", "termios", "pty", "tty")

WITHOUT_UNIX = f"""
import builtins, importlib, pkgutil, sys
real_import = builtins.__import__
def no_unix(name, *args, **kwargs):
    if name.split(".")[0] in {UNIX_ONLY!r}:
        raise ModuleNotFoundError(f"No module named {{name!r}}", name=name)
    return real_import(name, *args, **kwargs)
builtins.__import__ = no_unix
for name in {UNIX_ONLY!r}:
    sys.modules.pop(name, None)
import meiosis_lab.grading as grading
names = sorted(m.name for m in pkgutil.iter_modules(grading.__path__))
for name in names:
    importlib.import_module("meiosis_lab.grading." + name)
try:
    import resource
except ModuleNotFoundError:
    print("ok", len(names))
"""


def test_every_grading_module_imports_without_the_unix_modules():
    run = subprocess.run(
        [sys.executable, "-c", WITHOUT_UNIX], capture_output=True, text=True, cwd=ROOT, timeout=300
    )
    assert run.returncode == 0, run.stderr[-2000:]
    count = int(run.stdout.split()[1])
    assert run.stdout.startswith("ok") and count == len(list((ROOT / "meiosis_lab/grading").glob("[!_]*.py")))


def test_no_unix_only_module_is_imported_at_module_level_in_grading():
    offenders = [
        path.name
        for path in (ROOT / "meiosis_lab/grading").glob("*.py")
        for line in path.read_text().splitlines()
        if re.match(rf"(import|from) ({'|'.join(UNIX_ONLY)})\b", line)
    ]
    assert offenders == []


def test_a_box_run_off_unix_says_why(monkeypatch, tmp_path):
    from meiosis_lab.errors import MeiosisError
    from meiosis_lab.grading import sandbox

    monkeypatch.setattr(sandbox, "os", types.SimpleNamespace(name="nt"))  # the sandbox's view only
    with pytest.raises(MeiosisError, match="needs Linux or macOS"):
        sandbox.run(str(tmp_path), "{}", "rotations", 1, ["rotx"], "bwrap", None, "t")
    assert list(tmp_path.iterdir()) == []  # nothing was prepared
