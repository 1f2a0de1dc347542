"""Write the core labs and their answer keys, storing only the output of check cells.

Run from the repository's root: ``MUJOCO_GL=egl .venv/bin/python -m instructor.core_labs.build``
(optionally with lab stems, e.g. ``01a_angles_and_two_link_arm``). Each lab is executed once
with nbclient; the text printed by its ``# NBVAL_CHECK_OUTPUT`` cells is kept (nbval compares
it in CI), every other output is cleared. Answer keys are written without outputs.
"""

from __future__ import annotations

import importlib
import pathlib
import sys

import nbformat
import nbformat.v4 as nbf

from .cells import CHECK

ROOT = pathlib.Path(__file__).resolve().parents[2]
LABS = ("lab00a", "lab01a", "lab03a", "lab13a")
METADATA = {"kernelspec": {"display_name": "Python 3", "language": "python", "name": "python3"},
            "language_info": {"name": "python"}}


def notebook(cells, name: str):
    """A notebook of ``cells`` with the kit's kernel metadata and stable cell ids, validated."""
    for index, cell in enumerate(cells):
        cell.id = f"{name}-{index:02d}"  # the same ids on every build: no noise in the diffs
    nb = nbf.new_notebook(cells=cells, metadata=METADATA)
    nbformat.validate(nb)
    return nb


def keep_check_outputs(nb, folder: pathlib.Path):
    """Execute ``nb`` in ``folder``; keep stream outputs of check cells only."""
    from nbclient import NotebookClient

    NotebookClient(nb, timeout=600, kernel_name="python3",
                   resources={"metadata": {"path": str(folder)}}).execute()
    for count, cell in enumerate(c for c in nb.cells if c.cell_type == "code"):
        cell.metadata.pop("execution", None)  # nbclient's timings
        keep = cell.source.startswith(CHECK)
        cell.execution_count = count + 1 if keep else None  # nbval compares only cells it ran
        cell.outputs = [nbf.new_output("stream", name="stdout", text="".join(
            o.text for o in cell.outputs if o.output_type == "stream" and o.name == "stdout"))] \
            if keep else []
        if keep and not cell.outputs[0].text:
            raise RuntimeError(f"check cell printed nothing:\n{cell.source}")
    nb.metadata = METADATA
    return nb


def build(name: str) -> None:
    module = importlib.import_module(f".{name}", __package__)
    lab = notebook(module.LAB, name[3:])
    keep_check_outputs(lab, ROOT / "notebooks")
    nbformat.write(lab, ROOT / "notebooks" / f"{module.STEM}.ipynb")
    nbformat.write(notebook(module.KEY.cells, f"key{name[3:]}"), ROOT / "instructor" / "answer_keys" / f"{module.STEM}.ipynb")
    print("wrote", module.STEM)


if __name__ == "__main__":
    wanted = sys.argv[1:]
    for name in LABS:  # lab00a builds notebooks/00a_*.ipynb; ask by module name or lab id
        if not wanted or any(w in (name, name[3:]) or w.startswith(name[3:] + "_") for w in wanted):
            build(name)
