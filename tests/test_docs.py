"""The instructor's guide, the parts list and the requirements table cannot drift from the kit."""

import csv
import os
import pathlib
import re

import pytest

from meiosis_lab.grading import CHECKS
from meiosis_lab.grading.merge import check_cells

ROOT = pathlib.Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
GUIDE = (DOCS / "instructor_guide.md").read_text(encoding="utf-8")
TABLE = (DOCS / "requirements.md").read_text(encoding="utf-8")
BUDGET = 1000.0  # [USD] report 4.3.1
TEAM_BUDGET = 800.0  # [USD] report 4.3.1.a
REPORT_NAME = "000_cff87456bf6ad7d5.txt"


def _parts():
    with open(DOCS / "hardware.csv", newline="", encoding="utf-8") as stream:
        return list(csv.DictReader(stream))


def _report():
    """The design report's text, if this checkout can see it (``$MEIOSIS_REPORT`` or beside it)."""
    for path in (
        os.environ.get("MEIOSIS_REPORT"),
        DOCS / "design_report.txt",
        ROOT.parent / "shared" / "seed" / REPORT_NAME,
    ):
        if path and pathlib.Path(path).is_file():
            return pathlib.Path(path).read_text(encoding="utf-8")
    pytest.skip("the design report is not in this checkout (set MEIOSIS_REPORT to its text)")


def _words(text: str) -> str:
    """Letters and digits only, lower case, LaTeX dropped: how two quotations are compared."""
    text = text.replace("\\pm", "").replace("^\\circ", "").replace("\\$", "")
    return re.sub(r"[^a-z0-9]", "", text.lower())


def _rows():
    """``{requirement: (text, lab, test, note)}`` of the requirements table."""
    rows = {}
    for line in TABLE.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 5 and re.fullmatch(r"4\.[34]\.\d+(\.[a-z])?", cells[0]):
            rows[cells[0]] = tuple(cells[1:])
    return rows


def test_hardware_total_is_within_the_budget():
    parts = _parts()
    assert parts and all(int(p["quantity"]) > 0 and float(p["unit_price_usd"]) > 0 for p in parts)
    total = round(sum(int(p["quantity"]) * float(p["unit_price_usd"]) for p in parts), 2)
    stated = re.findall(r"\*\*Total: \$([\d,]+\.\d\d)\*\*", GUIDE)
    assert [float(s.replace(",", "")) for s in stated] == [total]
    assert total <= TEAM_BUDGET <= BUDGET
    assert f"${BUDGET - total:.2f}" in GUIDE  # the margin the guide states


def test_the_guides_parts_table_is_the_csv():
    rows = re.findall(r"^\| (.+?) \| (\d+) \| ([\d.]+) \| ([\d.]+) \| (.+?) \|$", GUIDE, re.M)
    expected = [
        (
            p["item"],
            p["quantity"],
            p["unit_price_usd"],
            f"{int(p['quantity']) * float(p['unit_price_usd']):.2f}",
            p["supplier"],
        )
        for p in _parts()
    ]
    assert rows == expected
    servos = next(p for p in _parts() if "AX-12A" in p["item"])
    assert int(servos["quantity"]) == 7  # six joints and the gripper, as the wiring diagram shows
    assert all(f"ID {i}" in GUIDE for i in range(1, 8))


def test_every_shall_of_the_report_is_in_the_table():
    report, rows = _report(), _rows()
    numbered = re.findall(r"^(4\.[34]\.\d+(?:\.[a-z])?) (.*shall.*)$", report, re.M)
    assert len(numbered) >= 25
    assert sorted(rows) == sorted(n for n, _ in numbered), (
        "the table lists exactly the report's numbered shalls"
    )
    for number, text in numbered:
        assert _words(text) in _words(rows[number][0]), f"{number} is not quoted as the report says it"
    everything = _words(" ".join(r[0] for r in rows.values()))
    for bullet in re.findall(r"^- (.*shall.*)$", report, re.M):  # section 2 repeats the main ones
        assert _words(bullet) in everything, bullet


def test_every_lab_and_test_named_in_the_table_exists():
    named = 0
    for number, (_, lab, test, _) in _rows().items():
        assert test != "—", f"{number} names no test"
        for reference in re.findall(r"`([^`]+)`", lab + " " + test):
            path, _, function = reference.partition("::")
            assert (ROOT / path).is_file(), f"{number}: {path} does not exist"
            if function:
                source = (ROOT / path).read_text(encoding="utf-8")
                assert re.search(rf"^def {re.escape(function)}\(", source, re.M), f"{number}: {reference}"
            named += 1
    assert named >= 40


def test_the_guide_lists_every_assignment_with_its_points():
    for path in sorted((ROOT / "assignments").glob("*.ipynb")):
        import nbformat

        checks = check_cells(nbformat.read(str(path), as_version=4))
        points = sum(CHECKS[name].points for _, name in checks)
        names = ", ".join(f"`{name}`" for _, name in checks)
        assert f"| `assignments/{path.name}` |" in GUIDE
        assert re.search(
            rf"`assignments/{re.escape(path.name)}` \| .* \| {re.escape(names)} \| {points} \|", GUIDE
        )


def test_the_guide_has_its_diagrams_and_links():
    grading = (DOCS / "grading.md").read_text()
    assert GUIDE.count("```mermaid") + grading.count("```mermaid") >= 3  # grading flow, wiring, software
    assert "meiosis-lab grade submissions/ --assignment rotations --out grades.csv" in GUIDE
    for link in re.findall(r"\]\(([^)#:]+)\)", GUIDE):
        assert (DOCS / link).exists(), link


def test_the_kit_is_open_source_under_mit():
    assert (ROOT / "LICENSE").read_text().startswith("MIT License")
    assert 'license = "MIT"' in (ROOT / "pyproject.toml").read_text()  # SPDX expression (PEP 639)


# The teacher's part of the guide (sections 8-14): lesson plans, schedules, safety, troubleshooting,
# numbering and glossary, kept from drifting from the labs and the kit.

NEW_LABS = [
    "00a_python_and_jupyter",
    "00b_teach_pendant",
    "01a_angles_and_two_link_arm",
    "03a_reaching_a_point",
    "13a_challenges",
]  # the course's fixed names, planned before they land
FIELDS = [
    "Track",
    "Prerequisites",
    "Periods",
    "Objectives",
    "Materials",
    "Vocabulary",
    "Misconceptions",
    "Discussion",
    "Exit ticket",
    "Answer key",
]


def _section(title: str) -> str:
    """The text of the guide's ``## N. title`` section, up to the next ``## `` heading."""
    match = re.search(rf"^## \d+\. {re.escape(title)}\n(.*?)(?=^## |\Z)", GUIDE, re.M | re.S)
    assert match, f"the guide has no section {title!r}"
    return match.group(1)


def _plans() -> dict:
    """``{lab stem: text}`` of every ``### Lab .. (`notebooks/<stem>.ipynb`)`` plan."""
    text = _section("Lesson plans")
    found = re.findall(
        r"^### Lab (\w+) — .*?\(`notebooks/(\w+)\.ipynb`\)\n(.*?)(?=^### |\Z)", text, re.M | re.S
    )
    plans = {}
    for lab, stem, body in found:
        assert stem.startswith(lab + "_"), (lab, stem)
        assert stem not in plans, f"two plans for {stem}"
        plans[stem] = body
    return plans


def _field(body: str, name: str) -> str:
    match = re.search(rf"\*\*{name}:\*\* (.*?)(?=\*\*\w[\w ]*:\*\*|\n- |\Z)", body, re.S)
    assert match, name
    return match.group(1).strip()


def _glossary() -> dict:
    return {
        term.lower(): text
        for term, text in re.findall(r"^- \*\*(.+?)\*\*: (.+)$", _section("Glossary"), re.M)
    }


def _table(text: str) -> list:
    return [
        [c.strip() for c in line.strip().strip("|").split("|")]
        for line in text.splitlines()
        if line.startswith("| ") and not line.startswith("|---")
    ][1:]


def test_the_guide_has_a_lesson_plan_for_every_lab():
    import nbformat

    plans = _plans()
    labs = {p.stem for p in (ROOT / "notebooks").glob("*.ipynb")} | set(NEW_LABS)
    assert set(plans) == labs
    for stem, body in plans.items():
        for name in FIELDS:
            assert _field(body, name), f"{stem}: no {name}"
        assert f"`instructor/answer_keys/{stem}.ipynb`" in _field(body, "Answer key"), stem
        for path in re.findall(r"`((?:assignments|instructor/solutions)/[\w.]+)`", body):
            assert (ROOT / path).is_file(), f"{stem}: {path}"
        lab = ROOT / "notebooks" / f"{stem}.ipynb"
        if lab.exists():  # the lab's own top cell and the plan agree on its class time
            top = nbformat.read(str(lab), as_version=4).cells[0].source
            stated = re.search(r"\*\*Class time:\*\*\s*(\d+)", top)
            if stated:
                assert stated.group(1) in re.findall(r"\d+", _field(body, "Periods")), stem


def test_every_vocabulary_word_is_in_the_glossary():
    glossary = _glossary()
    assert len(glossary) >= 60
    for stem, body in _plans().items():
        for word in _field(body, "Vocabulary").rstrip(".").split(", "):
            assert word.lower() in glossary, f"{stem}: {word!r} is not in the glossary"
    terms = list(glossary)
    assert terms == sorted(terms, key=str.lower), "the glossary is in alphabetical order"


def test_the_core_and_university_schedules_add_up_and_cover_the_labs():
    text = _section("The two tracks and the schedules")
    core, university = text.split("### University schedule")
    rows = _table(core.split("### Core schedule")[1])
    total = sum(int(r[0]) for r in rows)
    assert f"**Total: {total} periods.**" in core and 18 <= total <= 22
    scheduled = {r[1].split()[0] for r in rows}
    plans = _plans()
    core_labs = {
        stem.split("_")[0] for stem, body in plans.items() if _field(body, "Track").startswith("core")
    }
    assert scheduled == core_labs
    rows = _table(university)
    hours = sum(float(r[2]) for r in rows)
    assert f"**Total: {hours:g} hours.**" in university
    taught = set(re.findall(r"\b(\d\d)\b", " ".join(r[1] for r in rows)))
    assert taught == {f"{k:02d}" for k in range(14)}
    for graded in re.findall(r"`(assignments/[\w.]+)`", university):
        assert (ROOT / graded).is_file(), graded


def test_the_safety_page_covers_people_around_the_arm():
    text = _section("Safety around the arm").lower()
    for words in (
        "hands out of the workspace while torque is on",
        "pinch points",
        "belts",
        "gripper",
        "the power switch is the stop",
        "hot servos",
        "long hair",
        "switch the 12 v supply off",
    ):
        assert words in text, words


def _kit_source() -> str:
    """The package's source with adjacent string literals joined, so a message split over lines
    reads whole."""
    text = "\n".join(p.read_text(encoding="utf-8") for p in (ROOT / "meiosis_lab").rglob("*.py"))
    return re.sub(r"\"\s*\n\s*f?\"", "", text)


def test_every_message_the_troubleshooting_table_quotes_is_the_kits():
    import meiosis_lab.errors as errors
    import meiosis_lab.hardware as hardware

    source = _kit_source()
    rows = _table(_section("When something goes wrong").split("### A failure drill")[0])
    assert len(rows) >= 12
    for said, means, _ in rows:
        quoted = re.findall(r"`([^`]+)`", said)
        assert quoted, said
        for text in quoted:
            assert text in source, f"the kit no longer says {text!r}"
        for name in re.findall(r"`(\w+Error)`", means):
            assert hasattr(hardware, name) or hasattr(errors, name), name


def test_the_failure_drill_runs_and_prints_what_the_guide_shows(capsys):
    text = _section("When something goes wrong").split("### A failure drill")[1]
    code = re.search(r"```python\n(.*?)```", text, re.S).group(1)
    shown = re.search(r"It prints \(measured on the emulated bus\):\n\n```\n(.*?)```", text, re.S).group(1)
    printed = []
    for _ in range(2):  # a reply made late by a badly overloaded machine changes the story once; not twice
        exec(compile(code, "failure drill", "exec"), {})
        printed.append(capsys.readouterr().out)
        if printed[-1] == shown:
            break
    assert printed[-1] == shown, printed


def test_the_numbering_convention_is_stated_once():
    text = _section("Numbering: one convention")
    for words in (
        "Joints are numbered 1 to 6 in text",
        "`q[0]` to `q[5]`",
        "`T[row, col]`, both counted from 0",
    ):
        assert words in text


def test_the_stale_statements_stay_fixed():
    import nbformat

    assert "ends with a summary and exercises to try" not in GUIDE
    assert "meiosis-lab handout handout/" in GUIDE
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert "graded versions of labs 01-04" not in readme and "handout OUT/" in readme
    assert "still to come" not in TABLE
    lab = nbformat.read(str(ROOT / "notebooks" / "08_closed_loop_control.ipynb"), as_version=4)
    printed = "".join(o.get("text", "") for c in lab.cells if c.cell_type == "code" for o in c.outputs)
    feedforward = re.search(r"feedforward: max ([\d.]+) mm, ([\d.]+) deg; meets ±1 mm, ±5°: (\w+)", printed)
    assert feedforward, "lab 08 no longer prints the feedforward's check"
    mm, deg, meets = feedforward.groups()
    row = _rows()["4.3.3"][3]
    assert f"{mm} mm and {deg}°" in row and f'"meets ±1 mm, ±5°: {meets}"' in row
    assert ("not met" in row) == (meets == "False")
    assert f"within {mm} mm" in _plans()["08_closed_loop_control"]  # the lesson plan quotes it too
