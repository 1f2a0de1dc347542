"""The old import paths and names (before the relayout) still work for one release, each with a
warning that names the new one, and nothing in the repository uses them.
relayout: keep (this test names the old paths on purpose)
"""

import ast
import json
import pathlib
import re
import subprocess
import sys

import pytest

import meiosis_lab as ml
from meiosis_lab.deprecated import MODULES, NAMES

ROOT = pathlib.Path(__file__).resolve().parents[1]
KEEP = "relayout: keep"

PROBE = r"""
import importlib, json, sys, warnings
warnings.simplefilter("always")
import meiosis_lab as ml
from meiosis_lab.deprecated import MODULES, NAMES
out = {}
def caught(thunk):
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        value = thunk()
    return value, [str(w.message) for w in seen if issubclass(w.category, ml.MeiosisDeprecationWarning)]
for name in ("writing", "write_sim", "grip", "pick_place", "simulate") * (sys.argv[1] == "attributes"):
    value, messages = caught(lambda: getattr(ml, name))
    out[f"ml.{name}"] = [value is importlib.import_module(MODULES["meiosis_lab." + name]), "", messages]
for old, new in MODULES.items() if sys.argv[1] == "modules" else ():
    module, messages = caught(lambda: importlib.import_module(old))
    out[old] = [module is importlib.import_module(new), module.__spec__.name, messages]
for (module, old), new in NAMES.items():
    value, messages = caught(lambda: getattr(importlib.import_module(module), old))
    out[f"{module}.{old}"] = [value is getattr(sys.modules[module], new), new, messages]
import meiosis_lab.hardware.emulator as package
from meiosis_lab.hardware.emulator import pty_server
value, messages = caught(lambda: package.main)
out["meiosis_lab.hardware.emulator.main"] = [value is pty_server.main, "", messages]
print(json.dumps(out))
"""


@pytest.fixture(scope="module")
def probed():
    """What a fresh interpreter gets for every old path and name (warnings fire once per process,
    and an imported module is an attribute of its package: modules and attributes apart)."""
    out = {}
    for what in ("modules", "attributes"):
        run = subprocess.run(
            [sys.executable, "-c", PROBE, what],
            capture_output=True,
            text=True,
            cwd=ROOT,
            env={"MUJOCO_GL": "egl", "PATH": "", "PYTHONPATH": str(ROOT)},
            timeout=300,
        )
        assert run.returncode == 0, run.stderr
        out.update(json.loads(run.stdout))
    return out


@pytest.mark.parametrize("old", sorted(MODULES))
def test_an_old_module_path_is_the_new_module_and_warns_with_its_new_path(probed, old):
    same, spec_name, messages = probed[old]
    assert same and spec_name == MODULES[old], (old, spec_name)  # the module itself, its own spec
    assert any(old in m and MODULES[old] in m for m in messages), messages


@pytest.mark.parametrize("key", sorted(f"{m}.{n}" for m, n in NAMES))
def test_an_old_name_is_the_new_object_and_warns_with_its_new_name(probed, key):
    same, new, messages = probed[key]
    assert same and any(key in m and new in m for m in messages), (key, messages)


@pytest.mark.parametrize(
    "key",
    [
        "ml.writing",
        "ml.write_sim",
        "ml.grip",
        "ml.pick_place",
        "ml.simulate",
        "meiosis_lab.hardware.emulator.main",
    ],
)
def test_old_attributes_of_packages_warn(probed, key):
    same, _, messages = probed[key]
    assert same and messages, (key, messages)


def test_the_table_points_from_files_that_are_gone_to_modules_that_exist():
    for old, new in MODULES.items():
        new_path = ROOT.joinpath(*new.split("."))
        assert new_path.with_suffix(".py").is_file() or (new_path / "__init__.py").is_file(), new
        assert not ROOT.joinpath(*old.split(".")).with_suffix(".py").is_file(), old
    for (_module, old), new in NAMES.items():
        assert old not in ml.__all__ and new != old


def test_the_new_names_are_public_and_the_old_ones_are_not():
    assert {"marker", "open_loop"} <= set(ml.API)
    assert not {"writing", "write_sim", "grip", "pick_place", "simulate"} & set(ml.API)
    assert "ServoMounting" in ml.hardware.__all__ and "Calibration" not in ml.hardware.__all__
    assert "writing" in dir(ml.marker) and "simulate" not in dir(ml)


# -- nothing in the repository uses an old path --------------------------------------------------
_OLD_NAMES = {f"{m}.{n}" for m, n in NAMES} | {
    f"{old}.{n}" for (m, n) in NAMES for old, new in MODULES.items() if new == m
}
_DOTTED = re.compile(r"\b(?:meiosis_lab|ml)((?:\.[A-Za-z_]\w*)+)")
_HARDWARE = "|".join(
    ["emulator"] + [o.split(".")[-1] for o in MODULES if o.startswith("meiosis_lab.hardware.")]
)
_TOP = "|".join(o.split(".")[-1] for o in MODULES if o.count(".") == 1)
_FILES = re.compile(rf"(?<![\w/])(?:meiosis_lab/)?(hardware/(?:{_HARDWARE})|(?:{_TOP}))\.py\b")


def _old(dotted: str) -> bool:
    """``dotted`` (a module, or a name in one) names an old path or an old name."""
    parts = dotted.split(".")
    prefixes = {".".join(parts[:k]) for k in range(2, len(parts) + 1)}
    if (
        "meiosis_lab.hardware.emulator" in prefixes and len(parts) > 3 and parts[3] in ("main", "Emulator")
    ):  # the pty server's names, once at this path
        return True
    return bool(prefixes & (set(MODULES) | _OLD_NAMES))


def _module_of(path: pathlib.Path) -> str:
    return ".".join(path.relative_to(ROOT).with_suffix("").parts)


def old_uses(path: pathlib.Path, text: str) -> list:
    """The old paths and names ``text`` (the file at ``path``) uses: imports, dotted names, file paths."""
    found = []
    if path.suffix == ".ipynb":
        cells = json.loads(text)["cells"]
        codes = ["".join(c["source"]) for c in cells if c["cell_type"] == "code"]
        text = "\n".join("".join(c["source"]) for c in cells)
    else:
        codes = [text] if path.suffix == ".py" else re.findall(r"```python\n(.*?)```", text, re.S)
    package = _module_of(path).rsplit(".", 1)[0] if path.suffix == ".py" else ""
    for code in codes:
        try:
            tree = ast.parse(re.sub(r"(?m)^(\s*)[%!]", r"\1#", code))
        except SyntaxError:
            continue
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    parts = package.split(".")[: len(package.split(".")) - node.level + 1]
                    base = ".".join(parts + ([node.module] if node.module else []))
                found += [
                    f"from {base} import {a.name}"
                    for a in node.names
                    if _old(f"{base}.{a.name}") or _old(base)
                ]
            elif isinstance(node, ast.Import):
                found += [f"import {a.name}" for a in node.names if _old(a.name)]
    found += ["meiosis_lab" + m for m in _DOTTED.findall(text) if _old("meiosis_lab" + m)]
    found += [m.group(0) for m in _FILES.finditer(text)]
    return found


def _tracked():
    names = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True).stdout.split()
    for name in names:
        path = ROOT / name
        if path.suffix in (".py", ".ipynb", ".md", ".toml", ".cfg", ".txt") and path.is_file():
            text = path.read_text(encoding="utf-8")
            if KEEP not in "".join(text.splitlines(True)[:5]):
                yield path, text


def test_no_file_of_the_repository_uses_an_old_path_or_name():
    bad = {
        str(path.relative_to(ROOT)): sorted(set(uses))
        for path, text in _tracked()
        if (uses := old_uses(path, text))
    }
    assert not bad, f"old paths in use (run the relayout script, or use the new names): {bad}"


def test_the_collector_sees_old_paths_and_names():
    """The check is live: old imports, dotted names and file paths are caught; new ones are not."""
    planted = (
        "from meiosis_lab.hardware.bus import Bus\nfrom meiosis_lab import simulate\n"
        "import meiosis_lab.writing\nx = ml.hardware.Calibration\n"
        "from meiosis_lab.accuracy import ToolError\n# see meiosis_lab/hardware/emulator.py\n"
    )
    uses = set(old_uses(ROOT / "meiosis_lab" / "x.py", planted))
    assert {
        "from meiosis_lab.hardware.bus import Bus",
        "from meiosis_lab import simulate",
        "import meiosis_lab.writing",
        "meiosis_lab.hardware.Calibration",
        "from meiosis_lab.accuracy import ToolError",
        "meiosis_lab/hardware/emulator.py",
    } <= uses, uses
    fresh = (
        "from meiosis_lab.hardware.driver.bus import Bus\nfrom meiosis_lab import open_loop\n"
        "import meiosis_lab.marker.writing\nx = ml.hardware.ServoMounting\n"
        "from meiosis_lab.hardware.emulator import EmulatedBus\n"
        "# see meiosis_lab/hardware/emulator/pty_server.py\n"
    )
    assert old_uses(ROOT / "meiosis_lab" / "x.py", fresh) == []


# -- attributes that say which model they hold, and the viewer's width in mm ----------------------
def test_simarm_says_mj_model_and_arm_model_and_its_old_model_warns():
    with ml.SimArm(scene=False) as arm:
        assert type(arm.mj_model).__name__ == "MjModel" and arm.arm_model is arm.arm
        with pytest.warns(ml.MeiosisDeprecationWarning, match=r"SimArm\.model .* SimArm\.mj_model"):
            old = arm.model
        assert old is arm.mj_model


def test_realarm_says_arm_model_and_its_old_model_warns():
    arm = ml.RealArm.__new__(ml.RealArm)  # no bus: only the attribute is under test
    arm.arm_model = ml.load_model()
    with pytest.warns(ml.MeiosisDeprecationWarning, match=r"RealArm\.model .* RealArm\.arm_model"):
        assert arm.model is arm.arm_model


def test_a_width_in_mm_is_metres_inside_and_the_old_metres_warn():
    from meiosis_lab.deprecated import metres_from_mm

    assert metres_from_mm(None, 32.5, "Viewer.set_q(width") == pytest.approx(0.0325)
    assert metres_from_mm(None, None, "Viewer.set_q(width") is None
    with pytest.warns(ml.MeiosisDeprecationWarning, match=r"width_mm=\.\.\. \[mm\]"):
        assert metres_from_mm(0.02, None, "Viewer.set_q(width") == 0.02
    with pytest.raises(ml.InputError, match="not both"):
        metres_from_mm(0.02, 20.0, "Viewer.set_q(width")
