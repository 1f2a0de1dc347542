"""What the API fuzzers (``test_api_fuzz.py``, ``test_api_fuzz_methods.py``) feed the kit:
random shapes and dtypes, and the values that break code (NaN, +-inf, 1e300, empty arrays,
strings, nested and ragged lists, complex numbers, booleans, None), with well-formed ones
(joint angles inside the limits, rotations, points in reach) so that calls also get past the
checks; and ``finite``, the property every answer must have."""

import warnings

import numpy as np
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import meiosis_lab as ml

SPECIAL = [np.nan, np.inf, -np.inf, 1e300, -1e300, 1e-300, 0.0, -0.0, 1e9, 1e10]
numbers = st.one_of(
    st.sampled_from(SPECIAL),
    st.floats(-10, 10),
    st.floats(-1e4, 1e4),
    st.floats(allow_nan=True, allow_infinity=True),
)
SHAPES = [
    (),
    (0,),
    (1,),
    (2,),
    (3,),
    (6,),
    (3, 3),
    (2, 3),
    (2, 6),
    (6, 2),
    (0, 6),
    (2, 3, 3),
    (0, 3, 3),
    (4, 3),
    (2, 2, 6),
    (1, 6, 2),
]
DTYPES = [np.float64, np.float32, np.int64, np.complex128, np.bool_, np.uint8]


def _cast(array, dtype):
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return array.astype(dtype)


arrays = st.builds(
    _cast, hnp.arrays(np.float64, st.sampled_from(SHAPES), elements=numbers), st.sampled_from(DTYPES)
)
LIMITS = ml.load_model().limits
joint_angles = hnp.arrays(np.float64, 6, elements=st.floats(0, 1)).map(
    lambda u: LIMITS[:, 0] + u * (LIMITS[:, 1] - LIMITS[:, 0])
)
rotations = st.tuples(*[st.floats(-np.pi, np.pi)] * 3).map(lambda a: ml.rpy_to_matrix(*a))
points = hnp.arrays(np.float64, 3, elements=st.floats(-0.6, 0.8))
values = st.one_of(
    arrays,
    arrays.map(lambda a: a.tolist()),  # nested lists
    st.lists(st.lists(numbers, max_size=4), min_size=1, max_size=4),  # ragged lists
    numbers,
    st.integers(-3, 3000),
    st.sampled_from([10**12, -1, True, None]),
    st.complex_numbers(max_magnitude=10),
    st.text(max_size=6),
    st.sampled_from(["down", "toward", "marker_tip", "dexterous", "1.5", "nan"]),
    joint_angles,
    rotations,
    points,
    points.map(lambda p: p * 1e3),
)


def finite(out) -> bool:
    """Every number in ``out`` (arrays, tuples, dicts, dataclasses) is finite."""
    if out is None or isinstance(out, (str, bool)):
        return True
    if isinstance(out, (tuple, list)):
        return all(finite(x) for x in out)
    if isinstance(out, dict):
        return all(finite(x) for x in out.values())
    if hasattr(out, "__dataclass_fields__"):
        return all(finite(getattr(out, f)) for f in out.__dataclass_fields__)
    if isinstance(out, (np.ndarray, np.generic, int, float, complex)):
        array = np.asarray(out)
        return array.dtype.kind not in "fc" or bool(np.isfinite(array).all())
    return True  # an object (ml.equations()'s Dynamics): its methods are fuzzed themselves
