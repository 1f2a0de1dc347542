"""The one input check, ``meiosis_lab.checks.as_array``: each kind of bad input gets an
``InputError`` that names the argument, what it got and what it expects."""

import numpy as np
import pytest

from meiosis_lab import checks
from meiosis_lab.errors import InputError


@pytest.mark.parametrize(
    "value, got",
    [
        ("1, 2, 3", "the text '1, 2, 3'"),
        ([[1, 2, 3], [4, 5]], "not a rectangular block"),
        ([1 + 2j, 0, 0], "complex numbers"),
        ([True, False, True], "True/False"),
        ([1, 2], "shape (2,)"),
        ([1, np.nan, 3], "nan at index (1,)"),
        ([1, 2, -np.inf], "-inf at index (2,)"),
        ([1, 2, 1e300], "too large to compute"),
        ([None, 1, 2], "not numbers"),
        ({"x": 1}, "not numbers"),
    ],
)
def test_bad_input_names_the_argument_what_it_got_and_what_it_expects(value, got):
    with pytest.raises(InputError) as info:
        checks.as_array("the tool point p", value, (3,), "a point [m]")
    message = str(info.value)
    assert message.startswith("the tool point p must be a point [m] of shape (3,)"), message
    assert got in message, message


@pytest.mark.parametrize(
    "shape, good, bad",
    [
        ((..., 6), [(6,), (2, 6), (0, 6), (2, 3, 6)], [(), (5,), (6, 2)]),
        ((None, 3), [(0, 3), (4, 3)], [(3,), (2, 2, 3)]),
        ((), [()], [(1,), (3,)]),
    ],
)
def test_shapes(shape, good, bad):
    for s in good:
        assert checks.as_array("x", np.zeros(s), shape).shape == s
    for s in bad:
        with pytest.raises(InputError, match="x must be"):
            checks.as_array("x", np.zeros(s), shape)


def test_good_input_comes_back_as_floats_without_a_copy():
    q = np.arange(6.0)
    assert checks.as_array("q", q, (..., 6)) is q
    out = checks.as_array("q", [1, 2, 3], (3,))
    assert out.dtype == np.float64 and out.tolist() == [1.0, 2.0, 3.0]


def test_numbers_and_flags():
    assert checks.as_number("jaw", 3) == 3.0
    with pytest.raises(InputError, match=r"ticks must be .* in \[0, 10\]; got 11"):
        checks.as_number("ticks", 11, "a number of ticks", 0, 10)
    assert checks.as_flag("friction", np.bool_(False)) is False
    with pytest.raises(InputError, match="friction must be True or False"):
        checks.as_flag("friction", "yes")


def test_texts_choices_paths_and_instances(tmp_path):
    assert checks.as_text("font", "futural") == "futural"
    with pytest.raises(InputError, match="comment must be a text, got 3"):
        checks.as_text("comment", 3)
    assert checks.as_choice("kind", "cubic", {"cubic", "quintic"}) == "cubic"
    with pytest.raises(InputError, match=r"kind must be one of \['cubic', 'quintic'\], got 'q'"):
        checks.as_choice("kind", "q", {"cubic", "quintic"})
    with pytest.raises(InputError, match="kind must be one of"):
        checks.as_choice("kind", ["cubic"], {"cubic"})  # unhashable: no TypeError
    assert checks.as_path("path", tmp_path) == tmp_path
    assert str(checks.as_path("path", "run.csv")) == "run.csv"
    for bad in ("", "a\0b", 3.0, None, b"run.csv"):
        with pytest.raises(InputError, match="path must be the path of a file"):
            checks.as_path("path", bad)
    assert checks.as_instance("x", None, int, "an int", allow_none=True) is None
    with pytest.raises(InputError, match="traj must be a Trajectory, got 'abc'"):
        checks.as_instance("traj", "abc", float, "a Trajectory")


def test_a_number_above_its_low_end():
    assert checks.as_number("dt", 0.1, "a time step [s]", 0.0, 1.0, above=True) == 0.1
    with pytest.raises(InputError, match=r"dt must be a time step \[s\] in \(0, 1\]; got 0"):
        checks.as_number("dt", 0.0, "a time step [s]", 0.0, 1.0, above=True)


def test_whole_numbers():
    for good in (3, np.int64(3), 3.0, np.float32(3.0)):
        value = checks.as_integer("id", good, "a servo ID", 0, 253)
        assert value == 3 and type(value) is int
    for bad, got in (
        (3.5, "got 3.5"),
        ("3", "got '3'"),
        (True, "got True"),
        (None, "got None"),
        (np.nan, "got nan"),
        (np.inf, "got inf"),
        ([3], r"got \[3\]"),
        (254, r"in \[0, 253\], got 254"),
        (1e300, r"in \[0, 253\], got 1e\+300"),
    ):
        with pytest.raises(InputError, match=rf"^id must be a servo ID.*{got}\.$"):
            checks.as_integer("id", bad, "a servo ID", 0, 253)


def test_items_and_callables():
    assert checks.as_items("ids", range(3), 5) == (0, 1, 2)
    assert checks.as_items("ids", (i for i in range(3)), 5) == (0, 1, 2)
    endless = iter(int, 1)  # never ends
    for bad, got in (
        (endless, "got more"),
        (range(10**12), "got 1000000000000"),
        ("123", "got '123'"),
        (7, "got 7"),
        ({"a": 1}, "got {'a': 1}"),
    ):
        with pytest.raises(InputError, match=rf"^ids must be a list.*{got}"):
            checks.as_items("ids", bad, 5)
    assert checks.as_callable("f", print, "a function") is print
    assert checks.as_callable("f", None, "a function", allow_none=True) is None
    with pytest.raises(InputError, match=r"^progress must be a function f\(p\), got 'print'"):
        checks.as_callable("progress", "print", "a function f(p)")


def test_a_zero_dimensional_array_is_not_a_list():
    """Found by the fuzz: ``np.array(nan)`` has ``__iter__`` but iterating it raises TypeError."""
    with pytest.raises(InputError, match=r"^strokes must be a list"):
        checks.as_items("strokes", np.array(np.nan), 10)
    assert checks.as_items("strokes", np.zeros((2, 3)), 10)[1].shape == (3,)
