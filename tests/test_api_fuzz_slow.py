"""The slow public functions, fuzzed with few examples (issue 17.3): ``symbolic.ik_program``
(an accepted call derives and generates the IK program, seconds) and ``viz.teach`` (an
accepted call starts a meshcat server, which the test stops again).

As in ``test_api_fuzz.py``, every call either returns finite values or raises a
``MeiosisError``; the arguments come from ``fuzz_values.py``, with well-formed ones (the
model's lengths and limits, a recording rate) so that some calls get past the checks. The
examples each function got are printed (``-s``) and asserted. Both stay under about 30 s.
"""

import collections
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import meiosis_lab as ml
from meiosis_lab.errors import MeiosisError
from tests.fuzz_values import finite, numbers, values

EXAMPLES = {"symbolic.ik_program": 20, "viz.teach": 12}
COUNTS: collections.Counter = collections.Counter()
ACCEPTED: collections.Counter = collections.Counter()  # calls that got past the checks
MODEL = ml.load_model()
LENGTH_NAMES = ["lb", "l1", "l2", "l3", "l4", "l5", "l9", "tip"]


def _half(good, bad=values):
    """Well-formed ``good`` values half the time, else anything from ``fuzz_values``."""
    return st.booleans().flatmap(lambda ok: good if ok else bad)


length_numbers = st.one_of(
    st.dictionaries(st.sampled_from(LENGTH_NAMES), st.one_of(values, numbers), max_size=3),
    st.just(dict(MODEL.lengths)),  # well-formed: the model's own
    st.floats(0.5, 2.0).map(lambda k: {n: v * k for n, v in MODEL.lengths.items()}),
)
ARGUMENTS = {
    "symbolic.ik_program": {
        "numbers": _half(length_numbers),
        "limits": _half(st.just(MODEL.limits.copy())),
        "tol": _half(st.floats(0.0, 0.1)),
    },
    "viz.teach": {"arm": _half(st.none()), "viewer": _half(st.none()), "rate": _half(st.floats(0.1, 100.0))},
}


def _call(name: str, kwargs: dict):
    """The call's answer, or None after a ``MeiosisError``; numpy's warnings (overflow, invalid
    value, a complex number cast) fail the test, the libraries' deprecations do not."""
    function = {"symbolic.ik_program": ml.symbolic.ik_program, "viz.teach": ml.viz.teach}[name]
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        warnings.simplefilter("error", np.exceptions.ComplexWarning)
        try:
            return function(**kwargs)
        except MeiosisError:
            return None


def _program_is_finite(out) -> bool:
    """An accepted ``ik_program``: every number in its assignments and guards (the lengths,
    limits and tolerance substituted) is finite."""
    program, outputs = out
    exprs = [e for _, e in program.assignments] + list(program.guards) + list(outputs)
    return all(atom.is_finite for e in exprs for atom in e.atoms() if atom.is_Number)


@pytest.mark.parametrize("name", sorted(ARGUMENTS))
def test_a_slow_function_gives_finite_values_or_a_kit_error(name):
    made = []

    @settings(
        max_examples=EXAMPLES[name], deadline=None, database=None, suppress_health_check=list(HealthCheck)
    )
    @given(st.fixed_dictionaries({}, optional=ARGUMENTS[name]))
    def run(kwargs):
        COUNTS[name] += 1
        out = _call(name, kwargs)
        if out is None:
            return
        ACCEPTED[name] += 1
        if name == "viz.teach":
            made.append(out)
            out.close()
            out.viewer.close()
            assert finite(out.q) and finite(out.vector), f"teach({kwargs!r}): {out.q}, {out.vector}"
        else:
            assert _program_is_finite(out), f"ik_program({kwargs!r}) has a non-finite number"

    try:
        run()
    finally:
        for teach in made:
            teach.close()
            teach.viewer.close()
    servers = [t.viewer._server for t in made if t.viewer._server is not None]
    assert not [s for s in servers if s.running], "a pendant's meshcat server was left running"


def test_examples_per_slow_function_are_reported():
    """The closing note's figures for the slow functions (run after the rest)."""
    if not COUNTS:
        pytest.skip("run together with the fuzz tests")
    print(
        "\nexamples per slow function (accepted): "
        + ", ".join(f"{n} {c} ({ACCEPTED[n]})" for n, c in sorted(COUNTS.items()))
    )
    assert all(COUNTS[n] >= EXAMPLES[n] for n in COUNTS), COUNTS
    assert all(ACCEPTED[n] for n in COUNTS), f"no call got past the checks: {ACCEPTED}"


def test_the_program_check_sees_a_non_finite_number():
    """The property is live: a program with an infinite or NaN number in it is caught."""
    import sympy

    from meiosis_lab.codegen import Program

    x = sympy.Symbol("x")
    for bad, ok in ((sympy.Float(1.5), True), (sympy.oo, False), (sympy.nan, False)):
        program = Program([x])
        out = program.let(sympy.sin(x) * bad + 1, "y")
        assert _program_is_finite((program, [out])) is ok, bad
