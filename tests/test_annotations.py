"""Every function of the public API is annotated, each parameter and the return (issue 11.6).

The table ``meiosis_lab.API`` names the public functions and classes (for a class: ``__init__``, its
public methods and properties). mypy checks that the annotations are right (``make check``); this test
checks that they are there, so a new public function cannot land without them.
"""

import inspect

import meiosis_lab as ml

# Classes whose modules another branch was rewriting in the same session, annotated after the
# merge. Empty now that SimArm and RealArm are annotated; it can only shrink: a test fails
# when one is complete.
PENDING: set[str] = set()


def _members(owner: str, cls: type):
    for key, value in vars(cls).items():
        if key.startswith("_") and key != "__init__":
            continue
        if isinstance(value, property) and value.fget is not None:
            yield owner, f"{owner}.{key}", value.fget
        elif isinstance(value, (staticmethod, classmethod)):
            yield owner, f"{owner}.{key}", value.__func__
        elif inspect.isfunction(value):
            yield owner, f"{owner}.{key}", value


def _public_functions():
    """(table name, qualified name, function) of every public function and method."""
    for name, (_, attribute) in sorted(ml.API.items()):
        if attribute is None:  # a module: its functions are reached through it, not named here
            continue
        obj = getattr(ml, name)
        if inspect.isclass(obj):
            if not issubclass(obj, BaseException):  # exceptions: a message, no API of their own
                yield from _members(name, obj)
        elif callable(obj):
            yield name, name, obj


def _missing(function) -> list[str]:
    """The parameters without an annotation, and ``return`` if the return has none."""
    sig = inspect.signature(function)
    gaps = [
        p.name
        for p in sig.parameters.values()
        if p.annotation is inspect.Parameter.empty and p.name not in ("self", "cls")
    ]
    if sig.return_annotation is inspect.Signature.empty and function.__name__ != "__init__":
        gaps.append("return")
    return gaps


def test_the_check_sees_a_missing_annotation():
    def half(x, y: float):
        return x / y

    def typed(x: float, *args: float, **kwargs: float) -> float:
        return x

    assert _missing(half) == ["x", "return"]
    assert _missing(typed) == []
    assert len(list(_public_functions())) > 40  # functions and the methods of Arm, ArmModel, ...


def test_every_public_function_is_annotated():
    missing = {
        qualified: gaps
        for owner, qualified, function in _public_functions()
        if owner not in PENDING and (gaps := _missing(function))
    }
    assert not missing, f"annotate these parameters and returns: {missing}"


def test_the_pending_list_only_shrinks():
    done = {
        owner for owner in PENDING if not any(_missing(f) for o, _, f in _public_functions() if o == owner)
    }
    assert not done, f"{sorted(done)} are fully annotated now: take them off PENDING"
