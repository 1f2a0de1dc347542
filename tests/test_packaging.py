"""Packaging: the wheel carries the model and the course; a fresh ``pip install`` of it runs
``meiosis-lab lab`` with no checkout; the hardware package imports without termios (Windows);
the extras and the two pinned environments agree."""

import csv
import json
import os
import pathlib
import re
import signal
import subprocess
import sys
import zipfile

import nbformat
import pytest

from instructor.solutions import pristine, submission
from meiosis_lab.grading import box
from tests.test_course_copy import _free_port, _wait_for, save_through_server, start_lab

ROOT = pathlib.Path(__file__).resolve().parents[1]
TOOLS = (
    "pytest",
    "nbval",
    "hypothesis",
    "ikpy",
    "pin",
    "cmeel",
    "coal",
    "eigenpy",
    "jupyterhub",
    "playwright",
    "coverage",
    "pytest-xdist",
)


def _pins(name):
    lines = (ROOT / name).read_text().splitlines()
    return {
        re.sub(r"[-_.]+", "-", line.split("==")[0]).lower(): line.split("==")[1]
        for line in lines
        if "==" in line
    }


def test_classroom_environment_holds_no_test_tools_and_dev_adds_them():
    lab, dev = _pins("environment.txt"), _pins("environment-dev.txt")
    assert not [tool for tool in TOOLS if tool in lab]
    assert {"pytest", "nbval", "hypothesis", "ikpy", "pin", "jupyterhub", "playwright"} <= set(dev)
    assert not set(lab) & set(dev), "a package pinned twice"
    assert (ROOT / "environment-dev.txt").read_text().splitlines().count("-r environment.txt") == 1


def test_extras_bound_the_libraries_whose_internals_the_kit_uses_and_grading_has_its_tools():
    import tomllib

    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    extras = project["optional-dependencies"]
    every = [d for ds in extras.values() for d in ds]
    for name in ("meshcat", "dynamixel-sdk"):
        (spec,) = [d for d in every if d.startswith(name)]
        assert "<" in spec, spec
    grading = " ".join(extras["grading"])
    for need in ("pytest", "nbval", "nbformat", "meiosis-lab[lab]"):
        assert need in grading
    lab = _pins("environment.txt")
    for dependency in project["dependencies"] + extras["lab"] + extras["viz"] + extras["hardware"]:
        name = re.split(r"[<>=;\[ ]", dependency)[0].lower()
        assert name == "meiosis-lab" or name in lab or name == "tomli", (
            f"{name} is not pinned in environment.txt"
        )


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    out = tmp_path_factory.mktemp("dist")
    build = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-deps",
            "--no-build-isolation",
            "-w",
            str(out),
            str(ROOT),
        ],
        capture_output=True,
        text=True,
        cwd=out,
    )
    assert build.returncode == 0, build.stderr[-2000:]
    assert "SetuptoolsDeprecationWarning" not in build.stderr + build.stdout
    (path,) = out.glob("meiosis_lab-*.whl")
    return path


def test_wheel_carries_model_notebooks_and_assignments_but_not_the_instructors_files(wheel):
    names = zipfile.ZipFile(wheel).namelist()
    for part in ("notebooks", "assignments"):
        for path in (ROOT / part).glob("*.ipynb"):
            assert f"meiosis_lab/course/{part}/{path.name}" in names
    assert any(n.startswith("meiosis_lab/models/") and n.endswith(".xml") for n in names)
    assert not any(n.startswith(("instructor/", "tests/", "meiosis_lab/course/instructor")) for n in names)
    assert not any(".ipynb_checkpoints" in n for n in names)


TERMIOS_MISSING = """
import builtins, sys
real_import = builtins.__import__
def no_posix(name, *args, **kwargs):
    if name in ("termios", "tty", "fcntl", "pty"):
        raise ModuleNotFoundError(f"No module named {name!r}", name=name)
    return real_import(name, *args, **kwargs)
builtins.__import__ = no_posix
for name in ("termios", "tty", "fcntl", "pty"):
    sys.modules.pop(name, None)
import meiosis_lab.hardware as hw
import meiosis_lab.course, meiosis_lab.cli
rates = hw.bringup.scan_baudrates()
assert rates[0] == 1_000_000 and 57_600 in rates, rates
print("ok", rates)
"""


def test_hardware_imports_without_termios_as_on_windows():
    run = subprocess.run([sys.executable, "-c", TERMIOS_MISSING], capture_output=True, text=True, cwd=ROOT)
    assert run.returncode == 0, run.stderr[-2000:]
    assert run.stdout.startswith("ok")


def test_termios_is_imported_nowhere_at_module_level_but_in_the_pty_emulator():
    offenders = []
    for path in (ROOT / "meiosis_lab").rglob("*.py"):
        for line in path.read_text().splitlines():
            if re.match(r"(import|from) (termios|tty|fcntl|pty)\b", line):  # column 0: module level
                offenders.append(path.relative_to(ROOT).as_posix())
    assert set(offenders) <= {"meiosis_lab/hardware/emulator/pty_server.py"}, offenders


def test_port_messages_name_the_windows_and_macos_ports():
    from meiosis_lab.hardware.driver.port import open_hint

    text = open_hint("COM7", OSError("could not open port COM7: FileNotFoundError"))
    assert "COM3" in text and "/dev/tty.usbserial-" in text and "/dev/ttyUSB0" in text


@pytest.fixture(scope="module")
def fresh_install(wheel, tmp_path_factory):
    """A fresh venv with the pinned classroom set and the wheel (pip's cache makes it quick).

    The venv gets no pip of its own (ensurepip costs 5 to 20 s, and its bundled pip is older and
    slower): this run's pip installs into it, running under the venv's Python (``--python``)."""
    venv = tmp_path_factory.mktemp("venv") / "v"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    python = venv / "bin" / "python"
    _pip_install(python, "environment.txt", f"meiosis-lab[lab] @ {wheel.as_uri()}")
    return python


def _pip_install(python, pins: str, requirement: str):
    """This run's pip installs ``requirement`` into the venv of ``python``, pinned by ``pins``."""
    install = subprocess.run(
        [sys.executable, "-m", "pip", "--python", str(python), "install", "--no-compile", "-q"]
        + ["-c", str(ROOT / pins), requirement],
        capture_output=True,
        text=True,
    )
    assert install.returncode == 0, install.stderr[-3000:]


@pytest.mark.timeout(900)
def test_fresh_pip_install_opens_lab_00_with_no_checkout(fresh_install, tmp_path):
    port, token = _free_port(), "fresh"
    home = tmp_path / "home"
    home.mkdir()
    folder = home / "meiosis-lab"
    server = start_lab(str(fresh_install), folder, port, token, cwd=tmp_path)
    try:
        base = f"http://127.0.0.1:{port}"
        status, _model = _wait_for(f"{base}/api/contents/notebooks/00_welcome.ipynb?content=0", token, 120)
        assert status == 200
        assert (folder / "notebooks" / "00_welcome.ipynb").read_bytes() == (
            ROOT / "notebooks" / "00_welcome.ipynb"
        ).read_bytes()
        assert (folder / "assignments").is_dir()
        status, _lab_page = _wait_for(f"{base}/api/status", token)
        assert status == 200
        save_through_server(base, token, "notebooks/reopened.ipynb")
        assert "run this cell again" in (folder / "notebooks" / "reopened.ipynb").read_text()
        prefix = fresh_install.parent.parent
        settings = json.loads((prefix / "share/jupyter/lab/settings/overrides.json").read_text())
        assert settings["@jupyterlab/notebook-extension:tracker"]["autoStartDefaultKernel"] is True
        hook = json.loads((prefix / "etc/jupyter/jupyter_server_config.d/meiosis_lab.json").read_text())
        assert hook["FileContentsManager"]["pre_save_hook"] == "meiosis_lab.course.forget_live_views"
    finally:
        os.killpg(server.pid, signal.SIGTERM)
        server.wait(timeout=30)
    # the installed package finds the assignments for `meiosis-lab grade` from anywhere
    where = subprocess.run(
        [
            str(fresh_install),
            "-c",
            "from meiosis_lab.grading.command import find_assignment;print(find_assignment('rotations'))",
        ],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert where.returncode == 0, where.stderr[-2000:]
    assert "site-packages/meiosis_lab/course/assignments/rotations.ipynb" in where.stdout


@pytest.fixture(scope="module")
def grading_install(fresh_install, wheel):
    """The fresh venv after ``pip install "meiosis-lab[grading]"``: what a teacher adds to grade."""
    _pip_install(fresh_install, "environment-dev.txt", f"meiosis-lab[grading] @ {wheel.as_uri()}")
    return fresh_install


@pytest.mark.timeout(900)
def test_a_grading_install_grades_a_class_with_no_checkout(grading_install, tmp_path):
    """``pip install "meiosis-lab[grading]"``, then ``meiosis-lab grade`` from a folder with no
    checkout: the solved notebook earns every point, the blank one none, each in its own box."""
    try:
        box.detect("auto")
    except box.BackendError:
        pytest.skip("no box (bubblewrap, podman, docker) to grade in here")
    tools = subprocess.run(
        [str(grading_install), "-c", "import pytest, nbval, nbclient, psutil"], capture_output=True, text=True
    )
    assert tools.returncode == 0, tools.stderr[-2000:]
    subs = tmp_path / "subs"
    subs.mkdir()
    nbformat.write(submission("rotations"), str(subs / "solved.ipynb"))
    nbformat.write(pristine("rotations"), str(subs / "blank.ipynb"))
    (tmp_path / "seed").write_text("4242\n")
    command = grading_install.parent / "meiosis-lab"
    run = subprocess.run(
        [
            str(command),
            "grade",
            str(subs),
            "--assignment",
            "rotations",
            "--out",
            str(tmp_path / "grades.csv"),
            "--seed-file",
            str(tmp_path / "seed"),
            "--cell-timeout",
            "30",
            "--timeout",
            "300",
        ],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env={k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")},
    )
    assert run.returncode == 0, (run.stdout + run.stderr)[-3000:]
    with open(tmp_path / "grades.csv", newline="") as stream:
        rows = list(csv.DictReader(stream))
    points = {}
    for row in rows:
        points.setdefault(row["student"], []).append((int(row["points"]), int(row["max_points"])))
    assert set(points) == {"solved", "blank"}, points
    assert all(got == most > 0 for got, most in points["solved"]), rows
    assert all(got == 0 for got, _ in points["blank"]), rows


def test_a_missing_assignment_lists_every_one():
    from meiosis_lab.errors import MeiosisError
    from meiosis_lab.grading.command import find_assignment

    with pytest.raises(MeiosisError) as info:
        find_assignment("no_such_thing")
    for path in (ROOT / "assignments").glob("*.ipynb"):
        assert path.stem in str(info.value)


def test_binder_and_the_hub_image_install_the_classroom_set():
    requirements = (ROOT / "binder" / "requirements.txt").read_text()
    assert "-r ../environment.txt" in requirements
    post_build = (ROOT / "binder" / "postBuild").read_text()
    assert "pip install" in post_build and " ." in post_build
    assert os.access(ROOT / "binder" / "postBuild", os.X_OK)
    assert (ROOT / "binder" / "runtime.txt").read_text().strip().startswith("python-3.11")


def test_the_z2jh_config_copies_the_course_with_our_command_and_opens_lab_00():
    import yaml

    from meiosis_lab.cli import build_parser
    from meiosis_lab.course import FIRST_LAB

    values = yaml.safe_load((ROOT / "deploy" / "config.yaml").read_text())
    single = values["singleuser"]
    command = single["lifecycleHooks"]["postStart"]["exec"]["command"]
    assert command[0] == "meiosis-lab"
    args = build_parser().parse_args(command[1:])
    assert args.copy_only and args.folder == "/home/jovyan/meiosis-lab"
    assert single["defaultUrl"] == f"/lab/tree/meiosis-lab/{FIRST_LAB}"
    assert single["memory"]["limit"] and single["cpu"]["limit"]
