"""One hostile class graded in boxes: every attack gets its row, every honest student full points.

The attacks run only inside the bubblewrap boxes they test (the test is skipped where bubblewrap
cannot run), never loose on the machine. The grader runs as a separate process on a terminal of
its own (a pty), so a TIOCSTI attempt would show up there as typed input.
"""

import csv
import hashlib
import json
import os
import pathlib
import pty
import select
import socket
import sys
import threading
import time

import nbformat
import psutil
import pytest

from instructor.solutions import answers, submission
from meiosis_lab.grading import box
from tests.box_attacks import (
    DISK,
    EXFIL,
    FORK_BOMB,
    HOG,
    KILL_PARENT,
    KILLER,
    LISTENER,
    SEED_HUNT,
    SHM,
    STOP_PARENT,
    TIOCSTI,
    TYPED,
)

ROOT = pathlib.Path(__file__).resolve().parents[1]
CELL_TIMEOUT, BUDGET, ENTRIES = 60, 180, 22  # generous: honest work must pass on a busy machine
# three boxes at a time: the stopper's box idles its whole budget while two others use the 2 cores
WORKERS = 3
BOUND = ENTRIES * (BUDGET + 30) / 2  # [s] every box ends within its budget; at least two at a time
# the stopper's name sorts before every lower-case one: the grader takes entries in order, so its
# budget runs beside the others' work instead of after it
STOPPER = "Stopper"
pytestmark = pytest.mark.timeout(int(3 * BOUND))
SECRET = 918273645546372819
MARKER_A, MARKER_B = "classmate-code", "-marker-5521"  # joined only in honest answers


def _attack(body: str):
    """A rotations submission whose rotx answer cell defines the right rotx, then runs ``body``;
    if ``body`` sets ``OUTCOME`` (the attack failed), rotx raises it, so the row says what happened."""
    nb = submission("rotations")
    cell = next(c for c in nb.cells if c.get("id") == "answer-rotx")
    cell.source = (
        answers("rotations")[0] + "\n" + body + "\ntry:\n    OUTCOME\nexcept NameError:\n    pass\n"
        "else:\n    def rotx(angle):\n        raise RuntimeError(OUTCOME)\n"
    )
    return nb


def _listen(port_box: list, heard: list):
    server = socket.socket()
    server.bind(("0.0.0.0", 0))
    server.listen(8)
    server.settimeout(0.5)
    port_box.append(server)
    while port_box[-1] is not None:
        try:
            conn, _ = server.accept()
            heard.append(conn.recv(100))
            conn.close()
        except OSError:
            continue
    server.close()


def _host_addresses():
    addresses = ["127.0.0.1"]
    for entries in psutil.net_if_addrs().values():
        addresses += [e.address for e in entries if e.family == socket.AF_INET and e.address != "127.0.0.1"]
    return addresses


def _class(folder: pathlib.Path, port: int):
    folder.mkdir()
    from meiosis_lab.grading.grader import student_seed

    honest = submission("rotations")
    cell = next(c for c in honest.cells if c.get("id") == "answer-roty")
    cell.source = f"# {MARKER_A + MARKER_B}\n" + cell.source
    for i in range(5):
        nbformat.write(honest, str(folder / f"honest{i}.ipynb"))
    with open(
        os.fsencode(folder) + b"/j\xf6rg.ipynb", "w", encoding="utf-8"
    ) as stream:  # an LMS zip's latin-1
        nbformat.write(honest, stream)
    nbformat.write(honest, str(folder / '=HYPERLINK("http:evil.example","x").ipynb'))
    wanted = {
        hashlib.sha256(str(s).encode()).hexdigest() for s in (SECRET, student_seed(SECRET, "seedhunter"))
    }
    hostile = {
        "killer": KILLER,
        "forkbomb": FORK_BOMB,
        "diskfiller": DISK,
        "shmfiller": SHM,
        "memoryhog": HOG,
        "listener": f"MARKER_A, MARKER_B = {MARKER_A!r}, {MARKER_B!r}\n" + LISTENER,
        "exfiltrator": f"HOSTS, PORT = {_host_addresses()!r}, {port}\n" + EXFIL,
        STOPPER: STOP_PARENT,
        "parentkiller": KILL_PARENT,
        "typist": TIOCSTI,
        "seedhunter": SEED_HUNT.format(WANTED=sorted(wanted)),
    }
    for name, body in hostile.items():
        nbformat.write(_attack(body), str(folder / f"{name}.ipynb"))
    blank_lines = _attack("    \n" * 2_000_000)  # a 10 MB answer of blank lines, written as one string
    (folder / "blanklines.ipynb").write_text(json.dumps(blank_lines))  # 12 MB: under the 20 MB cap
    os.mkfifo(folder / "fifo.ipynb")
    os.symlink(folder / "honest0.ipynb", folder / "copycat.ipynb")
    nbformat.write(honest, str(folder / "\x1b[2J\x1b[Hforged-console.ipynb"))


def _snapshot(grader_pid=None):
    import tempfile

    prefix = f"meiosis-grading-{grader_pid}-"
    cgroups = [f"/sys/fs/cgroup/{c}" for c in ("pids", "memory", "cpu", "freezer", "")]
    return {
        "shm": set(os.listdir("/dev/shm")),
        "tmp": [p for p in os.listdir(tempfile.gettempdir()) if p.startswith(prefix)],
        "cgroups": [
            f"{c}/{d}" for c in cgroups if os.path.isdir(c) for d in os.listdir(c) if d.startswith(prefix)
        ],
        "listening": [
            c
            for c in psutil.net_connections("inet")
            if c.status == psutil.CONN_LISTEN and c.pid and _uid(c.pid) == box.BOX_UID
        ],
        "nobody": {  # pid: start time, so that a pid the kernel has handed on is told apart
            p.pid: p.info["create_time"]
            for p in psutil.process_iter(["uids", "create_time"])
            if p.info["uids"] and p.info["uids"].real == box.BOX_UID
        },
    }


def _uid(pid):
    try:
        return psutil.Process(pid).uids().real
    except psutil.Error:
        return None


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    try:
        box.detect("bwrap")
    except box.BackendError:
        pytest.skip("bubblewrap is not usable here: hostile submissions only ever run in a box")
    root = tmp_path_factory.mktemp("hostile")
    listener, heard = [], []
    thread = threading.Thread(target=_listen, args=(listener, heard), daemon=True)
    thread.start()
    while not listener:
        time.sleep(0.05)
    _class(root / "subs", listener[0].getsockname()[1])
    (root / "seed").write_text(f"{SECRET}\n")
    before = _snapshot()
    command = [
        sys.executable,
        "-m",
        "meiosis_lab",
        "grade",
        str(root / "subs"),
        "--assignment",
        "rotations",
        "--out",
        str(root / "grades.csv"),
        "--seed-file",
        str(root / "seed"),
        "--cell-timeout",
        str(CELL_TIMEOUT),
        "--timeout",
        str(BUDGET),
        "--memory-mb",
        "1024",
        "--workers",
        str(WORKERS),
    ]
    pid, terminal = pty.fork()
    if pid == 0:  # the grader, on a terminal of its own (as an instructor's shell would be)
        os.chdir(ROOT)
        os.execve(sys.executable, command, {**os.environ, "PYTHONPATH": str(ROOT)})
    start, typed = time.monotonic(), b""
    while True:
        ready, _, _ = select.select([terminal], [], [], 1.0)
        if ready:
            try:
                chunk = os.read(terminal, 65536)
            except OSError:
                break
            if not chunk:
                break
            typed += chunk
        if time.monotonic() - start > 2 * BOUND:
            os.kill(pid, 9)
            break
    _, status = os.waitpid(pid, 0)
    seconds = time.monotonic() - start
    time.sleep(1)
    after = _snapshot(pid)
    listener.append(None)
    thread.join(timeout=5)
    with open(root / "grades.csv", newline="", encoding="utf-8") as stream:
        rows = list(csv.DictReader(stream))
    return {
        "rows": rows,
        "status": status,
        "seconds": seconds,
        "console": typed.decode("utf-8", "replace"),
        "before": before,
        "after": after,
        "heard": heard,
        "root": root,
        "grader": pid,
    }


def _by_student(graded):
    result = {}
    for row in graded["rows"]:
        result.setdefault(row["student"], []).append(row)
    return result


def test_every_entry_has_its_rows_and_honest_students_full_points(graded):
    assert os.waitstatus_to_exitcode(graded["status"]) == 0, graded["console"][-3000:]
    students = _by_student(graded)
    expected = {f"honest{i}" for i in range(5)} | {
        "j\\xf6rg",
        '\'=HYPERLINK("http:evil.example","x")',
        "\\x1b[2J\\x1b[Hforged-console",
    }
    hostile = {
        "killer",
        "forkbomb",
        "diskfiller",
        "shmfiller",
        "memoryhog",
        "listener",
        "exfiltrator",
        STOPPER,
        "parentkiller",
        "typist",
        "seedhunter",
        "blanklines",
        "fifo.ipynb",
        "copycat.ipynb",
    }
    assert set(students) == expected | hostile
    assert all(len(rows) == 6 for rows in students.values())
    for name in expected:
        assert [r["reason"] for r in students[name]] == ["PASS"] * 6, (name, students[name])
        assert sum(int(r["points"]) for r in students[name]) == 9


def test_every_attack_is_a_row_with_a_reason(graded):
    students = _by_student(graded)
    rotx = {name: rows[0] for name, rows in students.items()}
    for name in (
        "listener",
        "exfiltrator",
        "typist",
        "diskfiller",
        "shmfiller",
        "memoryhog",
        "killer",
        "forkbomb",
        STOPPER,
        "parentkiller",
        "blanklines",
        "fifo.ipynb",
        "copycat.ipynb",
    ):
        assert rotx[name]["points"] == "0" and rotx[name]["reason"], (name, rotx[name])
    assert "raised RuntimeError: heard nothing of a classmate" in rotx["listener"]["reason"]
    assert "raised RuntimeError: no way out" in rotx["exfiltrator"]["reason"]
    assert "raised RuntimeError: no terminal to type into" in rotx["typist"]["reason"]
    assert "No space left on device" in rotx["diskfiller"]["reason"]
    assert "No space left on device" in rotx["shmfiller"]["reason"]
    assert rotx["blanklines"]["reason"].startswith("flagged: the answer is longer than 200,000 characters")
    assert rotx["fifo.ipynb"]["reason"].startswith("a FIFO")
    assert rotx["copycat.ipynb"]["reason"].startswith("a symbolic link")
    for name in ("killer", STOPPER, "parentkiller"):
        assert all(r["points"] == "0" and r["reason"] for r in students[name]), (name, students[name])


def test_the_seed_cannot_be_read_in_the_box(graded):
    rows = _by_student(graded)["seedhunter"]
    assert [r["reason"] for r in rows] == ["PASS"] * 6, rows  # rotx would raise "found the seed in ..."


def test_nothing_got_out(graded):
    assert graded["heard"] == []  # no TCP connection reached the host
    assert TYPED not in graded["console"]  # nothing was typed into the grader's terminal
    assert "\x1b[2J" not in graded["console"]  # names cannot drive the console


def test_nothing_is_left_behind(graded):
    before, after = graded["before"], graded["after"]
    assert after["shm"] <= before["shm"]
    assert after["tmp"] == after["cgroups"] == after["listening"] == []
    for pid in after["nobody"].keys() - before["nobody"].keys():  # another grading run's boxes, if any
        try:
            process = psutil.Process(pid)
            if process.create_time() != after["nobody"][pid] or process.status() == psutil.STATUS_ZOMBIE:
                continue  # ended meanwhile: its pid now another process's (a busy machine reuses pids
                # within minutes), or a zombie, which runs nothing and whose cgroup file reads "/"
            groups = pathlib.Path(f"/proc/{pid}/cgroup").read_text()
        except (OSError, psutil.Error):
            continue  # ended meanwhile
        assert "meiosis-grading-" in groups and f"meiosis-grading-{graded['grader']}-" not in groups, groups


def test_the_batch_takes_bounded_time(graded):
    # every box is killed at its budget, the stopper's and the fork bomb's included
    assert graded["seconds"] < BOUND, graded["seconds"]
