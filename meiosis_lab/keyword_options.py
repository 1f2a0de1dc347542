"""Options that a family of functions shares, written once: names, defaults and meanings.

The two open-loop simulators share their run's settings, the writing and drawing planners
their pen's, the straight and circular tool paths their timing. Each function still takes
its options as plain keywords (``run_derived(q0, qd0, dt=0.001)``, ``plan_writing("HI",
speed=0.05)``), but the options' names, defaults and docs live in one frozen dataclass
(``OpenLoopOptions``, ``PenOptions``, ``PathOptions``), so a default changed there changes
for every function of the family.

``keyword_options(Options, "name")`` turns a function written as
``def f(a, b=None, *, name: Options)`` into one called as ``f(a, b, option=...)``:
the keywords that are fields of ``Options`` are gathered into one ``Options`` passed as
``name``. The function's signature and help list every option with its default, so
``help(f)``, tab completion and the notebook's tooltip show them as if written out.
"""

from __future__ import annotations

import dataclasses
import functools
import inspect
from collections.abc import Callable
from typing import Any, TypeVar

from .checks import check_known
from .errors import InputError

__all__ = ["keyword_options"]

R = TypeVar("R")
_ARGUMENT = (inspect.Parameter.POSITIONAL_ONLY, inspect.Parameter.POSITIONAL_OR_KEYWORD)


def _options_doc(options: type) -> str:
    """The ``Attributes:`` block of the dataclass's docstring, as the function's ``Options:``."""
    doc = inspect.cleandoc(options.__doc__ or "")
    _, _, block = doc.partition("Attributes:")
    if not block.strip():
        raise TypeError(f"{options.__name__}'s docstring has no 'Attributes:' block to show.")
    return f"Options (keywords; the defaults live in ``{options.__name__}``):{block.rstrip()}"


def keyword_options(options: type, name: str) -> Callable[[Callable[..., R]], Callable[..., R]]:
    """Give the decorated function the fields of the dataclass ``options`` as keywords.

    Args:
        options: a dataclass whose every field has a default, documented under ``Attributes:``.
        name: the decorated function's keyword-only parameter that receives them, as one
            ``options`` instance.
    """
    if not dataclasses.is_dataclass(options):
        raise TypeError(f"keyword_options needs a dataclass, got {options!r}.")
    fields = dataclasses.fields(options)
    if any(f.default is dataclasses.MISSING for f in fields):
        raise TypeError(f"every field of {options.__name__} needs a default.")
    extra = [
        inspect.Parameter(f.name, inspect.Parameter.KEYWORD_ONLY, default=f.default, annotation=f.type)
        for f in fields
    ]

    def decorate(fn: Callable[..., R]) -> Callable[..., R]:
        signature = inspect.signature(fn)  # annotations as written: what help() shows
        own = [p for p in signature.parameters.values() if p.name != name]
        by_position = [p.name for p in own if p.kind in _ARGUMENT]
        allowed = [p.name for p in own] + [f.name for f in fields]
        clash = {p.name for p in own} & {f.name for f in fields}
        if clash:
            raise TypeError(f"{fn.__name__} and {options.__name__} both have {sorted(clash)}.")

        @functools.wraps(fn)
        def with_options(*args: Any, **kwargs: Any) -> R:
            if len(args) > len(by_position):
                raise InputError(
                    f"{fn.__name__}() takes {len(by_position)} arguments by position "
                    f"({', '.join(by_position)}), got {len(args)}; give the others by name, "
                    f"for example {extra[0].name}={extra[0].default!r}."
                )
            check_known(f"argument(s) of {fn.__name__}()", kwargs, allowed)
            chosen = {f.name: kwargs.pop(f.name) for f in fields if f.name in kwargs}
            return fn(*args, **kwargs, **{name: options(**chosen)})

        # help(), tab completion and the notebook's tooltip read this signature
        with_options.__dict__["__signature__"] = inspect.Signature(
            own + extra, return_annotation=signature.return_annotation
        )
        with_options.__doc__ = f"{inspect.cleandoc(fn.__doc__ or '')}\n\n{_options_doc(options)}"
        return with_options

    return decorate
