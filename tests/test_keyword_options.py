"""keyword_options: a family's options written once, taken as keywords, shown as if written out."""

import dataclasses
import inspect
import pydoc

import jedi
import numpy as np
import pytest

import meiosis_lab as ml
from meiosis_lab.errors import InputError
from meiosis_lab.keyword_options import keyword_options
from meiosis_lab.marker.writing import PenOptions, plan_drawing, plan_writing
from meiosis_lab.open_loop import OpenLoopOptions, run_derived, run_mujoco, side_by_side
from meiosis_lab.trajectory import PathOptions, arc, joint_trajectory, line

FAMILIES = [
    (OpenLoopOptions, (run_derived, run_mujoco, side_by_side)),
    (PenOptions, (plan_writing, plan_drawing)),
    (PathOptions, (joint_trajectory, line, arc)),
]


@dataclasses.dataclass(frozen=True)
class Toy:
    """Two options.

    Attributes:
        speed: how fast [m/s].
        note: a word.
    """

    speed: float = 0.5
    note: str = "hi"


@keyword_options(Toy, "toy")
def toy(a, b=1, *, toy: Toy):
    """Return what it was given."""
    return a, b, toy


@pytest.mark.parametrize("options, functions", FAMILIES, ids=lambda x: getattr(x, "__name__", ""))
def test_every_function_of_a_family_shows_the_options_with_their_defaults(options, functions):
    fields = {f.name: f.default for f in dataclasses.fields(options)}
    for fn in functions:
        params = inspect.signature(fn).parameters
        shown = {n: p.default for n, p in params.items() if p.kind is inspect.Parameter.KEYWORD_ONLY}
        assert shown == fields, fn.__name__
        text = pydoc.render_doc(fn, renderer=pydoc.plaintext)
        for name in fields:  # help() documents each option, from the dataclass's docstring
            assert f"{name}:" in text.split(f"the defaults live in ``{options.__name__}``")[1], name


def test_the_keywords_reach_the_function_as_one_options_object_and_a_default_lives_once():
    assert toy(3) == (3, 1, Toy())
    assert toy(3, 4, speed=2.0) == (3, 4, Toy(speed=2.0))
    assert toy(a=3, note="yo") == (3, 1, Toy(note="yo"))
    assert inspect.signature(toy).parameters["speed"].default == Toy().speed


def test_a_misspelt_option_or_a_positional_one_is_refused_by_name():
    with pytest.raises(
        InputError, match=r"unknown argument\(s\) of toy\(\) \['sped'\]; choose from a, b, speed, note"
    ):
        toy(1, sped=3.0)
    with pytest.raises(InputError, match=r"toy\(\) takes 2 arguments by position \(a, b\), got 3"):
        toy(1, 2, 3.0)
    with pytest.raises(InputError, match=r"unknown argument\(s\) of plan_writing\(\) \['sped'\]"):
        plan_writing("HI", sped=0.05)
    with pytest.raises(InputError, match=r"line\(\) takes 5 arguments by position"):
        line(*[None] * 6)


def test_the_kits_checks_still_name_a_bad_option():
    home = ml.load_model().home
    with pytest.raises(InputError, match="dt must be a time step"):
        run_derived(home, np.zeros(6), dt=0.0)
    with pytest.raises(InputError, match="integrator must be one of"):
        run_mujoco(home, np.zeros(6), integrator="semi_implicit")  # the derived equations' name
    with pytest.raises(InputError, match="side_by_side compares the two without Coulomb friction"):
        side_by_side(home, np.zeros(6), coulomb=True)
    with pytest.raises(InputError, match="speed must be a tip speed"):
        plan_writing("HI", speed=-1.0)


def test_each_engine_takes_its_own_default_integrator_and_friction():
    home, rest = ml.load_model().home, np.zeros(6)
    assert np.array_equal(
        run_derived(home, rest, duration=0.05).q,
        run_derived(home, rest, duration=0.05, integrator="semi_implicit", coulomb=True).q,
    )
    assert np.array_equal(
        run_mujoco(home, rest, duration=0.05).q,
        run_mujoco(home, rest, duration=0.05, integrator="implicitfast", coulomb=False).q,
    )


def test_tab_completion_and_the_tooltip_offer_the_options():
    """What a student's notebook shows (IPython completes through jedi)."""
    names = {"writing": ml.marker.writing, "open_loop": ml.open_loop}
    done = jedi.Interpreter('writing.plan_writing("HI", spe', [names]).complete()
    assert "speed=" in [c.name for c in done]
    (tip,) = jedi.Interpreter("open_loop.run_derived(", [names]).get_signatures()
    assert {"q0", "duration", "dt", "integrator", "coulomb", "fingers"} <= {p.name for p in tip.params}


def test_the_decorator_refuses_what_it_cannot_show():
    @dataclasses.dataclass
    class NoDefault:
        """Attributes:
        x: a number.
        """

        x: float

    with pytest.raises(TypeError, match="needs a default"):
        keyword_options(NoDefault, "o")
    with pytest.raises(TypeError, match="needs a dataclass"):
        keyword_options(dict, "o")
    with pytest.raises(TypeError, match=r"both have \['speed'\]"):
        keyword_options(Toy, "toy")(lambda speed, *, toy: None)
