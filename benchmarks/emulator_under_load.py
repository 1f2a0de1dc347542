"""How the emulated bus answers on a busy machine, under each scheduling priority it can ask for.

For each policy (``emu_priority.POLICIES`` but ``auto``) an emulator is started, two CPU burners
(plain ``while True`` loops, stopped by their process IDs) run, and the client reads the six
joints' present positions one READ at a time, with one attempt per read, so a reply that misses
the driver's timeout counts as unanswered. Prints, per policy: the reads, how many went
unanswered, and the read time's median, 99th percentile and maximum [ms].

    python benchmarks/emulator_under_load.py [--reads 3000] [--burners 2] [--pin]

``--pin`` puts the client, the emulator and the burners all on core 0 (``taskset``).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time

import numpy as np

from meiosis_lab.hardware import Bus, EmulatedBus
from meiosis_lab.hardware.driver.bus_errors import CorruptReplyError, NoReplyError
from meiosis_lab.hardware.driver.control_table import ControlTable as CT

BURN = "while True: pass"


def burners(n: int, pin: bool) -> list[subprocess.Popen]:
    prefix = ["taskset", "-c", "0"] if pin else []
    return [subprocess.Popen(prefix + [sys.executable, "-c", BURN]) for _ in range(n)]


def measure(policy: str, reads: int, n_burners: int, pin: bool) -> dict:
    """One policy: reads, unanswered, and read times [ms] under ``n_burners`` burners."""
    if pin:
        os.sched_setaffinity(0, {0})  # the emulator, our child, inherits it
    times, missed = [], 0
    with EmulatedBus(priority=policy) as emu:
        granted = emu.state()["priority"]
        hogs = burners(n_burners, pin)
        try:
            time.sleep(0.5)
            with Bus(emu.port, retries=1) as bus:
                for k in range(reads):
                    began = time.perf_counter()
                    try:
                        bus.read(1 + k % 6, CT.PRESENT_POSITION)
                    except (NoReplyError, CorruptReplyError):
                        missed += 1
                    times.append(time.perf_counter() - began)
        finally:
            for hog in hogs:
                hog.kill()
                hog.wait()
    ms = 1e3 * np.array(times)
    return {
        "policy": policy,
        "granted": granted,
        "reads": reads,
        "missed": missed,
        "median": float(np.median(ms)),
        "p99": float(np.percentile(ms, 99)),
        "max": float(ms.max()),
    }


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--reads", type=int, default=3000)
    parser.add_argument("--burners", type=int, default=2)
    parser.add_argument("--pin", action="store_true", help="everything on core 0")
    parser.add_argument("--policies", default="none,nice,realtime")
    args = parser.parse_args(argv)
    print(
        f"{args.reads} reads, {args.burners} burners{', pinned to core 0' if args.pin else ''}, "
        f"load average {os.getloadavg()[0]:.1f}"
    )
    for policy in args.policies.split(","):
        r = measure(policy, args.reads, args.burners, args.pin)
        print(
            f"  {r['policy']:>8} (granted: {r['granted']}): {r['missed']} of {r['reads']} "
            f"unanswered; read median {r['median']:.2f} ms, p99 {r['p99']:.2f} ms, max "
            f"{r['max']:.1f} ms",
            flush=True,
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
