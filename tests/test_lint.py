"""``make test`` runs ruff (lint and format) and mypy before pytest (issue 11.6), with the versions
pinned in ``environment-dev.txt`` and the configuration in ``pyproject.toml``.

Make itself is asked (``make -n``, nothing runs) what ``make test`` would do, in which order.
"""

import pathlib
import shutil
import subprocess

import pytest
import tomllib

ROOT = pathlib.Path(__file__).resolve().parent.parent


@pytest.mark.skipif(shutil.which("make") is None, reason="make is not installed")
def test_make_test_runs_ruff_and_mypy_before_pytest():
    # -o: take the environment as made, so only the check and the test recipes are printed
    plan = subprocess.run(
        ["make", "-n", "-o", ".venv/.dev", "-o", ".venv/.lab", "test"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.splitlines()
    steps = [
        next((k for k, line in enumerate(plan) if word in line), None)
        for word in ("ruff check", "ruff format --check", "mypy", "pytest")
    ]
    assert None not in steps, plan
    assert steps == sorted(steps), f"ruff and mypy must run before pytest: {plan}"


def test_ruff_and_mypy_are_pinned_and_configured():
    pins = dict(
        line.split("==") for line in (ROOT / "environment-dev.txt").read_text().splitlines() if "==" in line
    )
    assert {"ruff", "mypy"} <= set(pins)
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())
    dev = " ".join(config["project"]["optional-dependencies"]["dev"])
    assert "ruff" in dev and "mypy" in dev
    ruff, mypy = config["tool"]["ruff"], config["tool"]["mypy"]
    assert ruff["line-length"] == 110 and {"E", "F", "W", "I", "B", "UP"} <= set(ruff["lint"]["select"])
    assert mypy["check_untyped_defs"] is True and mypy["files"] == ["meiosis_lab"]
    assert not mypy.get("ignore_missing_imports"), "only libraries without types are named, one by one"


def _make_test(tmp_path, fail: str) -> tuple[int, list[str]]:
    """``make test`` with a stand-in python that logs its arguments and fails the pytest runs whose
    arguments contain ``fail``: make's status and the logged runs."""
    log = tmp_path / "runs.log"
    python = tmp_path / "bin" / "python"
    python.parent.mkdir(parents=True)
    python.write_text(f'#!/bin/sh\necho "$*" >> {log}\ncase "$*" in *{fail}*) exit 1;; esac\n')
    python.chmod(0o755)
    done = subprocess.run(
        ["make", "-o", ".venv/.dev", "-o", ".venv/.lab", "-o", "check", f"BIN={python.parent}", "test"],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    return done.returncode, log.read_text().splitlines()


@pytest.mark.skipif(shutil.which("make") is None, reason="make is not installed")
def test_make_test_runs_the_parallel_set_then_the_serial_set_and_fails_if_either_fails(tmp_path):
    status, runs = _make_test(tmp_path, fail="never")
    assert status == 0 and len(runs) == 2, runs
    parallel, serial = (run.split() for run in runs)
    suite = ["-m", "pytest", "tests", "notebooks", "assignments", "instructor/answer_keys", "--nbval-lax"]
    for run in (parallel, serial):
        assert run[: len(suite)] == suite and "--durations=30" in run, run
    assert " -n 2 --dist loadfile -m not serial" in runs[0]  # a notebook's cells stay on one worker
    assert "-n" not in serial and serial[-2:] == ["-m", "serial"]
    for fail in ("not serial", "-m serial"):
        status, runs = _make_test(tmp_path / fail.replace(" ", "_"), fail=fail)
        assert status != 0 and len(runs) == 2, (fail, runs)  # both run, and make fails


def test_the_serial_set_names_files_and_tests_that_exist():
    from tests.conftest import SERIAL

    for entry in SERIAL:
        path, _, test = entry.partition("::")
        assert (ROOT / path).is_file(), entry
        assert not test or f"def {test}(" in (ROOT / path).read_text(), entry
