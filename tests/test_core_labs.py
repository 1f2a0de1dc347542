"""The new core-track labs (00a, 01a, 03a, 13a) follow the course's conventions.

Each lab's top cell (tag ``lab-info``) gives its title, track, prerequisites and class time; every
``## `` section carries the tag ``core`` or ``going-further`` and the matching badge; every
exercise (tag ``exercise``) is numbered in order, has a hint, and has a worked answer with an
``assert`` in ``instructor/answer_keys/<stem>.ipynb``; ``notebooks/README.md`` lists each lab with
its class time; and the notebooks are the ones ``instructor/core_labs`` builds, so the lab and its
key cannot drift apart. nbval runs the labs and the keys (``make test``).
"""

import copy
import importlib
import pathlib
import re

import nbformat
import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
LABS = {
    "00a": "00a_python_and_jupyter",
    "01a": "01a_angles_and_two_link_arm",
    "03a": "03a_reaching_a_point",
    "13a": "13a_challenges",
}
TRACKS = ("core", "going further", "core and going further")
BADGES = {"core": "core", "going-further": "going further"}
HINT = re.compile(r"<details><summary>Hint</summary>.+</details>", re.S)


def lab_problems(nb, lab_id: str) -> list:
    """Every way the lab ``nb`` breaks the conventions (empty if it follows them)."""
    problems = []
    top = nb.cells[0]
    if top.cell_type != "markdown" or "lab-info" not in top.metadata.get("tags", []):
        problems.append("the first cell is not a markdown cell tagged lab-info")
    if not top.source.startswith(f"# Lab {lab_id}: "):
        problems.append(f"the top cell does not start with '# Lab {lab_id}: '")
    track = re.search(r"^\*\*Track:\*\* (.+?)\s*$", top.source, re.M)
    if not track or track.group(1) not in TRACKS:
        problems.append(f"the top cell's track is not one of {TRACKS}")
    if not re.search(r"^\*\*Prerequisites:\*\* \S.{10,}", top.source, re.M):
        problems.append("the top cell states no prerequisites")
    if not re.search(r"^\*\*Class time:\*\* \d+ periods? of 50 minutes\s*$", top.source, re.M):
        problems.append("the top cell states no class time in 50-minute periods")
    for index, cell in enumerate(nb.cells):
        tags = cell.metadata.get("tags", [])
        if cell.cell_type == "markdown" and cell.source.startswith("## "):
            marks = [t for t in tags if t in BADGES]
            if len(marks) != 1:
                problems.append(f"cell {index}: a section needs exactly one of the tags {list(BADGES)}")
            elif not cell.source.startswith(f"## <kbd>{BADGES[marks[0]]}</kbd> "):
                problems.append(f"cell {index}: the heading lacks the badge <kbd>{BADGES[marks[0]]}</kbd>")
        is_exercise = cell.cell_type == "markdown" and cell.source.startswith("**Exercise")
        if is_exercise != ("exercise" in tags):
            problems.append(f"cell {index}: an exercise must start with **Exercise and be tagged exercise")
        if is_exercise and not HINT.search(cell.source):
            problems.append(f"cell {index}: the exercise has no <details><summary>Hint</summary> hint")
    numbers = exercises(nb)
    if numbers != [f"{lab_id}.{n}" for n in range(1, len(numbers) + 1)]:
        problems.append(f"the exercises are not numbered {lab_id}.1, {lab_id}.2, ...: {numbers}")
    if not numbers:
        problems.append("the lab has no exercises")
    return problems


def exercises(nb) -> list:
    """The exercise numbers of ``nb``, in order (``["01a.1", ...]``)."""
    found = [re.match(r"\*\*Exercise (\S+)\*\*", c.source) for c in nb.cells if c.cell_type == "markdown"]
    return [m.group(1) for m in found if m]


def key_problems(lab, key) -> list:
    """Exercises of ``lab`` without a worked, asserted answer in ``key``."""
    problems, cells = [], key.cells
    for number in exercises(lab):
        starts = [
            i
            for i, c in enumerate(cells)
            if c.cell_type == "markdown" and c.source.startswith(f"**Exercise {number}**")
        ]
        if len(starts) != 1:
            problems.append(f"exercise {number}: {len(starts)} answers in the key, not one")
            continue
        answer = []
        for cell in cells[starts[0] + 1 :]:
            if cell.cell_type != "code":
                break
            answer.append(cell.source)
        if not any(re.search(r"^\s*assert ", s, re.M) for s in answer):
            problems.append(f"exercise {number}: the key's answer has no code cell with an assert")
    return problems


def read(path):
    return nbformat.read(path, as_version=4)


@pytest.mark.parametrize("lab_id", LABS)
def test_lab_follows_the_conventions(lab_id):
    assert lab_problems(read(ROOT / "notebooks" / f"{LABS[lab_id]}.ipynb"), lab_id) == []


@pytest.mark.parametrize("lab_id", LABS)
def test_every_exercise_has_an_answer_in_the_key(lab_id):
    key_path = ROOT / "instructor" / "answer_keys" / f"{LABS[lab_id]}.ipynb"
    key = read(key_path)
    assert key_problems(read(ROOT / "notebooks" / f"{LABS[lab_id]}.ipynb"), key) == []
    assert not any(c.get("outputs") for c in key.cells if c.cell_type == "code"), key_path.name


@pytest.mark.parametrize("lab_id", LABS)
def test_readme_lists_the_lab_with_its_class_time(lab_id):
    readme = (ROOT / "notebooks" / "README.md").read_text()
    top = read(ROOT / "notebooks" / f"{LABS[lab_id]}.ipynb").cells[0].source
    periods = re.search(r"\*\*Class time:\*\* (\d+) periods?", top).group(1)
    row = [line for line in readme.splitlines() if f"({LABS[lab_id]}.ipynb)" in line]
    assert len(row) == 1, f"notebooks/README.md has {len(row)} rows for {LABS[lab_id]}"
    assert f"| {periods} period" in row[0], row[0]


@pytest.mark.parametrize("lab_id", LABS)
def test_notebooks_are_the_ones_the_sources_build(lab_id):
    """Edit ``instructor/core_labs/lab<id>.py`` and run ``python -m instructor.core_labs.build``."""
    module = importlib.import_module(f"instructor.core_labs.lab{lab_id}")
    for built, path in (
        (module.LAB, ROOT / "notebooks" / f"{module.STEM}.ipynb"),
        (module.KEY.cells, ROOT / "instructor" / "answer_keys" / f"{module.STEM}.ipynb"),
    ):
        stored = read(path).cells
        assert [(c.cell_type, c.source, c.metadata.get("tags")) for c in stored] == [
            (c.cell_type, c.source, c.metadata.get("tags")) for c in built
        ], path.name


def test_the_checks_find_broken_labs():
    """Each rule fails on a lab that breaks it (so the tests above can fail)."""
    lab = read(ROOT / "notebooks" / f"{LABS['01a']}.ipynb")
    key = read(ROOT / "instructor" / "answer_keys" / f"{LABS['01a']}.ipynb")
    sections = [i for i, c in enumerate(lab.cells) if c.source.startswith("## ")]
    tasks = [i for i, c in enumerate(lab.cells) if "exercise" in c.metadata.get("tags", [])]

    def broken(change):
        copied = copy.deepcopy(lab)
        change(copied.cells)
        return lab_problems(copied, "01a")

    assert broken(lambda cells: cells[0].metadata.update(tags=[]))
    assert broken(
        lambda cells: setattr(cells[0], "source", cells[0].source.replace("**Class time:**", "Time:"))
    )
    assert broken(
        lambda cells: setattr(
            cells[0], "source", cells[0].source.replace("**Track:** core", "**Track:** easy")
        )
    )
    assert broken(lambda cells: cells[sections[0]].metadata.update(tags=[]))
    assert broken(lambda cells: cells[sections[0]].metadata.update(tags=["going-further"]))
    assert broken(
        lambda cells: setattr(cells[tasks[0]], "source", cells[tasks[0]].source.split("<details>")[0])
    )
    assert broken(
        lambda cells: setattr(cells[tasks[1]], "source", cells[tasks[1]].source.replace("01a.2", "01a.7"))
    )
    assert broken(lambda cells: cells[tasks[0]].metadata.update(tags=[]))
    short_key = copy.deepcopy(key)
    short_key.cells = [c for c in short_key.cells if not c.source.startswith("**Exercise 01a.3**")]
    assert key_problems(lab, short_key) == ["exercise 01a.3: 0 answers in the key, not one"]
    no_assert = copy.deepcopy(key)
    for cell in no_assert.cells:
        if cell.cell_type == "code":
            cell.source = cell.source.replace("assert ", "# assert ")
    assert len(key_problems(lab, no_assert)) == len(exercises(lab))
