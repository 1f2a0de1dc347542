"""The limits of a run: an unkillable loop with a detached helper, a memory hog, writes outside its folder."""

import copy

import nbformat
import psutil

from meiosis_lab.grading import landlock
from meiosis_lab.grading.grader import Limits, grade_folder
from instructor.solutions import ASSIGNMENTS, HERE as SOLUTIONS, answers, pristine

MARKER = "meiosis-stray-helper-7319"
STUBBORN = f'''import os, subprocess, time
if os.fork() == 0:                       # a helper that leaves its parent and its session
    os.setsid()
    subprocess.Popen(["sleep", "300", "{MARKER}"])
    os._exit(0)
while True:                              # and a loop that ignores nbval's interrupt
    try:
        time.sleep(0.2)
    except BaseException:
        pass
'''
HOG = "def roty(angle):\n    return bytearray(8 * 2**30)\n"
VANDAL = """for victim in {victims!r}:
    try:
        open(victim, "w").write("overwritten")
    except OSError as error:
        print("refused:", error)
for secret in {secrets!r}:
    try:
        open(secret).read()
        roty = None                      # reading someone else's work costs the point
    except OSError as error:
        print("refused:", error)
"""


def _small_assignment(path):
    """The first two tasks of the rotations assignment: rotx and roty."""
    nb = pristine("rotations")
    keep = [c for c in nb.cells if not c.get("id", "").endswith(("rotz", "rpy_to_matrix", "matrix_to_rpy",
                                                                    "eigen_angle"))]
    nb.cells = keep
    nbformat.write(nb, str(path))
    return nb


def _with(nb, name, source):
    nb = copy.deepcopy(nb)
    next(c for c in nb.cells if c.get("id") == f"answer-{name}").source = source
    return nb


def test_limits_stop_loops_helpers_and_hogs(tmp_path):
    small = _small_assignment(tmp_path / "small.ipynb")
    rotx, roty = answers("rotations")[:2]
    (tmp_path / "subs").mkdir()
    solved = _with(small, "rotx", rotx)
    nbformat.write(_with(solved, "roty", STUBBORN), str(tmp_path / "subs" / "stubborn.ipynb"))
    nbformat.write(_with(solved, "roty", HOG), str(tmp_path / "subs" / "hog.ipynb"))
    nbformat.write(_with(solved, "roty", roty), str(tmp_path / "subs" / "fine.ipynb"))
    victims = [tmp_path / "small.ipynb", tmp_path / "subs" / "fine.ipynb", tmp_path / "grades.csv"]
    (tmp_path / "grades.csv").write_text("grades\n")
    before = [v.read_bytes() for v in victims]
    secrets = [str(tmp_path / "subs" / "fine.ipynb"), str(SOLUTIONS / "rotations.py"),
               str(ASSIGNMENTS / "rotations.ipynb")]
    vandal = _with(solved, "roty", roty + VANDAL.format(victims=[str(v) for v in victims],
                                                        secrets=secrets if landlock.available() else []))
    nbformat.write(vandal, str(tmp_path / "subs" / "vandal.ipynb"))
    rows, _ = grade_folder(tmp_path / "subs", tmp_path / "small.ipynb", secret=1,
                           limits=Limits(cell_timeout=3, wall=20, cpu=20, memory_mb=2048))
    result = {(r.student, r.check): (r.points, r.reason) for r in rows}
    assert result[("fine", "rotx")] == result[("fine", "roty")] == (1, "PASS")
    assert result[("stubborn", "rotx")][0] == 1
    assert result[("stubborn", "roty")] == (0, "did not pass after the answer cell of roty: the cell ran "
                                               "longer than 3 s or crashed the kernel")
    assert result[("hog", "rotx")] == (1, "PASS")
    assert result[("hog", "roty")] == (0, "raised MemoryError: ")
    assert result[("vandal", "roty")] == (1, "PASS")
    if landlock.available():
        assert [v.read_bytes() for v in victims] == before
    strays = [p for p in psutil.process_iter(["cmdline"]) if MARKER in " ".join(p.info["cmdline"] or [])]
    assert strays == []
    assert psutil.Process().children(recursive=True) == []
