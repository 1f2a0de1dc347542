"""Generated code: cached by code and numbers, the math and numpy backends agree."""

import numpy as np
import sympy

from meiosis_lab.codegen import Program, cache_dir, cached_module


def test_cache_folder_follows_the_environment(tmp_path, monkeypatch):
    monkeypatch.setenv("MEIOSIS_CACHE_DIR", str(tmp_path / "here"))
    assert cache_dir() == tmp_path / "here" and cache_dir().is_dir()


def test_a_second_load_does_not_build_again(tmp_path, monkeypatch):
    monkeypatch.setenv("MEIOSIS_CACHE_DIR", str(tmp_path))
    calls = []

    def build():
        calls.append(1)
        return "VALUE = 41 + 1\n"

    assert cached_module("probe", "key-1", build).VALUE == 42
    assert cached_module("probe", "key-1", build).VALUE == 42
    assert len(calls) == 1
    cached_module("probe", "key-2", build)  # another key: another module
    assert len(calls) == 2 and len(list(tmp_path.glob("meiosis_probe_*.py"))) == 2


def test_backends_and_branches_agree(rng):
    x, y = sympy.symbols("x y", real=True)
    prog = Program([x, y])
    s = prog.branch("s")
    r = prog.let(sympy.sqrt(x**2 + y**2), "r")
    a = prog.let(sympy.atan2(s * y, s * x) + r, "a")
    unused = prog.let(sympy.cos(x) ** 7, "unused")
    src_math = "from math import sqrt, atan2, cos\n" + prog.emit("f", [a, r], "math")
    src_np = "from numpy import sqrt, arctan2, cos\n" + prog.emit("f", [a, r], "numpy")
    assert str(unused) not in src_math  # dead code is not printed
    m, n = {}, {}
    exec(src_math, m)
    exec(src_np, n)
    xs, ys = rng.normal(size=20), rng.normal(size=20)
    batch = n["f"](xs, ys)
    for i in range(20):
        one = m["f"](xs[i], ys[i])
        for branch in range(2):
            np.testing.assert_allclose(one[branch], [batch[branch][0][i], batch[branch][1][i]], atol=1e-15)
    turn = np.angle(np.exp(1j * (batch[0][0] - batch[1][0])))  # the two branches: half a turn apart
    np.testing.assert_allclose(np.abs(turn), np.pi, atol=1e-12)


def test_pruned_emission_skips_failed_guards():
    x = sympy.Symbol("x", real=True)
    prog = Program([x])
    s = prog.branch("s")
    v = prog.let(s * x, "v")
    prog.guard(v > 0)
    w = prog.let(2 * v, "w")
    ns = {}
    exec(prog.emit_pruned("f", [w]), ns)
    assert ns["f"](3.0) == [[6.0]] and ns["f"](-3.0) == [[6.0]]


def test_the_cache_key_follows_every_imported_source_file(tmp_path):
    """Edit a symbolic module in a copy of the package: the key changes and new code is generated."""
    import shutil
    import subprocess
    import sys

    from meiosis_lab.codegen import _PACKAGE, source_digest

    copy = tmp_path / "src" / "meiosis_lab"
    shutil.copytree(_PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copytree(_PACKAGE.parent / "models", copy.parent / "models")  # as in a checkout
    cache = tmp_path / "cache"
    run = [sys.executable, "-c", "import meiosis_lab as ml, numpy as np; ml.fk(np.zeros(6))"]
    env = {**__import__("os").environ, "PYTHONPATH": str(copy.parent), "MEIOSIS_CACHE_DIR": str(cache)}

    def generate():
        subprocess.run(run, env=env, check=True, cwd=tmp_path)
        return {p.name for p in cache.glob("meiosis_kinematics_*.py")}

    before_key = source_digest("kinematics.py", package=copy)
    first = generate()
    chain = copy / "symbolic" / "chain.py"
    chain.write_text(chain.read_text() + "\n# an edit a student makes\n")
    assert source_digest("kinematics.py", package=copy) != before_key
    assert source_digest("dynamics.py", package=copy) != source_digest("dynamics.py")
    second = generate()
    assert first and second - first, "the edited symbolic module must give newly generated code"
