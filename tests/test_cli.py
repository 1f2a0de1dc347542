import subprocess
import sys

import pytest

from meiosis_lab.cli import build_parser


def test_help_lists_the_commands():
    out = subprocess.run([sys.executable, "-m", "meiosis_lab", "--help"], capture_output=True, text=True)
    assert out.returncode == 0 and "lab" in out.stdout


def test_unknown_command_exits_with_usage():
    with pytest.raises(SystemExit):
        build_parser().parse_args(["fly"])
