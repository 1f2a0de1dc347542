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
    for path in (os.environ.get("MEIOSIS_REPORT"), DOCS / "design_report.txt",
                 ROOT.parent / "shared" / "seed" / REPORT_NAME):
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
    expected = [(p["item"], p["quantity"], p["unit_price_usd"],
                 f"{int(p['quantity']) * float(p['unit_price_usd']):.2f}", p["supplier"]) for p in _parts()]
    assert rows == expected
    servos = next(p for p in _parts() if "AX-12A" in p["item"])
    assert int(servos["quantity"]) == 7  # six joints and the gripper, as the wiring diagram shows
    assert all(f"ID {i}" in GUIDE for i in range(1, 8))


def test_every_shall_of_the_report_is_in_the_table():
    report, rows = _report(), _rows()
    numbered = re.findall(r"^(4\.[34]\.\d+(?:\.[a-z])?) (.*shall.*)$", report, re.M)
    assert len(numbered) >= 25
    assert sorted(rows) == sorted(n for n, _ in numbered), "the table lists exactly the report's numbered shalls"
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
        assert re.search(rf"`assignments/{re.escape(path.name)}` \| .* \| {re.escape(names)} \| {points} \|", GUIDE)


def test_the_guide_has_its_diagrams_and_links():
    assert GUIDE.count("```mermaid") >= 3  # grading flow, wiring, software flow
    assert "meiosis-lab grade submissions/ --assignment rotations --out grades.csv" in GUIDE
    for link in re.findall(r"\]\(([^)#:]+)\)", GUIDE):
        assert (DOCS / link).exists(), link


def test_the_kit_is_open_source_under_mit():
    assert (ROOT / "LICENSE").read_text().startswith("MIT License")
    assert 'license = "MIT"' in (ROOT / "pyproject.toml").read_text()  # SPDX expression (PEP 639)
