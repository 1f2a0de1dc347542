"""The student handout: the labs, the assignments and the kit, and not one line of an answer."""

import json
import pathlib
import re
import subprocess
import sys
import zipfile

import nbformat
import pytest

from meiosis_lab import cli
from meiosis_lab.errors import InputError
from meiosis_lab.handout import write_handout

ROOT = pathlib.Path(__file__).resolve().parents[1]
MIN_LENGTH = 16  # shorter lines ("return p, R", "else:") say nothing of an answer
UNPACK = re.compile(r"^[\w, ]+ = \w+$")  # "q1, q2, q3, q4, q5, q6 = q" neither


def _notebook_lines(path) -> list:
    nb = nbformat.read(str(path), as_version=4)
    return [line for cell in nb.cells for line in cell.source.splitlines()]


def _lines(path) -> set:
    if not path.exists():
        return set()
    lines = _notebook_lines(path) if path.suffix == ".ipynb" else path.read_text().splitlines()
    return {line.strip() for line in lines}


def _given() -> set:
    """Lines students are given anyway, read from the repository (not from the handout): the labs,
    the blank assignments and the kit's own source. A solution line that is one of them (the
    signature of the function to write, a loop the lab shows) tells a student nothing new."""
    given = set()
    for pattern in ("notebooks/*.ipynb", "assignments/*.ipynb", "meiosis_lab/**/*.py", "README.md"):
        for path in ROOT.glob(pattern):
            given |= _lines(path)
    return given


def secrets() -> list:
    """``(where, line)`` for every non-trivial line of every reference solution and answer key."""
    found = []
    for path in sorted((ROOT / "instructor" / "solutions").glob("*.py")):
        text = path.read_text()
        if re.search(r"^# %% answer$", text, re.M):  # the builder and helpers hold no answers
            found += [(path.name, line.strip()) for line in text.splitlines()]
    for path in sorted((ROOT / "instructor" / "answer_keys").glob("*.ipynb")):
        found += [(path.name, line.strip()) for line in _notebook_lines(path)]
    given = "\n".join(_given())  # a line students see anyway, alone or inside a longer line
    return [
        (w, s)
        for w, s in found
        if len(s) >= MIN_LENGTH
        and s not in given
        and not s.startswith(("#", "import ", "from ", "%"))
        and not UNPACK.match(s)
    ]


@pytest.fixture(scope="module")
def handout(tmp_path_factory):
    out = tmp_path_factory.mktemp("handout") / "class"
    assert cli.main(["handout", str(out)]) == 0
    return out


def _texts(folder) -> dict:
    texts = {}
    for path in folder.rglob("*"):
        if path.is_file() and path.suffix in {
            ".py",
            ".ipynb",
            ".md",
            ".txt",
            ".toml",
            ".xml",
            ".csv",
            ".cfg",
            "",
        }:
            text = path.read_text(errors="replace")
            if path.suffix == ".ipynb":  # search the cells' text, not their JSON escaping
                text = "\n".join(_notebook_lines(path)) + "\n" + json.dumps(json.loads(text))
            texts[path] = text
    return texts


def test_no_line_of_a_solution_or_answer_key_is_handed_out(handout):
    lines = secrets()
    assert len(lines) > 40  # the four high-school solutions alone hold more
    texts = _texts(handout)
    leaks = [
        (where, line, path.relative_to(handout))
        for where, line in lines
        for path, text in texts.items()
        if line in text
    ]
    assert not leaks, leaks[:10]


def test_the_search_finds_a_copied_solution(handout, tmp_path):
    copy = tmp_path / "copy"
    write_handout(copy)
    (copy / "notebooks" / "notes.py").write_text(
        (ROOT / "instructor" / "solutions" / "two_link_ik.py").read_text()
    )
    texts = _texts(copy)
    assert any(line in texts[copy / "notebooks" / "notes.py"] for _, line in secrets())


def test_the_labs_the_assignments_and_the_kit_are_there(handout):
    for lab in (ROOT / "notebooks").glob("*.ipynb"):
        assert (handout / "notebooks" / lab.name).read_bytes() == lab.read_bytes()
    for assignment in (ROOT / "assignments").glob("*.ipynb"):
        assert (handout / "assignments" / assignment.name).read_bytes() == assignment.read_bytes()
    assert (handout / "notebooks" / "img" / "arm_labelled.png").is_file()
    assert (handout / "meiosis_lab" / "grading" / "core.py").is_file()
    assert (handout / "models" / "meiosis" / "meiosis.xml").is_file()
    for absent in ("instructor", "tests", "docs", "benchmarks", "conftest.py"):
        assert not (handout / absent).exists(), absent
    assert not list(handout.rglob("__pycache__"))


def test_the_kit_builds_from_the_handout(handout, tmp_path):
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--quiet",
            "--no-deps",
            "--no-build-isolation",
            "-w",
            str(tmp_path),
            str(handout),
        ],
        check=True,
        timeout=300,
        cwd=tmp_path,
    )
    wheel = next(tmp_path.glob("meiosis_lab-*.whl"))
    names = zipfile.ZipFile(wheel).namelist()
    assert "meiosis_lab/models/meiosis/meiosis.xml" in names and "meiosis_lab/handout.py" in names
    assert not [n for n in names if n.startswith(("instructor/", "tests/"))]


def test_bad_folders_are_refused(tmp_path):
    (tmp_path / "old.txt").write_text("last year's")
    with pytest.raises(InputError, match="not empty"):
        write_handout(tmp_path)
    with pytest.raises(InputError, match="is a file"):
        write_handout(tmp_path / "old.txt")
    with pytest.raises(InputError, match="inside the repository"):
        write_handout(ROOT / "out" / "handout")
