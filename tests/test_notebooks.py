"""The lab notebooks are committed clean: nbval runs them (``make test``); this checks their form.

Outputs are stored only in ``# NBVAL_CHECK_OUTPUT`` cells (small, deterministic text that nbval
compares), never images, and every lab has learning goals, a summary and at least one checked cell.
"""

import pathlib
import re

import nbformat
import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb")) + sorted((ROOT / "assignments").glob("**/*.ipynb"))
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


@pytest.mark.parametrize("path", [p for p in NOTEBOOKS if p.parent.name == "notebooks"],
                         ids=lambda p: p.name)
def test_lab_has_goals_summary_and_a_check(path):
    nb = nbformat.read(path, as_version=4)
    text = "\n".join(c.source for c in nb.cells if c.cell_type == "markdown")
    assert "Learning goals" in text and re.search(r"^## (<kbd>[^<]*</kbd> )?Summary", text, re.M), path.name
    assert any(c.source.startswith(CHECK) for c in nb.cells if c.cell_type == "code"), path.name


@pytest.mark.parametrize("path", [p for p in NOTEBOOKS if p.parent.name == "notebooks"],
                         ids=lambda p: p.name)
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
