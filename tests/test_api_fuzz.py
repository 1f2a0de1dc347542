"""Every function of the public API, fed anything a student might pass, returns finite values or
raises a ``MeiosisError`` (issue 17.3).

The functions come from the API table (``meiosis_lab.API``), so a function added there is fuzzed
by being listed; the public functions (``__all__``) of the table's modules in ``WALKED_MODULES``
(every module of the table, and ``ink``) and the methods of ``ml.equations()`` are walked too; what is
not called is in ``NOT_FUZZED``, with why.
Arguments are drawn from random shapes and dtypes and from the values that break code: NaN,
+-inf, 1e300, empty arrays, strings, nested and ragged lists, complex numbers, booleans, None,
and well-formed ones (joint angles inside the limits, rotations, points in reach) so that the
calls also get past the checks (``fuzz_values.py``; the classes' methods:
``test_api_fuzz_methods.py``).

The number of examples run per function is printed at the end (``-s`` shows it) and asserted.
"""

import collections
import inspect
import re
import warnings

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import meiosis_lab as ml
from meiosis_lab.errors import MeiosisError
from tests.fuzz_values import finite, values

EXAMPLES = 120  # per function; the whole file runs in about a minute
# Fewer for the modules walked through their ``__all__`` (many functions, some doing IK per
# call), fewer still for the two planners that solve IK along a path (~0.1 s a call).
MODULE_EXAMPLES = {
    "trajectory": 60,
    "servo": 60,
    "writing": 60,
    "write_sim": 60,
    "pick_place": 60,
    "calibration": 60,
    "grip": 60,
    "hardware": 60,
    "dynamics": 30,
    "open_loop": 30,
    "symbolic": 30,
    "grading": 60,
    "ink": 60,
}
FUNCTION_EXAMPLES = {
    "writing.plan_writing": 30,
    "pick_place.plan_pick_place": 30,
    # each accepted call derives or generates code (~0.5 s)
    "symbolic.jacobian": 10,
    "dynamics.dynamics_for": 15,
    "dynamics.dynamic_numbers": 15,
}

# Functions of the table (or of its pure modules) the fuzzer does not call, and why.
NOT_FUZZED = {
    "load_model": "reads the MJCF file its argument names (tests/test_model.py)",
    "workspace.cross_section": "one call takes seconds; its arguments: tests/test_api.py",
    "workspace.dexterous_shell": "calls cross_section",
    "workspace.limit_study": "calls cross_section 14 times",
    "workspace.plot_cross_section": "draws with matplotlib",
    "write_sim.simulate_writing": "runs a live MuJoCo simulation for seconds "
    "(tests/test_write_sim.py tests its bad input)",
    "hardware.emulate": "serves an emulated bus until SIGTERM: fuzzed in a worker process by "
    "test_api_fuzz_hardware.py",
    "hardware.scan": "opens the serial port it names: fuzzed against an emulated bus by "
    "test_api_fuzz_hardware.py",
    "symbolic.ik_program": "derives and generates the IK program, seconds a call: fuzzed with "
    "fewer examples by test_api_fuzz_slow.py",
    "viz.teach": "starts a meshcat server a call: fuzzed with fewer examples by test_api_fuzz_slow.py "
    "(Teach's methods: test_api_fuzz_methods.py)",
}
WALKED_MODULES = (
    "accuracy",
    "workspace",
    "trajectory",
    "servo",
    "writing",
    "write_sim",
    "pick_place",
    "calibration",
    "grip",
    "hardware",
    "dynamics",
    "open_loop",
    "symbolic",
    "grading",
    "viz",
    "ink",
    "marker",
)  # ink: write_sim's, not in the table
METHODS = ("H", "bias", "d", "G", "potential", "kinetic", "energy", "friction", "inverse", "forward")


def _targets() -> dict:
    found = {}
    for name, (_, attribute) in ml.API.items():
        value = getattr(ml, name)
        if attribute is not None and inspect.isfunction(value):
            found[name] = value
    for module in WALKED_MODULES:
        mod = getattr(ml.marker if module in ml.marker.__all__ else ml, module)  # writing: marker/
        for name in mod.__all__:
            value = getattr(mod, name)
            if inspect.isfunction(value):
                found[f"{module}.{name}"] = value
    equations = ml.equations()
    for name in METHODS:
        found[f"equations().{name}"] = getattr(equations, name)
    return {k: v for k, v in found.items() if k not in NOT_FUZZED}


TARGETS = _targets()


def test_every_module_of_the_api_table_is_walked():
    modules = {name for name, (_, attribute) in ml.API.items() if attribute is None}
    assert modules and not modules - set(WALKED_MODULES)


COUNTS: collections.Counter = collections.Counter()


def _parameters(function):
    """Required parameters, and optional ones (all but an optional ``model``), of
    ``function``."""
    required, optional = [], []
    for p in inspect.signature(function).parameters.values():
        if p.kind in (p.VAR_POSITIONAL, p.VAR_KEYWORD) or (p.name == "model" and p.default is not p.empty):
            continue
        (required if p.default is p.empty else optional).append(p.name)
    return required, optional


def _examples(name: str) -> int:
    """Examples the fuzzer runs for the function ``name``."""
    module = name.split(".")[0]
    return FUNCTION_EXAMPLES.get(name, MODULE_EXAMPLES.get(module, EXAMPLES))


@pytest.mark.parametrize("name", sorted(TARGETS))
def test_any_input_gives_finite_values_or_a_kit_error(name):
    function = TARGETS[name]
    required, optional = _parameters(function)

    @settings(
        max_examples=_examples(name), deadline=None, database=None, suppress_health_check=list(HealthCheck)
    )
    @given(st.fixed_dictionaries(dict.fromkeys(required, values), optional=dict.fromkeys(optional, values)))
    def run(kwargs):
        COUNTS[name] += 1
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # numpy's warnings fail the test
            warnings.simplefilter("ignore", ml.MeiosisWarning)  # the kit's own are advice
            try:
                out = function(**kwargs)
            except MeiosisError:
                return
        assert finite(out), f"{name}({kwargs!r}) returned {out!r}"

    run()


def test_examples_per_function_are_reported():
    """The closing note's figures: how many examples each function got (run after the rest)."""
    if not COUNTS:
        pytest.skip("run together with the fuzz tests")
    width = max(map(len, COUNTS))
    lines = [f"{name:<{width}}  {COUNTS[name]}" for name in sorted(COUNTS)]
    print(
        f"\nexamples per function ({len(COUNTS)} functions, {sum(COUNTS.values())} calls):\n"
        + "\n".join(lines)
    )
    few = {n: c for n, c in COUNTS.items() if c < _examples(n) and any(_parameters(TARGETS[n]))}
    assert not few, few  # (a function without parameters runs once)


@pytest.mark.parametrize(
    "call, named",
    [
        (lambda: ml.hardware.emulate("ids=1..7"), "config"),
        (lambda: ml.symbolic.ik_program({"l9": 0.1}), "a key of numbers"),
        (lambda: ml.symbolic.ik_program({"l1": float("nan")}), "numbers['l1']"),
        (lambda: ml.symbolic.ik_program(limits=[[0, 1]] * 5), "limits"),
        (lambda: ml.symbolic.ik_program(tol="tight"), "tol"),
        (lambda: ml.viz.teach(rate=float("inf")), "rate"),
        (lambda: ml.viz.teach(arm="SimArm"), "arm"),
    ],
)
def test_the_functions_not_fuzzed_check_their_arguments(call, named):
    with pytest.raises(ml.InputError, match=rf"^{re.escape(named)} must be"):
        call()
