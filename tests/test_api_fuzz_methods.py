"""Every public method of the classes a lab constructs, fed anything a student might pass,
returns finite values or raises a ``MeiosisError`` (issue 17.3, the methods).

The classes are those of the API table (``SimArm``, ``RealArm``, ``ArmModel``; ``Arm`` is
abstract and its methods are walked through both arms; ``PoseVector`` is a numpy array) and
of the modules a lab uses (``viz.Viewer``, ``viz.Teach``, ``viz.Waypoints``,
``hardware.Calibrator``). One instance of each is made cheaply: ``SimArm`` without the scene,
``RealArm`` and ``Calibrator`` over the loopback double (``LoopbackHandler``: dynamixel-sdk's
real packet code against emulated servos in memory, here servos that reach their goals at
once, and a virtual clock, so a move takes no wall time), ``Viewer`` with its meshcat server
and no browser, ``Teach`` on that viewer without an arm. Their public methods and properties
are walked with the values of ``fuzz_values.py``.

Two more properties: on the real arm, an ``InputError`` leaves the bus silent (no packet at
all) and any refusal sends nothing that writes; and a call that the checks let through but
that would run for long (a legal ten-minute move) is stopped after a budget of simulator steps
or bus packets, counted as "ran long" (its arguments were accepted, which is what a bad input
must not be). The examples per method are printed at the end (``-s``) and asserted.
"""

import collections
import contextlib
import functools
import inspect
import sys
import time
import warnings

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import meiosis_lab as ml
from meiosis_lab.errors import InputError, JointLimitError, MeiosisError
from tests.fuzz_values import finite, values

EXAMPLES = 20  # per method
METHOD_EXAMPLES = {
    "Viewer.static_html": 5,
    "Viewer.export_html": 10,
    "Viewer.animate": 15,
    "Teach.replay": 15,
}
NOT_WALKED = {
    "close": "ends the instance (each class's own tests close it twice)",
    "show": "displays in a notebook (Viewer.iframe, walked, makes its HTML)",
    "Teach.widget": "the ipywidgets panel (tests/test_viz_pendant.py)",
    "Teach.ui": "the ipywidgets panel (tests/test_viz_pendant.py)",
    "SimArm.model": "the deprecated old name of mj_model (tests/test_deprecated.py)",
    "RealArm.model": "the deprecated old name of arm_model (tests/test_deprecated.py)",
}
STEP_BUDGET = 3000  # simulator steps a call may take here (6 s of simulated time)
PACKET_BUDGET = 4000  # bus packets a call may send here
WRITES = {3, 4, 5, 6, 0x83}  # WRITE, REG_WRITE, ACTION, RESET, SYNC_WRITE
COUNTS: collections.Counter = collections.Counter()
RAN_LONG: collections.Counter = collections.Counter()


class RanLong(Exception):
    """Raised by the budgets: the call was accepted and would have run long."""


# -- the instances -----------------------------------------------------------------------------
class VirtualClock:
    """``time`` for the hardware modules: ``sleep`` advances ``monotonic`` without waiting."""

    def __init__(self):
        self.now = time.monotonic()

    def monotonic(self):
        self.now += 1e-6  # a read takes a little time, so polling loops end
        return self.now

    perf_counter = time_ = monotonic

    def sleep(self, seconds):
        self.now += max(0.0, float(seconds))

    def __getattr__(self, name):
        return getattr(time, name)


@contextlib.contextmanager
def virtual_time():
    """Every ``meiosis_lab.hardware`` module's ``time`` replaced by one ``VirtualClock``."""
    clock, patched = VirtualClock(), []
    for name, module in list(sys.modules.items()):
        if name.startswith("meiosis_lab.hardware") and getattr(module, "time", None) is time:
            module.time = clock
            patched.append(module)
    try:
        yield clock
    finally:
        for module in patched:
            module.time = time


def instant_servos():
    """Seven emulated AX-12As at the home pose whose present position becomes the goal at once,
    behind a ``LoopbackHandler`` that counts its packets against ``PACKET_BUDGET``."""
    from meiosis_lab.hardware import ServoMounting
    from meiosis_lab.hardware.driver.control_table import ControlTable as CT
    from meiosis_lab.hardware.emulator.emulated_servo import EmulatedServo
    from tests.loopback import LoopbackHandler

    class Instant(LoopbackHandler):
        budget = None  # packets left in this call, or None

        def writePort(self, packet):
            if self.budget is not None:
                self.budget -= 1
                if self.budget < 0:
                    raise RanLong()
            written = super().writePort(packet)
            for servo in self.servos:
                servo.put(CT.PRESENT_POSITION, servo.get(CT.GOAL_POSITION))
            return written

    model = ml.load_model()
    joints = ServoMounting.default(model).joints(model)
    servos = []
    for k, joint in enumerate(joints):
        servo = EmulatedServo(k + 1)
        angle = model.home[k] if k < 6 else (joint.lower + joint.upper) / 2
        servo.put(CT.PRESENT_POSITION, joint.ticks(angle))
        servo.put(CT.GOAL_POSITION, joint.ticks(angle))
        servos.append(servo)
    return Instant(servos)


@pytest.fixture(scope="module")
def instances(tmp_path_factory):
    """``{class name: instance}``, made once, closed at the end; the work folder is a fresh
    temporary one (``export_html``, ``save`` and friends write where they are told)."""
    from meiosis_lab.hardware import Calibrator
    from meiosis_lab.hardware.driver.bus import Bus
    from meiosis_lab.viz import Teach, Viewer, Waypoints

    folder = tmp_path_factory.mktemp("fuzz-methods")
    with pytest.MonkeyPatch.context() as mp, virtual_time(), warnings.catch_warnings():
        warnings.simplefilter("ignore", ml.MeiosisWarning)
        mp.chdir(folder)
        sim = ml.SimArm(scene=False, record=False, settle=0.0, timeout=0.5)
        handler = instant_servos()
        real = ml.RealArm("loopback", handler=handler, timeout=0.5)
        bus = Bus("loopback", handler=instant_servos())
        viewer = Viewer()
        made = {
            "SimArm": sim,
            "RealArm": real,
            "ArmModel": ml.load_model(),
            "Viewer": viewer,
            "Teach": Teach(viewer=viewer),
            "Waypoints": Waypoints(),
            "Calibrator": Calibrator(bus, ml.load_model()),
        }
        made["Waypoints"].add(ml.load_model().home, 30.0)
        try:
            yield made
        finally:
            made["Teach"].close()
            viewer.close()
            real.close()
            bus.close()


def _classes() -> dict:
    from meiosis_lab.hardware import Calibrator
    from meiosis_lab.viz import Teach, Viewer, Waypoints

    return {
        "SimArm": ml.SimArm,
        "RealArm": ml.RealArm,
        "ArmModel": ml.ArmModel,
        "Viewer": Viewer,
        "Teach": Teach,
        "Waypoints": Waypoints,
        "Calibrator": Calibrator,
    }


CLASSES = _classes()


def _members() -> list:
    """``(class name, member name)`` of every public method and property walked."""
    out = []
    for cls_name, cls in CLASSES.items():
        for name in dir(cls):
            member = inspect.getattr_static(cls, name)
            if name.startswith("_") or name in NOT_WALKED or f"{cls_name}.{name}" in NOT_WALKED:
                continue
            if inspect.isfunction(member) or isinstance(member, (property, functools.cached_property)):
                out.append((cls_name, name))
    return out


MEMBERS = _members()


def test_every_class_of_the_api_table_is_walked_or_said_why_not():
    walked = {c for c, _ in MEMBERS}
    classes = [
        name
        for name, (_, attribute) in ml.API.items()
        if attribute is not None
        and inspect.isclass(getattr(ml, name))
        and not issubclass(getattr(ml, name), BaseException)
    ]
    assert {"SimArm", "RealArm", "ArmModel"} <= set(classes)
    assert not [n for n in classes if n not in walked and n not in ("Arm", "PoseVector")]


def _parameters(function):
    """Required and optional parameters of ``function``, without ``self`` and without an old
    metre spelling beside its ``_mm`` replacement (``width``, ``widths``: deprecated, they warn;
    tests/test_deprecated.py tests them)."""
    required, optional = [], []
    parameters = list(inspect.signature(function).parameters.values())[1:]  # not self
    names = {p.name for p in parameters}
    for p in parameters:
        if p.kind in (p.VAR_POSITIONAL, p.VAR_KEYWORD) or f"{p.name}_mm" in names:
            continue
        (required if p.default is p.empty else optional).append(p.name)
    return required, optional


def _budget(instance):
    """Arm the step or packet budget of ``instance`` for one call; returns a disarming function."""
    if isinstance(instance, ml.SimArm):
        left = [STEP_BUDGET]

        def count(data):
            left[0] -= 1
            if left[0] < 0:
                raise RanLong()

        instance.observers.append(count)
        return lambda: instance.observers.remove(count)
    handler = getattr(getattr(instance, "bus", None), "_port", None)
    if handler is not None and hasattr(handler, "budget"):
        handler.budget = PACKET_BUDGET
        return lambda: setattr(handler, "budget", None)
    return lambda: None


def _examples(key: str) -> int:
    return METHOD_EXAMPLES.get(key, EXAMPLES)


@pytest.mark.parametrize("cls_name, name", MEMBERS, ids=[f"{c}.{n}" for c, n in MEMBERS])
def test_any_input_gives_finite_values_or_a_kit_error(instances, cls_name, name, tmp_path, monkeypatch):
    instance = instances[cls_name]
    key = f"{cls_name}.{name}"
    member = inspect.getattr_static(type(instance), name)
    monkeypatch.chdir(tmp_path)
    if not callable(member) or isinstance(member, property):  # a property: read it
        with virtual_time(), warnings.catch_warnings():
            warnings.simplefilter("error")
            warnings.simplefilter("ignore", ml.MeiosisWarning)
            try:
                out = getattr(instance, name)
            except MeiosisError:
                out = None
        COUNTS[key] += 1
        assert finite(out), f"{key} is {out!r}"
        return
    function = getattr(type(instance), name)
    required, optional = _parameters(function)
    sent = getattr(getattr(getattr(instance, "bus", None), "_port", None), "sent", None)

    @settings(
        max_examples=_examples(key), deadline=None, database=None, suppress_health_check=list(HealthCheck)
    )
    @given(st.fixed_dictionaries(dict.fromkeys(required, values), optional=dict.fromkeys(optional, values)))
    def run(kwargs):
        COUNTS[key] += 1
        if getattr(instance, "stopped", False):
            with virtual_time():
                instance.resume()  # an emergency stop from an earlier example
        before = len(sent) if sent is not None else 0
        disarm = _budget(instance)
        with virtual_time(), warnings.catch_warnings():
            warnings.simplefilter("error")  # numpy's warnings fail the test
            warnings.simplefilter("ignore", ml.MeiosisWarning)  # the kit's own are advice
            try:
                out = getattr(instance, name)(**kwargs)
            except RanLong:
                RAN_LONG[key] += 1
                return
            except MeiosisError as exc:
                if sent is not None:
                    new = sent[before:]
                    if isinstance(exc, InputError) and not isinstance(exc, JointLimitError):
                        assert not new, f"{key}({kwargs!r}) sent {len(new)} packets: {exc}"
                    elif isinstance(exc, (InputError, JointLimitError)):
                        assert not [p for p in new if p[4] in WRITES], (
                            f"{key}({kwargs!r}) was refused ({exc}) after writing"
                        )
                return
            finally:
                disarm()
        assert finite(out), f"{key}({kwargs!r}) returned {out!r}"

    run()


def test_examples_per_method_are_reported():
    """The closing note's figures: how many examples each method got (run after the rest)."""
    if not COUNTS:
        pytest.skip("run together with the fuzz tests")
    width = max(map(len, COUNTS))
    lines = [
        f"{k:<{width}}  {COUNTS[k]}" + (f"  ({RAN_LONG[k]} ran long)" if RAN_LONG[k] else "")
        for k in sorted(COUNTS)
    ]
    print(
        f"\nexamples per method ({len(COUNTS)} methods and properties, "
        f"{sum(COUNTS.values())} calls):\n" + "\n".join(lines)
    )
    few = {}
    for key, count in COUNTS.items():
        cls_name, name = key.split(".")
        member = inspect.getattr_static(CLASSES[cls_name], name)
        if callable(member) and not isinstance(member, property):
            if any(_parameters(getattr(CLASSES[cls_name], name))) and count < _examples(key):
                few[key] = count
    assert not few, few
