"""The layers of docs/architecture.md hold: no module imports from a layer above its own."""

import ast
import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "meiosis_lab"


def layers() -> dict:
    """Top-level module or subpackage -> its layer number, read from the architecture page."""
    text = (ROOT / "docs" / "architecture.md").read_text(encoding="utf-8")
    table = {}
    for number, modules in re.findall(r"^\| (\d+) [^|]*\| (.*) \|$", text, re.M):
        for name in re.findall(r"`([\w_]+)`", modules):
            table[name] = int(number)
    assert table, "docs/architecture.md has no layer table"
    return table


def top_level(path: pathlib.Path) -> str:
    parts = path.relative_to(PACKAGE).with_suffix("").parts
    return parts[0]


def imported_tops(path: pathlib.Path) -> set:
    """Top-level package modules ``path`` imports (relative or absolute, anywhere in the file)."""
    here = path.relative_to(PACKAGE).parent.parts
    tops = set()
    for node in ast.walk(ast.parse(path.read_bytes())):
        if isinstance(node, ast.ImportFrom) and node.level:
            base = list(here[: len(here) - (node.level - 1)])
            full = base + (node.module.split(".") if node.module else [])
            tops.update([full[0]] if full else [alias.name for alias in node.names])
        elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("meiosis_lab."):
            tops.add(node.module.split(".")[1])
        elif isinstance(node, ast.Import):
            tops.update(a.name.split(".")[1] for a in node.names if a.name.startswith("meiosis_lab."))
    return tops


def test_every_module_of_the_package_is_in_the_layer_table():
    table = layers()
    missing = sorted({top_level(p) for p in PACKAGE.rglob("*.py")} - set(table) - {"__init__"})
    assert not missing, f"add these modules to the layer table of docs/architecture.md: {missing}"


def test_no_module_imports_from_a_layer_above_its_own():
    table = layers()
    wrong = []
    for path in sorted(PACKAGE.rglob("*.py")):
        top = top_level(path)
        if top == "__init__":
            continue  # the public API names everything
        for other in imported_tops(path) - {top}:
            if other in table and table[other] > table[top]:
                wrong.append(
                    f"{path.relative_to(ROOT)} (layer {table[top]}) imports {other} (layer {table[other]})"
                )
    assert not wrong, "imports against the layers of docs/architecture.md:\n" + "\n".join(wrong)


def test_the_layer_check_sees_a_wrong_import(tmp_path, monkeypatch):
    """The check is live: a low module importing the simulator is caught."""
    fake = tmp_path / "meiosis_lab"
    fake.mkdir()
    (fake / "rotations.py").write_text("from .sim import SimArm\n")
    monkeypatch.setitem(globals(), "PACKAGE", fake)
    assert imported_tops(fake / "rotations.py") == {"sim"}
    assert layers()["sim"] > layers()["rotations"]
