"""Every function of the public API, fed anything a student might pass, returns finite values or
raises a ``MeiosisError`` (issue 17.3).

The functions come from the API table (``meiosis_lab.API``), so a function added there is fuzzed
by being listed; the public functions (``__all__``) of the table's modules in ``WALKED_MODULES``
(accuracy, workspace, trajectory, servo, writing, write_sim, pick_place, calibration, grip) and
the methods of ``ml.equations()`` are walked too; what is not called is in ``NOT_FUZZED``, with why.
Arguments are drawn from random shapes and dtypes and from the values that break code: NaN,
+-inf, 1e300, empty arrays, strings, nested and ragged lists, complex numbers, booleans, None,
and well-formed ones (joint angles inside the limits, rotations, points in reach) so that the
calls also get past the checks.

The number of examples run per function is printed at the end (``-s`` shows it) and asserted.
"""

import collections
import inspect
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import meiosis_lab as ml
from meiosis_lab.errors import MeiosisError

EXAMPLES = 120  # per function; the whole file runs in about a minute
# Fewer for the modules walked through their ``__all__`` (many functions, some doing IK per
# call), fewer still for the two planners that solve IK along a path (~0.1 s a call).
MODULE_EXAMPLES = {"trajectory": 60, "servo": 60, "writing": 60, "write_sim": 60,
                   "pick_place": 60, "calibration": 60, "grip": 60}
FUNCTION_EXAMPLES = {"writing.plan_writing": 30, "pick_place.plan_pick_place": 30}

# Functions of the table (or of its pure modules) the fuzzer does not call, and why.
NOT_FUZZED = {
    "load_model": "reads the MJCF file its argument names (tests/test_model.py)",
    "workspace.cross_section": "one call takes seconds; its arguments: tests/test_api.py",
    "workspace.dexterous_shell": "calls cross_section",
    "workspace.limit_study": "calls cross_section 14 times",
    "workspace.plot_cross_section": "draws with matplotlib",
    "write_sim.simulate_writing": "runs a live MuJoCo simulation for seconds "
                                  "(tests/test_write_sim.py tests its bad input)",
}
WALKED_MODULES = ("accuracy", "workspace", "trajectory", "servo", "writing", "write_sim",
                "pick_place", "calibration", "grip")
METHODS = ("H", "bias", "d", "G", "potential", "kinetic", "energy", "friction", "inverse",
           "forward")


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
COUNTS: collections.Counter = collections.Counter()

SPECIAL = [np.nan, np.inf, -np.inf, 1e300, -1e300, 1e-300, 0.0, -0.0, 1e9, 1e10]
numbers = st.one_of(st.sampled_from(SPECIAL), st.floats(-10, 10), st.floats(-1e4, 1e4),
                    st.floats(allow_nan=True, allow_infinity=True))
SHAPES = [(), (0,), (1,), (2,), (3,), (6,), (3, 3), (2, 3), (2, 6), (6, 2), (0, 6), (2, 3, 3),
          (0, 3, 3), (4, 3), (2, 2, 6), (1, 6, 2)]
DTYPES = [np.float64, np.float32, np.int64, np.complex128, np.bool_, np.uint8]


def _cast(array, dtype):
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return array.astype(dtype)


arrays = st.builds(_cast, hnp.arrays(np.float64, st.sampled_from(SHAPES), elements=numbers),
                   st.sampled_from(DTYPES))
LIMITS = ml.load_model().limits
joint_angles = hnp.arrays(np.float64, 6, elements=st.floats(0, 1)).map(
    lambda u: LIMITS[:, 0] + u * (LIMITS[:, 1] - LIMITS[:, 0]))
rotations = st.tuples(*[st.floats(-np.pi, np.pi)] * 3).map(lambda a: ml.rpy_to_matrix(*a))
points = hnp.arrays(np.float64, 3, elements=st.floats(-0.6, 0.8))
values = st.one_of(
    arrays,
    arrays.map(lambda a: a.tolist()),                                   # nested lists
    st.lists(st.lists(numbers, max_size=4), min_size=1, max_size=4),    # ragged lists
    numbers, st.integers(-3, 3000), st.sampled_from([10**12, -1, True, None]),
    st.complex_numbers(max_magnitude=10), st.text(max_size=6),
    st.sampled_from(["down", "toward", "marker_tip", "dexterous", "1.5", "nan"]),
    joint_angles, rotations, points, points.map(lambda p: p * 1e3),
)


def _finite(out) -> bool:
    """Every number in ``out`` (arrays, tuples, dicts, dataclasses) is finite."""
    if out is None or isinstance(out, (str, bool)):
        return True
    if isinstance(out, (tuple, list)):
        return all(_finite(x) for x in out)
    if isinstance(out, dict):
        return all(_finite(x) for x in out.values())
    if hasattr(out, "__dataclass_fields__"):
        return all(_finite(getattr(out, f)) for f in out.__dataclass_fields__)
    if isinstance(out, (np.ndarray, np.generic, int, float, complex)):
        array = np.asarray(out)
        return array.dtype.kind not in "fc" or bool(np.isfinite(array).all())
    return True  # an object (ml.equations()'s Dynamics): its methods are fuzzed themselves


def _parameters(function):
    """Required parameters, and optional ones (all but an optional ``model``), of
    ``function``."""
    required, optional = [], []
    for p in inspect.signature(function).parameters.values():
        if p.kind in (p.VAR_POSITIONAL, p.VAR_KEYWORD) or (
                p.name == "model" and p.default is not p.empty):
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

    @settings(max_examples=_examples(name), deadline=None, database=None,
              suppress_health_check=list(HealthCheck))
    @given(st.fixed_dictionaries({k: values for k in required},
                                 optional={k: values for k in optional}))
    def run(kwargs):
        COUNTS[name] += 1
        with warnings.catch_warnings():
            warnings.simplefilter("error")                      # numpy's warnings fail the test
            warnings.simplefilter("ignore", ml.MeiosisWarning)  # the kit's own are advice
            try:
                out = function(**kwargs)
            except MeiosisError:
                return
        assert _finite(out), f"{name}({kwargs!r}) returned {out!r}"

    run()


def test_examples_per_function_are_reported():
    """The closing note's figures: how many examples each function got (run after the rest)."""
    if not COUNTS:
        pytest.skip("run together with the fuzz tests")
    width = max(map(len, COUNTS))
    lines = [f"{name:<{width}}  {COUNTS[name]}" for name in sorted(COUNTS)]
    print(f"\nexamples per function ({len(COUNTS)} functions, {sum(COUNTS.values())} calls):\n"
          + "\n".join(lines))
    few = {n: c for n, c in COUNTS.items() if c < _examples(n) and any(_parameters(TARGETS[n]))}
    assert not few, few  # (a function without parameters runs once)
