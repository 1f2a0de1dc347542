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
