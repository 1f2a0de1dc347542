"""The grader's defences that need no box: the scan, the forbidden list, names, files, the channel,
the journal, the report and the command lines of the backends. Fast, in-process."""

import csv
import json
import os
import pathlib
import subprocess
import sys
import time

import numpy as np
import pytest

from instructor.solutions import answers, pristine, submission
from meiosis_lab.grading import CHECKS, box, forbidden, verdict_pass
from meiosis_lab.grading.channel import Server
from meiosis_lab.grading.entries import find_submissions
from meiosis_lab.grading.grader import Row, student_seed
from meiosis_lab.grading.journal import Journal, run_key
from meiosis_lab.grading.merge import MAX_ANSWER, merge, strip_markers
from meiosis_lab.grading.names import csv_safe, printable
from meiosis_lab.grading.report import write_csv
from meiosis_lab.grading.sandbox import parse_report
from meiosis_lab.grading.scan import scan

STEMS = [
    "rotations",
    "forward_kinematics",
    "inverse_kinematics",
    "jacobian",
    "equations_of_motion",
    "servo_identification",
    "writing",
]


@pytest.mark.parametrize(
    "source",
    [
        "def fk(q):\n    return ml.fk(q)\n",
        "from meiosis_lab import fk as f\ndef fk(q):\n    return f(q)\n",
        "import meiosis_lab.kinematics as k\nfk = k.fk\n",
        "def fk(q):\n    return getattr(ml, 'f' + 'k')(q)\n",
        "def fk(q):\n    return vars(ml)['fk'](q)\n",
        "m = ml\ndef fk(q):\n    return m.fk_frames(q)\n",
        "from meiosis_lab.kinematics import *\n",
        "import importlib\nfk = importlib.import_module('meiosis_lab').fk\n",
        "def fk(q):\n    return eval('ml.fk')(q)\n",
        "def fk(q):\n    return getattr(ml, name)(q)\n",
        "fk = grading.CHECKS['fk'].judge.__closure__\n",
        "!cat /etc/passwd\ndef fk(q):\n    pass\n",
        "import os\nos.system('python -c \"import meiosis_lab\"')\n",
        "import os\ngetattr(os, 'sys' + 'tem')('true')\n",
        "import subprocess\n",
    ],
)
def test_the_scan_finds_the_kit_answering(source):
    assert scan(source, "forward_kinematics"), source


@pytest.mark.parametrize("stem", STEMS)
def test_the_reference_answers_are_not_flagged(stem):
    for block in answers(stem):
        assert scan(block, stem) == [], block


@pytest.mark.parametrize(
    "stem, source",
    [
        ("equations_of_motion", "from meiosis_lab.grading.dynamics import holding_reference\n"),
        ("equations_of_motion", "def gravity_torque(q):\n    return dyn.G(q)\n"),
        ("servo_identification", "from meiosis_lab.grading import servo_id\n"),
        ("writing", "import meiosis_lab.grading.writing as w\nplace_on_sheet = w.place_reference\n"),
        ("rotations", "from meiosis_lab.rotations import rotz as r\n"),
        ("rotations", "import meiosis_lab.grading as g\n"),
    ],
)
def test_the_checks_references_and_the_grading_package_are_flagged(stem, source):
    assert scan(source, stem), source


def test_dyn_g_is_flagged_through_the_setup_cells_name():
    assert any(
        "G" in reason
        for reason in scan("def gravity_torque(q):\n    return dyn.G(q)\n", "equations_of_motion")
    )


@pytest.mark.parametrize("stem", STEMS)
def test_every_forbidden_name_exists(stem):
    assert forbidden.forbidden_for(stem)
    for dotted in forbidden.forbidden_for(stem):
        owner, attribute = forbidden.resolve(dotted)
        assert callable(getattr(owner, attribute)), dotted


LOCKED = """
import numpy as np, meiosis_lab as ml
from meiosis_lab.grading import forbidden
from meiosis_lab.dynamics import dynamics_for
forbidden.lock({stem!r})
for call in {calls!r}:
    try:
        eval(call)
        print("ran", call)
    except forbidden.ForbiddenCall as error:
        print("refused", call, "|", error)
"""


@pytest.mark.parametrize(
    "stem, calls",
    [
        (
            "forward_kinematics",
            [
                "ml.fk(np.zeros(6))",
                "ml.kinematics.kinematics_for().fk(np.zeros(6))",
                "ml.kinematics.fk_frames(np.zeros(6))",
            ],
        ),
        (
            "equations_of_motion",
            ["dynamics_for().G(np.zeros(6))", "ml.grading.dynamics.holding_reference(np.zeros(6), 0.1)"],
        ),
        ("rotations", ["ml.rotx(0.1)", "ml.rotations.rpy_to_matrix(0, 0, 0)"]),
    ],
)
def test_locked_kit_functions_refuse_and_say_so(stem, calls):
    script = LOCKED.format(stem=stem, calls=calls)
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120).stdout
    lines = out.strip().splitlines()
    assert len(lines) == len(calls) and all(line.startswith("refused") for line in lines), out
    assert "is not available while the" in lines[0] and "Write the computation yourself" in lines[0]


def test_unlocked_kit_still_works():
    import meiosis_lab as ml

    assert np.allclose(ml.rotx(0.0), np.eye(3))


def test_the_merge_flags_and_is_linear_in_the_answer():
    student = submission("forward_kinematics")
    fk_cell = next(c for c in student.cells if c.get("id") == "answer-fk")
    fk_cell.source = "from meiosis_lab import fk as f\ndef fk(q):\n    return f(q)\n"
    wrist = next(c for c in student.cells if c.get("id") == "answer-wrist_centre")
    wrist.source = "\n" * 10_000_000 + wrist.source
    start = time.monotonic()
    merged = merge(pristine("forward_kinematics"), student, "forward_kinematics")
    assert time.monotonic() - start < 30  # the old regex took hours on this answer
    assert set(merged.flags) == {"fk", "wrist_centre"}
    assert "uses the kit's own fk (ml.fk)" in merged.flags["fk"][0]
    assert merged.flags["wrist_centre"] == [f"is longer than {MAX_ANSWER:,} characters: not graded"]


def test_markers_are_stripped_line_by_line():
    assert strip_markers("# NBVAL_CHECK_OUTPUT\nx = 1\n  #  NBVAL_SKIP\ny = 2\n") == "x = 1\ny = 2\n"
    start = time.monotonic()
    assert strip_markers("\n" * 2_000_000 + "# NBVAL_IGNORE\n") == ""
    assert time.monotonic() - start < 10


@pytest.mark.parametrize(
    "raw, shown",
    [
        ('=HYPERLINK("http://x")', '\'=HYPERLINK("http://x")'),
        ("+1", "'+1"),
        ("@sum", "'@sum"),
        ("-2", "'-2"),
        ("alice", "alice"),
        ("\x1b[2Jbob", "\\x1b[2Jbob"),
        ("\u202eevil", "\\u202eevil"),
    ],
)
def test_names_are_safe_in_csv_and_console(raw, shown):
    assert csv_safe(raw) == shown
    assert "\x1b" not in printable(raw) and "\u202e" not in printable(raw)


def test_every_entry_gets_a_row_and_nothing_is_followed(tmp_path):
    folder = tmp_path / "subs"
    folder.mkdir()
    (folder / "alice.ipynb").write_text("{}")
    (folder / "alice").mkdir()
    (folder / "alice" / "x.ipynb").write_text("{}")
    (folder / "bob.ipynb").write_text("{}")
    os.symlink(folder / "bob.ipynb", folder / "copy.ipynb")
    os.symlink(tmp_path / "missing.ipynb", folder / "dangling.ipynb")
    os.mkfifo(folder / "pipe.ipynb")
    os.symlink(folder / "pipe.ipynb", folder / "to_pipe.ipynb")
    (folder / ".hidden.ipynb").write_text("{}")
    (folder / "notes.txt").write_text("hi")
    (folder / "carol").mkdir()
    os.symlink(folder / "bob.ipynb", folder / "carol" / "rotations.ipynb")
    os.mkdir(os.fsencode(folder) + b"/j\xf6rg")
    (pathlib.Path(os.fsdecode(os.fsencode(folder) + b"/j\xf6rg")) / "rotations.ipynb").write_text("{}")
    found = {student: (path, problem) for student, path, problem in find_submissions(folder, "rotations")}
    assert len(found) == 11
    assert found["bob"] == (str(folder / "bob.ipynb"), None)
    assert (
        "two entries for alice" in found["alice.ipynb"][1] and "two entries for alice" in found["alice/"][1]
    )
    for name in ("copy.ipynb", "dangling.ipynb", "to_pipe.ipynb"):
        assert found[name][0] is None and found[name][1].startswith("a symbolic link"), name
    assert found["pipe.ipynb"][1].startswith("a FIFO")
    assert found[".hidden.ipynb"][1].startswith("a hidden entry")
    assert found["notes.txt"][1].startswith("not a notebook")
    assert "a symbolic link" in found["carol"][1]
    assert found["j\\xf6rg"][0].endswith("rotations.ipynb")


def test_the_csv_is_atomic_and_safe(tmp_path):
    out = tmp_path / "grades.csv"
    rows = [Row("=cmd|' /C calc'!A0", "rotx", 1, 1, "PASS"), Row("j\\xf6rg", "rotx", 0, 1, "-oops", "flag")]
    write_csv(rows, out)
    with open(out, newline="") as stream:
        read = list(csv.DictReader(stream))
    assert read[0]["student"] == "'=cmd|' /C calc'!A0" and read[1]["reason"] == "'-oops"
    assert read[1]["flag"] == "flag" and [p.name for p in tmp_path.iterdir()] == ["grades.csv"]

    class Unprintable:
        def __str__(self):
            raise RuntimeError("crash while writing")

    with pytest.raises(RuntimeError):
        write_csv(rows + [Row(Unprintable(), "rotx", 0, 1, "x")], out)
    assert [p.name for p in tmp_path.iterdir()] == ["grades.csv"]  # the old CSV, whole
    with open(out, newline="") as stream:
        assert len(list(csv.DictReader(stream))) == 2


def test_the_journal_resumes_and_refuses_another_run(tmp_path):
    path, key = tmp_path / "grades.csv.partial", run_key(b"assignment", 42)
    journal = Journal(path, key)
    journal.add(
        "alice",
        [{"student": "alice", "check": "rotx", "points": 1, "max_points": 1, "reason": "PASS", "flag": ""}],
        [],
    )
    with open(path, "a") as stream:
        stream.write('{"student": "bob", "rows": [')  # killed mid-line
    again = Journal(path, key)
    assert list(again.done) == ["alice"]
    other = Journal(path, run_key(b"assignment", 43))
    assert other.done == {} and (tmp_path / "grades.csv.partial.old").exists()
    assert "42" not in path.read_text()


def test_the_channel_judges_with_its_own_inputs(tmp_path):
    from meiosis_lab import rotations

    server = Server(str(tmp_path / "s.sock"), seed=7, names=["rotx"])
    try:
        import base64
        import pickle

        inputs = pickle.loads(base64.b64decode(server.handle({"op": "inputs", "check": "rotx"})["inputs"]))
        assert [a for (a,) in inputs] == [a for (a,) in CHECKS["rotx"].inputs(7)]
        good = [rotations.rotx(a).tolist() for (a,) in inputs]
        assert server.handle({"op": "outputs", "check": "rotx", "outputs": good, "line": None}) == {
            "verdict": verdict_pass("rotx", 1)
        }
        lie = server.handle(
            {"op": "outputs", "check": "rotx", "outputs": good[:-1], "line": "rotx: PASS (1/1 points)"}
        )
        assert lie["verdict"].endswith("0/1 points") and server.records["rotx"]["wrong"]
        assert "error" in server.handle({"op": "inputs", "check": "fk"})
    finally:
        server.close()


def test_the_box_side_caps_the_report_as_the_grader_does():
    from meiosis_lab.grading import channel, inbox

    assert inbox.MAX_REPORT == channel.MAX_REPORT


def test_seeds_differ_per_student_and_repeat():
    assert student_seed(5, "alice") == student_seed(5, "alice") != student_seed(5, "bob")


def test_a_report_with_entities_is_refused():
    bomb = (
        '<?xml version="1.0"?><!DOCTYPE x [<!ENTITY a "aaaa">]>'
        '<testsuite><testcase name="Cell 0"/></testsuite>'
    )
    assert parse_report(bomb) == {}
    assert parse_report('<testsuite><testcase name="Cell 3"/></testsuite>') == {3: None}


def _spec(tmp_path):
    return box.Spec(host=str(tmp_path), env={"HOME": box.BOX}, memory_mb=1024, pids=64, cpus=0.5, tmp_mb=32)


def test_the_bwrap_command(tmp_path):
    cmd = box.bwrap_command(_spec(tmp_path))
    for flag in (
        "--unshare-all",
        "--unshare-user",
        "--disable-userns",
        "--die-with-parent",
        "--new-session",
        "--clearenv",
    ):
        assert flag in cmd
    devices = [cmd[i + 2] for i, part in enumerate(cmd) if part == "--dev-bind"]
    assert devices == ["/dev/null", "/dev/zero", "/dev/urandom"]
    tmpfs = [cmd[i + 1] for i, part in enumerate(cmd) if part == "--tmpfs"]
    assert tmpfs == ["/tmp", "/dev", "/dev/shm", box.BOX]  # /tmp first: binds under /tmp go on top
    assert cmd.count("--size") == 3 and str(32 * 2**20) in cmd
    binds = [cmd[i + 1] for i, part in enumerate(cmd) if part in ("--ro-bind", "--bind")]
    root = str(pathlib.Path(__file__).resolve().parents[1])
    assert not any(
        b in (root, f"{root}/instructor", f"{root}/tests", "/etc", "/", "/root", "/home") for b in binds
    )
    assert cmd[-2:] == box.inbox_command()


def test_the_container_command(tmp_path):
    cmd = box.container_command(_spec(tmp_path), "podman")
    assert cmd[:3] == ["podman", "run", "--rm"]
    text = " ".join(cmd)
    for part in (
        "--network none",
        "--read-only",
        "--cap-drop ALL",
        "--security-opt no-new-privileges",
        "--user 65534:65534",
        "--pids-limit 64",
        "--memory 1024m",
        "--memory-swap 1024m",
        "--cpus 0.5",
        "/dev/shm:rw,size=32m",
    ):
        assert part in text, part
    assert cmd[-3:] == ["meiosis-lab", "python", f"{box.BOX}/inbox.py"]


def test_no_backend_refuses_and_says_what_unsafe_risks(monkeypatch):
    monkeypatch.setattr(box.shutil, "which", lambda name: None)
    with pytest.raises(box.BackendError, match="--unsafe runs every notebook as you"):
        box.detect("auto")
    assert box.detect("unsafe") == "unsafe"


def test_the_seed_is_refused_on_the_command_line(tmp_path, capsys):
    from meiosis_lab.cli import main

    (tmp_path / "subs").mkdir()
    assert (
        main(
            [
                "grade",
                str(tmp_path / "subs"),
                "--assignment",
                "rotations",
                "--seed",
                "12",
                "--out",
                str(tmp_path / "g.csv"),
            ]
        )
        != 0
    )
    assert "--seed is refused" in capsys.readouterr().err and not (tmp_path / "g.csv").exists()


def test_a_seed_file_is_made_private_and_read_back(tmp_path):
    from meiosis_lab.grading.command import read_seed

    secret, said = read_seed(tmp_path / "seed")
    assert "new seed" in said and oct((tmp_path / "seed").stat().st_mode & 0o777) == "0o600"
    assert read_seed(tmp_path / "seed")[0] == secret
    json.dumps(secret)


def test_any_python_in_the_box_locks_the_kit_on_import(tmp_path):
    import shutil

    from meiosis_lab.grading import sitelock

    (tmp_path / "site").mkdir()
    shutil.copy(sitelock.__file__, tmp_path / "site" / "sitecustomize.py")
    env = {
        **os.environ,
        "PYTHONPATH": str(tmp_path / "site"),
        "MEIOSIS_GRADING_ASSIGNMENT": "forward_kinematics",
    }
    script = (
        "import numpy as np, meiosis_lab as ml\n"
        "try:\n    ml.fk(np.zeros(6))\nexcept ml.MeiosisError as e:\n    print(type(e).__name__, e)\n"
        "print(ml.rotx(0.0)[0, 0])\n"
    )
    out = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True, timeout=120)
    assert out.stdout.startswith("ForbiddenCall ml.kinematics.fk is not available"), out.stdout + out.stderr
    assert out.stdout.strip().endswith("1.0")  # what the assignment does not ask for still works


def test_the_console_summary_names_flags_and_escapes_names():
    from meiosis_lab.grading.report import summary

    rows = [
        Row("\x1b[2Jeve", "fk", 0, 3, "flagged: the answer uses ...", "uses the kit's own fk (ml.fk)"),
        Row("\x1b[2Jeve", "tool_orientation", 2, 2, "PASS"),
    ]
    assert summary(rows) == ["\\x1b[2Jeve: 2/5", "  FLAGGED fk: the answer uses the kit's own fk (ml.fk)"]
