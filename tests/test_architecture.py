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


# -- the subpackage table: every module in its row, imports in the stated direction ------------


def subpackages(text: str) -> dict:
    """Package folder (``"hardware/driver"``) -> the modules its row of the subpackage table lists
    (names in parentheses are what a module holds, not modules)."""
    table: dict = {}
    for folder, modules in re.findall(r"^\| `([\w/]+)/` \| [^|]* \| (.*) \|$", text, re.M):
        names = re.findall(r"`(\w+)`", re.sub(r"\([^)]*\)", "", modules))
        table.setdefault(folder, []).append(names)
    assert table, "docs/architecture.md has no subpackage table"
    return table


def directions(text: str) -> list:
    """The stated ``(A, B)`` pairs of "`A/` never imports `B/`", as package folders."""
    pairs = re.findall(r"`([\w/]+)/` never imports `([\w/]+)/`", text)
    assert pairs, "docs/architecture.md states no import direction between subpackages"
    return pairs


def row_problems(text: str, package: pathlib.Path) -> list:
    """What the subpackage table gets wrong about ``package``: a package with two rows, a module
    listed twice, a module missing from its row or listed but absent, a nested package without
    a row."""
    problems = []
    for folder, rows in subpackages(text).items():
        if len(rows) > 1:
            problems.append(f"{folder}/ has {len(rows)} rows")
        listed = [name for row in rows for name in row]
        twice = sorted({n for n in listed if listed.count(n) > 1})
        present = {p.stem for p in (package / folder).glob("*.py")} - {"__init__", "__main__"}
        for what, names in (
            ("listed twice", twice),
            ("missing from the row", sorted(present - set(listed))),
            ("listed but not in the package", sorted(set(listed) - present)),
        ):
            if names:
                problems.append(f"{folder}/: {what}: {names}")
    inits = (p.parent.relative_to(package) for p in package.rglob("__init__.py"))
    nested = {str(folder) for folder in inits if len(folder.parts) >= 2}
    for folder in sorted(nested - set(subpackages(text))):
        problems.append(f"{folder}/ is a package inside a subpackage without a row")
    return problems


def imported_modules(path: pathlib.Path, package: pathlib.Path) -> set:
    """Dotted names under the package (``"hardware.driver.protocol"``) that ``path`` imports,
    anywhere in the file; ``from X import y`` counts as importing ``X`` and ``X.y``."""
    here = list(path.relative_to(package).parent.parts)
    found = set()
    for node in ast.walk(ast.parse(path.read_bytes())):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = here[: len(here) - (node.level - 1)] + (node.module.split(".") if node.module else [])
            elif (node.module or "").startswith("meiosis_lab."):
                base = node.module.split(".")[1:]
            else:
                continue
            found.add(".".join(base))
            found.update(".".join([*base, alias.name]) for alias in node.names)
        elif isinstance(node, ast.Import):
            found.update(
                a.name[len("meiosis_lab.") :] for a in node.names if a.name.startswith("meiosis_lab.")
            )
    return {name for name in found if name}


def direction_problems(text: str, package: pathlib.Path) -> list:
    """Imports against a stated "`A/` never imports `B/`"."""
    wrong = []
    for source, target in directions(text):
        prefix = target.replace("/", ".")
        for path in sorted((package / source).rglob("*.py")):
            for name in sorted(imported_modules(path, package)):
                if name == prefix or name.startswith(prefix + "."):
                    wrong.append(f"{path.relative_to(package)} ({source}/) imports {name} ({target}/)")
    return wrong


def _architecture() -> str:
    return (ROOT / "docs" / "architecture.md").read_text(encoding="utf-8")


def test_every_module_of_a_subpackage_is_in_its_row():
    problems = row_problems(_architecture(), PACKAGE)
    assert not problems, "fix the subpackage table of docs/architecture.md:\n" + "\n".join(problems)


def test_imports_between_subpackages_go_the_stated_way():
    wrong = direction_problems(_architecture(), PACKAGE)
    assert not wrong, "imports against the directions of docs/architecture.md:\n" + "\n".join(wrong)


def _fake_package(tmp_path) -> pathlib.Path:
    """A package with the table's layout: driver, emulator and marker with one module each."""
    fake = tmp_path / "meiosis_lab"
    for folder, module in (("hardware/driver", "bus"), ("hardware/emulator", "pty"), ("marker", "pen")):
        (fake / folder).mkdir(parents=True)
        (fake / folder / "__init__.py").write_text("")
        (fake / folder / f"{module}.py").write_text("")
    return fake


FAKE_TABLE = """
| package | what | modules |
|---|---|---|
| `hardware/driver/` | the driver | `bus` (the `Bus`) |
| `hardware/emulator/` | the emulator | `pty` |
| `marker/` | the marker | `pen` |

- `hardware/driver/` never imports `hardware/emulator/`.
- `marker/` never imports `hardware/`.
"""


def test_the_subpackage_check_sees_a_drifted_table(tmp_path):
    """The checks are live: on a package matching its table they find nothing, and they name a
    new module, a removed one, one listed twice, a nested package without a row, and a wrong
    import in either of the three spellings."""
    fake = _fake_package(tmp_path)
    assert row_problems(FAKE_TABLE, fake) == [] and direction_problems(FAKE_TABLE, fake) == []
    (fake / "hardware" / "driver" / "sag.py").write_text("")
    (fake / "marker" / "pen.py").unlink()
    (fake / "hardware" / "driver" / "tools").mkdir()
    (fake / "hardware" / "driver" / "tools" / "__init__.py").write_text("")
    found = "\n".join(row_problems(FAKE_TABLE.replace("`pty` |", "`pty`, `pty` |"), fake))
    for expected in ("missing from the row: ['sag']", "not in the package: ['pen']", "twice: ['pty']"):
        assert expected in found
    assert "hardware/driver/tools/ is a package inside a subpackage without a row" in found
    for line in (
        "from ..emulator import pty\n",
        "from meiosis_lab.hardware.emulator.pty import serve\n",
        "import meiosis_lab.hardware.emulator.pty\n",
    ):
        (fake / "hardware" / "driver" / "bus.py").write_text(line)
        expected = (
            "hardware/driver/bus.py (hardware/driver/) imports hardware.emulator.pty (hardware/emulator/)"
        )
        assert expected in direction_problems(FAKE_TABLE, fake), line
