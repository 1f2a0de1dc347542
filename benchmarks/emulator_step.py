"""What one physics step of the emulated bus costs, as a ratio to MuJoCo's own ``mj_step``.

The emulator must step its arm faster than real time while it also answers the bus. Each step
adds the servos' drive (compliance curve, wheel mode) and the back-driven gear friction to
``mj_step``; this prints the step's cost over a bare ``mj_step`` of the same model in the same
process, and the real-time factor (simulated seconds a wall-clock second) on this machine.

Run: ``python benchmarks/emulator_step.py [steps]``.
"""

from __future__ import annotations

import sys
import time

import mujoco

from meiosis_lab.hardware.driver.control_table import ControlTable as CT
from meiosis_lab.hardware.driver.servo_mounting import ServoMounting
from meiosis_lab.hardware.emulator.arm_physics import ArmPhysics
from meiosis_lab.hardware.emulator.emulated_servo import EmulatedServo
from meiosis_lab.model import default_model


def best_of(call, steps: int, repeats: int = 5) -> float:
    """The least time [s] of ``repeats`` runs of ``steps`` calls, per call."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(steps):
            call()
        times.append((time.perf_counter() - start) / steps)
    return min(times)


def main(steps: int = 2000) -> int:
    model = default_model()
    physics = ArmPhysics(model, ServoMounting.default(model, list(range(1, 8))).joints(model))
    servos = [EmulatedServo(i) for i in range(1, 8)]
    physics.publish(servos)
    for servo in servos:
        servo.put(CT.GOAL_POSITION, servo.get(CT.PRESENT_POSITION))
        servo.put(CT.TORQUE_ENABLE, 1)
    physics.latch(servos)
    dt = physics.mj.opt.timestep
    bare = best_of(lambda: mujoco.mj_step(physics.mj, physics.data), steps)
    ours = best_of(lambda: physics._step(dt), steps)
    print(
        f"emulator step / mj_step = {ours / bare:.2f}; real-time factor {dt / ours:.1f} "
        f"(timestep {dt * 1e3:g} ms, step {ours * 1e6:.0f} us)"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main(int(sys.argv[1]) if len(sys.argv) > 1 else 2000))
