"""The command line: ``meiosis-lab`` (also ``python -m meiosis_lab``).

``demo`` writes MEIOSIS in simulation, ``lab`` opens the course in JupyterLab, ``grade`` grades a
folder of submissions, ``handout OUT/`` writes what students get, and ``hw scan | set-id |
calibrate | emulate`` bring up the real arm.
Each command lives in the module of its idea; this file only wires them to argparse.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from .errors import MeiosisError

__all__ = ["main", "build_parser"]

# command -> module that provides ``add_arguments(parser)`` and ``run(args) -> int``
COMMANDS = {
    "lab": ("meiosis_lab.course", "copy the course to a working folder and open lab 00 in JupyterLab"),
    "demo": ("meiosis_lab.demo", "write MEIOSIS in simulation; save a PNG and an HTML animation"),
    "grade": ("meiosis_lab.grading.command", "grade a folder of submitted notebooks with nbval"),
    "hw": ("meiosis_lab.hardware.command", "bring up the real arm: scan, set-id, calibrate, emulate"),
    "handout": ("meiosis_lab.handout", "write what students get (labs, assignments, the kit) into a folder"),
    "teach": ("meiosis_lab.viz.app", "the teach pendant as a web page (Voila) on 127.0.0.1"),
}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="meiosis-lab", description=__doc__.splitlines()[0])
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, (module, help_text) in COMMANDS.items():
        try:
            target = importlib.import_module(module)
        except ModuleNotFoundError as exc:
            if exc.name is None or not module.startswith(exc.name):
                raise  # a missing dependency inside an installed part is a real error
            continue  # that part of the kit is not installed in this version
        sub = commands.add_parser(name, help=help_text)
        target.add_arguments(sub)
        sub.set_defaults(run=target.run)
    return parser


def main(argv=None) -> int:
    """Run the command line; errors of the kit print one clear line and exit with status 2."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.run(args) or 0)
    except MeiosisError as exc:
        print(f"meiosis-lab {args.command}: {exc}", file=sys.stderr)
        return 2
