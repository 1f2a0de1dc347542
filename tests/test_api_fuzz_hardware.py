"""``hardware.scan`` and ``hardware.emulate`` in the API fuzz (issue 17): fed anything a student
might pass, each call returns finite values or raises a ``MeiosisError``, and leaves nothing
running: no descriptor (serial port, pseudo-terminal, log file), no thread, no child process,
and ``emulate`` gives back the signal handlers and the scheduling priority it changed.

They are not in ``test_api_fuzz.py``'s walk because one call opens a serial port (``scan``) or
serves an emulated bus until SIGTERM (``emulate``): ``scan`` runs here in the test process
against an emulated bus, a silent pseudo-terminal and paths that are no port; ``emulate`` runs
in one worker process (it raises its own scheduling priority), which a timer stops with SIGTERM
once the port is printed. Besides ``fuzz_values.values``, the strategies draw well-formed
arguments (register speeds, a few IDs, configs of known keys) so that calls get past the checks.
"""

import json
import os
import pickle
import select
import struct
import subprocess
import sys
import threading

import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

import meiosis_lab as ml
from meiosis_lab.errors import MeiosisError
from meiosis_lab.hardware import EmulatedBus
from meiosis_lab.hardware.emulator.emu_config import CONFIG_KEYS
from meiosis_lab.hardware.emulator.emu_priority import POLICIES
from tests.fuzz_values import finite, values

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="ptys and /proc: Linux")

SCAN_EXAMPLES = 40
EMULATE_EXAMPLES = 40
COUNTS = {"hardware.scan": 0, "hardware.emulate": 0}
GOT_THROUGH = {"hardware.scan": 0, "hardware.emulate": 0}  # calls that scanned / served
SPEEDS = [1_000_000, 500_000, 250_000, 117_647, 57_600, 300_000, 9_600]  # 300 000: no AX-12A's


def open_descriptors() -> dict:
    """This process's open descriptors: {fd: what it points at}."""
    found = {}
    for name in os.listdir("/proc/self/fd"):
        try:
            found[int(name)] = os.readlink(f"/proc/self/fd/{name}")
        except OSError:  # the descriptor listdir itself used, closed by now
            pass
    return found


def children() -> list:
    """The process IDs of this process's children."""
    me = os.getpid()
    return [
        p
        for task in os.listdir(f"/proc/{me}/task")
        for p in _read(f"/proc/{me}/task/{task}/children").split()
    ]


def _read(path: str) -> str:
    try:
        with open(path) as f:
            return f.read()
    except OSError:
        return ""


@pytest.fixture(scope="module")
def emulated_port():
    with EmulatedBus() as emu:
        yield emu.port


@pytest.fixture(scope="module")
def silent_port():
    """A pseudo-terminal with nothing behind it (a USB adapter with no servo on it)."""
    import tty

    master, slave = os.openpty()
    tty.setraw(slave)
    yield os.ttyname(slave)
    os.close(master)
    os.close(slave)


def test_scan_gives_hits_or_a_kit_error_and_leaves_no_port_open(emulated_port, silent_port, tmp_path):
    returned, formed = [], []  # what scan returned; whether each example was well formed
    ports = [emulated_port, silent_port]
    well_formed = st.fixed_dictionaries(
        {
            "port": st.sampled_from(ports),
            "baudrates": st.lists(st.sampled_from(SPEEDS[:5]), min_size=1, max_size=2),
            "ids": st.lists(st.integers(1, 8), min_size=1, max_size=3),
        },
        optional={"progress": st.just(lambda p: None), "latency_ms": st.integers(1, 20)},
    )
    anything = st.fixed_dictionaries(
        {
            "port": st.one_of(
                st.sampled_from([*ports, str(tmp_path / "ttyUSB9"), str(tmp_path), os.devnull]), values
            ),
            "baudrates": st.one_of(st.lists(st.sampled_from(SPEEDS), max_size=3), values),
            "ids": st.one_of(st.lists(st.integers(-1, 255), max_size=4), st.sets(st.integers(1, 8)), values),
        },
        optional={"progress": values, "latency_ms": st.one_of(st.integers(-1, 20), values)},
    )

    @settings(
        max_examples=SCAN_EXAMPLES, deadline=None, database=None, suppress_health_check=list(HealthCheck)
    )
    @given(st.one_of(well_formed.map(lambda k: (True, k)), anything.map(lambda k: (False, k))))
    @example((True, {"port": emulated_port, "baudrates": [1_000_000], "ids": [1, 2, 3]}))  # finds three
    @example((True, {"port": silent_port, "baudrates": [1_000_000], "ids": [1]}))  # finds none
    def run(drawn):
        good, kwargs = drawn
        COUNTS["hardware.scan"] += 1
        formed.append(good)
        before, threads, kids = open_descriptors(), threading.active_count(), children()
        try:
            out = ml.hardware.scan(**kwargs)
            returned.append(out)
        except MeiosisError as e:
            assert not good, f"scan({kwargs!r}) refused a well-formed call: {e}"
            out = None
        assert finite(out), f"scan({kwargs!r}) returned {out!r}"
        left = {fd: path for fd, path in open_descriptors().items() if before.get(fd) != path}
        assert not left, f"scan({kwargs!r}) left {left} open"
        assert threading.active_count() == threads and children() == kids  # (the emulator's)

    run()
    GOT_THROUGH["hardware.scan"] = len(returned)
    # every well-formed call scanned (above: hypothesis draws few of them, so two are given),
    # and the emulated bus's servos were found
    assert sum(formed) >= 2 and len(returned) >= sum(formed) and any(len(hits) == 3 for hits in returned)


WORKER = r"""
import json, os, pickle, signal, struct, sys, threading, traceback
from meiosis_lab.errors import MeiosisError
from meiosis_lab.hardware import emulate
from tests.fuzz_values import finite
from tests.test_api_fuzz_hardware import children, open_descriptors

signal.signal(signal.SIGTERM, lambda *_: None)  # a SIGTERM after emulate returned is harmless
results = os.fdopen(int(sys.argv[1]), "w", buffering=1)


class Port:  # emulate prints "port: ..." once it serves: stop it a moment later
    def __init__(self):
        self.text, self.timer = "", None

    def write(self, text):
        self.text += text
        if "port: " in self.text and self.timer is None:
            self.timer = threading.Timer(0.2, os.kill, (os.getpid(), signal.SIGTERM))
            self.timer.start()

    def flush(self):
        pass


def read(n):
    data = b""
    while len(data) < n:
        chunk = os.read(0, n - len(data))
        if not chunk:
            sys.exit(0)
        data += chunk
    return data


while True:
    config = pickle.loads(read(struct.unpack("<I", read(4))[0]))
    fds, threads = open_descriptors(), threading.active_count()
    handlers = [signal.getsignal(s) for s in (signal.SIGTERM, signal.SIGINT)]
    scheduling = (os.sched_getscheduler(0), os.getpriority(os.PRIO_PROCESS, 0))
    sys.stdout = port = Port()
    try:
        out = emulate(config)
        outcome = "finite" if finite(out) else f"returned {out!r}"
    except MeiosisError as exc:
        outcome = "kit error"
    except BaseException:
        outcome = traceback.format_exc()
    finally:
        sys.stdout = sys.__stdout__
    if port.timer is not None:
        port.timer.join()
    left = {fd: p for fd, p in open_descriptors().items() if fds.get(fd) != p}
    result = {
        "outcome": outcome,
        "served": port.timer is not None,
        "left open": left,
        "threads": threading.active_count() - threads,
        "children": children(),
        "handlers kept": [signal.getsignal(s) for s in (signal.SIGTERM, signal.SIGINT)] == handlers,
        "scheduling kept": (os.sched_getscheduler(0), os.getpriority(os.PRIO_PROCESS, 0)) == scheduling,
    }
    results.write(json.dumps(result, default=str) + "\n")
"""

KNOWN = {
    "ids": st.one_of(st.permutations(range(1, 8)), st.lists(st.integers(-2, 260), max_size=8), values),
    "faults": st.one_of(
        st.fixed_dictionaries(
            {},
            optional={
                "drop_rate": st.one_of(st.floats(0, 1), values),
                "delay": st.one_of(st.floats(0, 0.01), values),
                "drop_next": st.dictionaries(
                    st.one_of(st.integers(-1, 255), st.text(max_size=3)), st.integers(-1, 5)
                ),
                "missing": st.one_of(st.lists(st.integers(0, 260), max_size=3), values),
                "seed": st.one_of(st.integers(-5, 2**33), values),
                "bogus": values,
            },
        ),
        values,
    ),
    "supply": st.one_of(st.floats(0, 40), values),
    "adapter_latency": st.one_of(st.floats(0, 0.01), values),
    "overload_after": st.one_of(st.floats(-1, 10), values),
    "overload": st.one_of(st.lists(st.integers(0, 9), max_size=3), values),
    "overheat": st.one_of(st.lists(st.integers(0, 9), max_size=3), values),
    "priority": st.one_of(st.sampled_from(POLICIES), values),
    "control": st.one_of(st.booleans(), values),
    "log": st.one_of(st.sampled_from(["packets.jsonl", ".", "no-such-folder/log.jsonl"]), values),
    "eeprom": st.one_of(st.sampled_from(["eeprom.json", "."]), values),
    "model": st.one_of(st.sampled_from(["arm.xml", "."]), values),
    "calibration": st.one_of(st.sampled_from(["arm.toml", "."]), values),
}
assert set(KNOWN) == set(CONFIG_KEYS)  # a new config key gets a strategy
WELL_FORMED = {  # settings the emulator takes, so that a good share of the calls serve
    "ids": st.permutations(range(1, 8)),
    "faults": st.fixed_dictionaries({}, optional={"drop_rate": st.floats(0, 1), "late": st.floats(0, 0.1)}),
    "supply": st.floats(6, 14),
    "adapter_latency": st.floats(0, 0.005),
    "overload": st.lists(st.integers(1, 7), max_size=2),
    "priority": st.sampled_from(POLICIES),
    "log": st.just("packets.jsonl"),
    "eeprom": st.just("eeprom.json"),
}
configs = st.one_of(
    st.fixed_dictionaries({}, optional=WELL_FORMED),
    st.fixed_dictionaries({}, optional=KNOWN),
    st.dictionaries(st.text(max_size=8), values, max_size=2),
    st.none(),
    values,
)


@pytest.fixture
def worker(tmp_path):
    """The process ``emulate`` runs in (its folder: ``tmp_path``); stopped after the test."""
    read_end, write_end = os.pipe()
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(filter(None, [root, os.environ.get("PYTHONPATH")]))}
    process = subprocess.Popen(
        [sys.executable, "-c", WORKER, str(write_end)],
        stdin=subprocess.PIPE,
        cwd=tmp_path,
        env=env,
        pass_fds=(write_end,),
    )
    os.close(write_end)
    results = os.fdopen(read_end)
    yield process, results
    process.stdin.close()
    try:
        process.wait(timeout=10)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait()
    results.close()


def test_emulate_serves_or_gives_a_kit_error_and_leaves_nothing_running(worker):
    process, results = worker
    served = []

    @settings(
        max_examples=EMULATE_EXAMPLES, deadline=None, database=None, suppress_health_check=list(HealthCheck)
    )
    @given(configs)
    def run(config):
        COUNTS["hardware.emulate"] += 1
        message = pickle.dumps(config)
        process.stdin.write(struct.pack("<I", len(message)) + message)
        process.stdin.flush()
        ready, _, _ = select.select([results], [], [], 120)
        assert ready, f"emulate({config!r}) neither returned nor raised within 120 s"
        result = json.loads(results.readline())
        assert result["outcome"] in ("finite", "kit error"), f"emulate({config!r}): {result['outcome']}"
        assert not result["left open"] and result["threads"] == 0 and not result["children"], (config, result)
        assert result["handlers kept"] and result["scheduling kept"], (config, result)
        served.append(result["served"])

    run()
    GOT_THROUGH["hardware.emulate"] = sum(served)
    assert any(served) and not all(served)  # some configs started the bus, some were refused
    assert process.poll() is None  # the worker lived through every call


def test_examples_per_hardware_function_are_reported():
    """The closing note's figures (run after the two above)."""
    if not any(COUNTS.values()):
        pytest.skip("run together with the fuzz tests")
    print(
        "\nexamples per function (of them past the checks: scanned, served): "
        + ", ".join(f"{k} {v} ({GOT_THROUGH[k]})" for k, v in COUNTS.items())
    )
    assert COUNTS["hardware.scan"] >= SCAN_EXAMPLES and COUNTS["hardware.emulate"] >= EMULATE_EXAMPLES
