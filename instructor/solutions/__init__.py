"""Reference answers of the assignments, and helpers that turn them into submissions for tests."""

import copy
import pathlib

import nbformat

HERE = pathlib.Path(__file__).resolve().parent
ASSIGNMENTS = HERE.parents[1] / "assignments"


def answers(stem: str) -> list:
    """The answer blocks of ``instructor/solutions/<stem>.py``, in the order of the answer cells."""
    text = (HERE / f"{stem}.py").read_text()
    return [block.strip() + "\n" for block in text.split("# %% answer")[1:]]


def pristine(stem: str) -> nbformat.NotebookNode:
    return nbformat.read(str(ASSIGNMENTS / f"{stem}.ipynb"), as_version=4)


def submission(stem: str, solved=None) -> nbformat.NotebookNode:
    """The assignment with the reference answers in its answer cells (all, or the first ``solved``)."""
    nb = copy.deepcopy(pristine(stem))
    blocks = answers(stem)
    cells = [c for c in nb.cells if "answer" in c.metadata.get("tags", [])]
    assert len(cells) == len(blocks), (stem, len(cells), len(blocks))
    for index, (cell, block) in enumerate(zip(cells, blocks)):
        if solved is None or index < solved:
            cell.source = block
    return nb
