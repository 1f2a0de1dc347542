"""Scan a student's answer cell (with ``ast``, not a regex) for ways to let the kit answer.

``scan(source, stem)`` returns one plain reason per finding: a forbidden kit callable reached
by attribute (``ml.fk``, ``meiosis_lab.kinematics.fk``), imported (``from meiosis_lab import fk as
f``) or looked up by a constant name (``getattr(ml, "f" + "k")``, ``vars(ml)["fk"]``); any use of
the grading package; and the dynamic tricks that could hide either (``exec``, ``importlib``,
``__closure__`` ...). An answer with a finding scores 0 on its checks and is flagged.
"""

from __future__ import annotations

import ast

from .forbidden import forbidden_for, leaf_names

__all__ = ["scan", "MAX_SCANNED"]

MAX_SCANNED = 1_000_000  # characters of one answer cell; a larger one is not graded
_KIT = "meiosis_lab"
_DYNAMIC_CALLS = {
    "exec",
    "eval",
    "compile",
    "__import__",
    "globals",
    "locals",
    "vars",
    "breakpoint",
    "get_ipython",
}
_DYNAMIC_MODULES = {
    "importlib",
    "inspect",
    "gc",
    "ctypes",
    "builtins",
    "runpy",
    "pickle",
    "marshal",
    "imp",
    "zipimport",
    "pkgutil",
    "subprocess",
    "multiprocessing",
    "pty",
    "concurrent",
}
_INTERNALS = {
    "__closure__",
    "__globals__",
    "__code__",
    "__dict__",
    "__subclasses__",
    "__builtins__",
    "__wrapped__",
    "__self__",
    "__func__",
    "__getattribute__",
    "__import__",
    "__loader__",
    "__spec__",
    "__reduce__",
    "__reduce_ex__",
    "f_globals",
    "f_locals",
    "f_back",
    "gi_frame",
    "cell_contents",
    "_getframe",
    "modules",
}
_SPAWN = (
    "system",
    "popen",
    "execv",
    "execve",
    "execl",
    "execle",
    "execlp",
    "execvp",
    "execvpe",
    "spawnv",
    "spawnl",
    "spawnve",
    "spawnvp",
    "posix_spawn",
    "posix_spawnp",
    "startfile",
)  # a fresh interpreter


def _constant(node):
    """The string a constant expression makes (``"f" + "k"``, ``"".join(["f", "k"])``), else None."""
    if isinstance(node, ast.Constant) and isinstance(node.value, str):
        return node.value
    if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Add):
        left, right = _constant(node.left), _constant(node.right)
        return left + right if left is not None and right is not None else None
    if isinstance(node, ast.JoinedStr):
        parts = [_constant(v) for v in node.values]
        return "".join(parts) if all(p is not None for p in parts) else None
    if (
        isinstance(node, ast.Call)
        and isinstance(node.func, ast.Attribute)
        and node.func.attr == "join"
        and len(node.args) == 1
        and isinstance(node.args[0], (ast.List, ast.Tuple))
    ):
        glue, parts = _constant(node.func.value), [_constant(e) for e in node.args[0].elts]
        if glue is not None and all(p is not None for p in parts):
            return glue.join(parts)
    return None


class _Scanner(ast.NodeVisitor):
    def __init__(self, stem: str):
        self.forbidden = set(forbidden_for(stem))
        self.leaves = leaf_names(stem)
        self.methods = {
            d.rsplit(".", 2)[-2] + "." + d.rsplit(".", 1)[1]
            for d in self.forbidden
            if d.rsplit(".", 2)[-2][:1].isupper()
        }  # "Dynamics.G": reached on any object
        self.kit = {"ml": _KIT, _KIT: _KIT, "grading": f"{_KIT}.grading"}  # name -> dotted module
        self.found: list = []

    def _flag(self, node, text: str):
        if all(not reason.startswith(text) for reason in self.found):
            self.found.append(f"{text} (line {getattr(node, 'lineno', '?')})")

    def _dotted(self, node):
        """``meiosis_lab.kinematics.fk`` for ``ml.kinematics.fk`` (kit names only), else None."""
        if isinstance(node, ast.Name):
            return self.kit.get(node.id)
        if isinstance(node, ast.Attribute):
            base = self._dotted(node.value)
            return f"{base}.{node.attr}" if base else None
        return None

    def _judge_name(self, node, dotted: str):
        if dotted == f"{_KIT}.grading" or dotted.startswith(f"{_KIT}.grading."):
            self._flag(node, f"uses the grading package ({dotted.replace(_KIT, 'meiosis_lab')})")
        leaf = dotted.rsplit(".", 1)[-1]
        if dotted in self.forbidden or (dotted.startswith(_KIT) and leaf in self.leaves):
            self._flag(
                node,
                f"uses the kit's own {leaf} ({dotted.replace(_KIT + '.', 'ml.', 1)}), which answers for you",
            )

    def visit_Import(self, node):
        for alias in node.names:
            top = alias.name.split(".")[0]
            if top in _DYNAMIC_MODULES:
                self._flag(node, f"imports {alias.name}, which could hide a call to the kit")
            if top == _KIT:
                self._judge_name(node, alias.name)
                self.kit[alias.asname or top] = alias.name if alias.asname else top

    def visit_ImportFrom(self, node):
        module = node.module or ""
        if node.level:  # relative imports cannot reach the kit from a notebook; judge them as kit
            module = f"{_KIT}.{module}" if module else _KIT
        if module.split(".")[0] in _DYNAMIC_MODULES:
            self._flag(node, f"imports from {module}, which could hide a call to the kit")
        if module.split(".")[0] != _KIT:
            return
        for alias in node.names:
            dotted = f"{module}.{alias.name}"
            if alias.name == "*":
                self._flag(node, f"imports everything from {module}")
                continue
            self._judge_name(node, dotted)
            self.kit[alias.asname or alias.name] = dotted

    def visit_Assign(self, node):
        dotted = self._dotted(node.value)
        if dotted:
            for target in node.targets:
                if isinstance(target, ast.Name):
                    self.kit[target.id] = dotted
        self.generic_visit(node)

    def visit_Name(self, node):
        dotted = self.kit.get(node.id)
        if dotted and dotted != _KIT:
            self._judge_name(node, dotted)
        if node.id in _DYNAMIC_CALLS:
            self._flag(node, f"uses {node.id}, which could hide a call to the kit")

    def visit_Attribute(self, node):
        dotted = self._dotted(node)
        if dotted:
            self._judge_name(node, dotted)
            return  # the base was judged as part of the dotted name
        if node.attr in _SPAWN or (
            node.attr.startswith(("spawn", "exec")) and node.attr in dir(__import__("os"))
        ):
            self._flag(node, f"starts another program ({node.attr}), where the kit is not locked")
        if node.attr in _INTERNALS:
            self._flag(node, f"reaches into Python's internals ({node.attr})")
        for method in self.methods:
            if method.endswith("." + node.attr):
                self._flag(node, f"uses the kit's own {node.attr} ({method}), which answers for you")
        self.generic_visit(node)

    def visit_Call(self, node):
        if isinstance(node.func, ast.Name) and node.func.id in ("getattr", "hasattr", "setattr", "delattr"):
            name = _constant(node.args[1]) if len(node.args) > 1 else None
            if name is None:
                self._flag(node, f"{node.func.id} with a computed name, which could hide a call to the kit")
            elif name in self.leaves or name.startswith("check_") or name in _INTERNALS or name in _SPAWN:
                self._flag(node, f"looks up {name!r} by name ({node.func.id}), which answers for you")
        self.generic_visit(node)

    def visit_Subscript(self, node):
        key = _constant(node.slice)
        if key is not None and (key in self.leaves or key.startswith(_KIT)):
            self._flag(node, f"looks up {key!r} by name, which answers for you")
        self.generic_visit(node)

    def visit_Constant(self, node):
        if isinstance(node.value, str) and node.value.startswith(f"{_KIT}.grading"):
            self._flag(node, f"names the grading package ({node.value[:60]!r})")


def scan(source: str, stem: str) -> list:
    """Plain reasons (``"uses the kit's own fk (ml.fk), which answers for you (line 3)"``), or []."""
    if len(source) > MAX_SCANNED:
        return [f"is longer than {MAX_SCANNED:,} characters: not graded"]
    try:
        tree = ast.parse(source)
    except (SyntaxError, ValueError, RecursionError, MemoryError):
        if any(line.lstrip().startswith(("%", "!")) for line in source.splitlines()):
            return [
                "is not plain Python (IPython magics or shell commands), which could hide a call to the kit"
            ]
        return []  # a plain syntax error: the cell fails to run and scores 0 by itself
    scanner = _Scanner(stem)
    try:
        scanner.visit(tree)
    except RecursionError:
        return ["is nested too deeply to be read"]
    return scanner.found
