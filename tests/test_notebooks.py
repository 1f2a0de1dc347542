"""The lab notebooks are committed clean: nbval runs them (``make test``); this checks their form.

Outputs are stored only in ``# NBVAL_CHECK_OUTPUT`` cells (small, deterministic text that nbval
compares), never images, and every lab has learning goals, a summary and at least one checked cell.
"""

import pathlib
import re

import nbformat
import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
NOTEBOOKS = (
    sorted((ROOT / "notebooks").glob("*.ipynb"))
    + sorted((ROOT / "assignments").glob("**/*.ipynb"))
    + sorted((ROOT / "instructor" / "answer_keys").glob("*.ipynb"))
)
CHECK = "# NBVAL_CHECK_OUTPUT"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: str(p.relative_to(ROOT)))
def test_outputs_only_in_check_cells(path):
    nb = nbformat.read(path, as_version=4)
    for index, cell in enumerate(nb.cells):
        if cell.cell_type != "code":
            continue
        if not cell.source.startswith(CHECK):
            assert not cell.outputs, f"{path.name} cell {index} has stored outputs; clear them"
            continue
        assert cell.outputs, f"{path.name} cell {index} is a check cell without its stored output"
        for output in cell.outputs:
            assert output.output_type == "stream", f"{path.name} cell {index}: only text is stored"
            assert "Error" not in output.text or "->" in output.text, f"{path.name} cell {index}"


@pytest.mark.parametrize("path", [p for p in NOTEBOOKS if p.parent.name == "notebooks"], ids=lambda p: p.name)
def test_lab_has_goals_summary_and_a_check(path):
    nb = nbformat.read(path, as_version=4)
    text = "\n".join(c.source for c in nb.cells if c.cell_type == "markdown")
    assert "Learning goals" in text and re.search(r"^## (<kbd>[^<]*</kbd> )?Summary", text, re.M), path.name
    assert any(c.source.startswith(CHECK) for c in nb.cells if c.cell_type == "code"), path.name


@pytest.mark.parametrize("path", [p for p in NOTEBOOKS if p.parent.name == "notebooks"], ids=lambda p: p.name)
def test_notebooks_import_only_the_public_api(path):
    nb = nbformat.read(path, as_version=4)
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        for line in cell.source.splitlines():
            words = line.split()
            if words[:1] in (["import"], ["from"]) and words[1].startswith("meiosis_lab"):
                module = words[1].rstrip(",")
                assert not any(part.startswith("_") for part in module.split(".")), f"{path.name}: {line}"
                assert module.split(".")[0] == "meiosis_lab", f"{path.name}: {line}"


# --- The two tracks, the lab-info top cell and exercises with hints and answer keys -----------------
# The shared conventions: the first cell of every lab is markdown tagged ``lab-info`` with the title,
# the track, the prerequisites and the class time; every ``## `` section carries the tag ``core`` or
# ``going-further`` and the same badge right after ``## ``; every exercise is a markdown cell tagged
# ``exercise`` that starts with ``**Exercise <lab id>.<n>**``, has a hint, and has its worked answer
# under the same heading in ``instructor/answer_keys/<lab stem>.ipynb``.

LABS = sorted((ROOT / "notebooks").glob("*.ipynb"))
KEYS = ROOT / "instructor" / "answer_keys"
BADGES = {"core": "<kbd>core</kbd>", "going-further": "<kbd>going further</kbd>"}
TRACKS = ("core and going further", "core", "going further")
EXERCISE = re.compile(r"\*\*Exercise (\w+)\.(\d+)\*\*")
HINT = re.compile(r"<details>\s*<summary>Hint</summary>.*\S.*</details>", re.S)


def _lab_id(path) -> str:
    return path.stem.split("_", 1)[0]


def _headings(source: str):
    """The lines of a markdown cell that start a heading, outside code fences."""
    fenced = False
    for number, line in enumerate(source.splitlines()):
        if line.lstrip().startswith("```"):
            fenced = not fenced
        elif not fenced and line.startswith("#"):
            yield number, line


def _exercises(nb):
    """(number, cell index, source) of each exercise cell, in order."""
    found = []
    for index, cell in enumerate(nb.cells):
        if cell.cell_type == "markdown" and "exercise" in cell.metadata.get("tags", []):
            match = EXERCISE.match(cell.source)
            found.append((match, index, cell.source))
    return found


@pytest.mark.parametrize("path", LABS, ids=lambda p: p.name)
def test_lab_opens_with_track_prerequisites_and_class_time(path):
    nb = nbformat.read(path, as_version=4)
    top = nb.cells[0]
    assert top.cell_type == "markdown" and "lab-info" in top.metadata.get("tags", []), (
        f"{path.name}: the first cell must be markdown tagged 'lab-info'"
    )
    assert re.match(rf"# Lab {re.escape(_lab_id(path))}\b", top.source), (
        f"{path.name}: the top cell starts with '# Lab {_lab_id(path)}: <title>'"
    )
    track = re.search(r"^\*\*Track:\*\*\s*(.+?)\s*$", top.source, re.M)
    assert track and track.group(1).rstrip(".") in TRACKS, (
        f"{path.name}: '**Track:**' must say one of {TRACKS}, found {track and track.group(1)!r}"
    )
    prerequisites = re.search(r"^\*\*Prerequisites:\*\*\s*(.*\S)", top.source, re.M)
    assert prerequisites and len(prerequisites.group(1).split()) >= 3, (
        f"{path.name}: '**Prerequisites:**' must say in words what comes before"
    )
    periods = re.search(
        r"^\*\*Class time:\*\*\s*(\d+(?:\.5)?|one|two|three|four|five|six) periods? "
        r"of 50 minutes",
        top.source,
        re.M,
    )
    assert periods, f"{path.name}: '**Class time:** N periods of 50 minutes' is missing"


@pytest.mark.parametrize("path", LABS, ids=lambda p: p.name)
def test_every_section_is_marked_core_or_going_further(path):
    nb = nbformat.read(path, as_version=4)
    for index, cell in enumerate(nb.cells):
        if cell.cell_type != "markdown":
            continue
        for number, line in _headings(cell.source):
            if not line.startswith("## "):
                continue
            assert number == 0, (
                f"{path.name} cell {index}: the section {line!r} starts inside a cell; "
                "split the cell so that each '## ' section starts its own"
            )
            tags = [tag for tag in BADGES if tag in cell.metadata.get("tags", [])]
            assert len(tags) == 1, (
                f"{path.name} cell {index}: {line!r} needs exactly one tag of {list(BADGES)}"
            )
            assert line.startswith(f"## {BADGES[tags[0]]} "), (
                f"{path.name} cell {index}: {line!r} is tagged {tags[0]!r}; its heading must start "
                f"'## {BADGES[tags[0]]} '"
            )


@pytest.mark.parametrize("path", LABS, ids=lambda p: p.name)
def test_every_exercise_has_a_hint_and_a_worked_answer(path):
    nb = nbformat.read(path, as_version=4)
    text = "\n".join(c.source for c in nb.cells if c.cell_type == "markdown")
    assert not re.search(r"^#+ .*(Try this|Your turn)", text, re.M), (
        f"{path.name}: old 'Try this' / 'Your turn' lists become exercise cells"
    )
    untagged = [
        i
        for i, c in enumerate(nb.cells)
        if c.cell_type == "markdown"
        and EXERCISE.match(c.source)
        and "exercise" not in c.metadata.get("tags", [])
    ]
    assert not untagged, f"{path.name} cells {untagged}: an exercise cell must be tagged 'exercise'"
    exercises = _exercises(nb)
    if re.match(r"\d\d_", path.name):
        assert exercises, f"{path.name}: every lab has at least one exercise"
    if not exercises:
        return
    key_path = KEYS / path.name
    assert key_path.exists(), f"{path.name}: its answer key {key_path.relative_to(ROOT)} is missing"
    key = nbformat.read(key_path, as_version=4)
    answers = {}
    for index, cell in enumerate(key.cells):
        match = EXERCISE.match(cell.source) if cell.cell_type == "markdown" else None
        if match:
            code = []
            for later in key.cells[index + 1 :]:
                if later.cell_type == "markdown" and EXERCISE.match(later.source):
                    break
                if later.cell_type == "code" and later.source.strip():
                    code.append(later.source)
            answers[match.group(0)] = code
    numbers = []
    for match, index, source in exercises:
        assert match and match.group(1) == _lab_id(path), (
            f"{path.name} cell {index}: an exercise starts '**Exercise {_lab_id(path)}.<n>**'"
        )
        numbers.append(int(match.group(2)))
        assert HINT.search(source), (
            f"{path.name} {match.group(0)}: the hint goes in <details><summary>Hint</summary> ... </details>"
        )
        assert answers.get(match.group(0)), (
            f"{path.name} {match.group(0)}: {key_path.name} has no worked answer (a markdown cell "
            "starting with the same bold label, then code cells that compute it)"
        )
    assert numbers == list(range(1, len(numbers) + 1)), f"{path.name}: exercises numbered {numbers}"
    orphans = set(answers) - {m.group(0) for m, _, _ in exercises}
    assert not orphans, f"{key_path.name}: answers {sorted(orphans)} have no exercise in the lab"


def test_answer_keys_are_collected_by_make_test():
    makefile = (ROOT / "Makefile").read_text()
    test_line = next(line for line in makefile.splitlines() if "pytest" in line and "nbval" in line)
    assert "instructor/answer_keys" in test_line, "make test must run the answer keys under nbval"
    for key in sorted(KEYS.glob("*.ipynb")):
        assert (ROOT / "notebooks" / key.name).exists(), f"{key.name} answers a lab that does not exist"
