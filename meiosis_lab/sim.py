"""``SimArm``: the kit's ``Arm`` interface on MuJoCo (the scene with table, sheet and marker).

The servos are MuJoCo position actuators named like their joints (eq. 7 of the servo model:
``k (goal - q)`` clipped to the force range, with the back-EMF damping, armature and friction
on the joints; ``meiosis_lab.servo``). ``move_joints`` sends them a quintic from the present
goal to the new one, timed so that no joint outruns its servo, then lets the arm settle;
``track`` follows any ``Trajectory`` and measures the tool's error against the report's
accuracy requirement (4.3.3: +-1 mm, +-5 deg).

Gravity compensation, from the derived ``G(q)`` (``meiosis_lab.dynamics``):

- ``"offset"`` (the default; what a real AX-12A can do, and what ``RealArm`` does): it has no torque
  input, only a goal, and it pushes
  ``kp (goal - q)``. Aiming at ``q_d + G(q_d) / kp`` makes it push ``G(q_d)`` when it is at
  ``q_d``, which is the torque gravity needs there. G is evaluated at the planned ``q_d``, not
  the measured q: a feedforward that adds no feedback loop (no new instability, no encoder
  noise) and that ``RealArm`` can send as plain goal positions. The aimed goal is kept inside
  the joint range (the servo refuses others) and each clipped step is counted.
- ``"feedforward"``: the whole inverse dynamics as the goal offset, in ``track``:
  ``goal = q_d + tau_d / kp`` with ``tau_d = H(q_d) qdd_d + d(q_d, qd_d) + G(q_d) + B qd_d +
  C sgn(qd_d)`` (report 5.5, eq. 1), the torque the planned motion needs, so the servo's lag
  (its damping B and the inertia it must accelerate) is aimed past as well as its sag.
  Still plain goal positions; ``move_joints`` uses the gravity offset alone.
- ``"torque"``: ``G(q)`` added as a joint torque, the ideal that a torque-controlled servo
  would give; for comparison only.
- None: the bare position servo, sagging by ``G/kp`` (lab 12 shows what that does); no sag
  correction and no arrival check either.

``G`` is the gravity vector of the simulated model itself (``SimArm(model=...)``), with the held
``payload`` [kg] at the tool point (``arm.holding_torque``).

Each physics step (``sim_step``) aims the servos with the compensation, runs the observers and
keeps the ``Record``.

Arrival (the ``Arm`` contract in ``arm.py``; ``sim_arrival``): after the quintic the arm holds its
goal until every joint is still (or ``timeout`` passes), corrects the sag of joints at rest and
raises ``ArrivalError`` for a joint still off. The quintic (``motion_profile``) lasts at least
``PERIODS`` periods of each joint's servo resonance, so the lightly damped base is not set
ringing by a fast short move.

Kinematic calibration (report 4.3.3.a, ``meiosis_lab.calibration``): ``zero_errors`` makes the
simulated servos misreport their joints, as a real arm's do (reported = true - error), and
``kinematic_calibration`` corrects it as ``RealArm`` does, at the arm's boundary: ``q`` is the
reported angle plus the calibration's offset, a goal is sent as the goal minus the offset, and
``move_to`` solves IK with the identified lengths. Both together: the MuJoCo joint angle is
``q - shift`` with ``shift = offsets - zero_errors`` (zero for a well-calibrated arm).

``follow(t, q)`` resamples a timed joint path at the simulator's step (linear between samples,
finite-difference speeds and accelerations) and ``track``s it.
"""

from __future__ import annotations

import dataclasses
import os
import warnings
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .arm import (
    STILL_SPEED,
    Arm,
    Tracking,
    check_holdable,
    check_path,
    check_seconds,
    checked_path,
    tracking_of,
)
from .checks import as_array, as_flag, as_instance, as_integer, as_number
from .deprecated import renamed_attribute
from .errors import InputError, JointLimitError, MeiosisWarning
from .kinematics import check_joint_limits, check_q, ik_nearest
from .model import JOINTS, load_model, model_path
from .motion_profile import check_duration, shortest_duration
from .pose import vector_to_pose
from .sim_arrival import PERIODS, SimArrival

if TYPE_CHECKING:
    from .calibration import Calibration
    from .model import ArmModel
    from .trajectory import Trajectory

__all__ = ["SimArm", "Record", "Tracking", "COMPENSATIONS"]

COMPENSATIONS = (None, "offset", "feedforward", "torque")


@dataclasses.dataclass
class Record:
    """What the simulated arm did: one row per physics step."""

    time: list[float] = dataclasses.field(default_factory=list)  # [s]
    q: list[np.ndarray] = dataclasses.field(default_factory=list)  # measured joint angles [rad]
    goal: list[np.ndarray] = dataclasses.field(default_factory=list)  # commanded joint angles [rad]
    ctrl: list[np.ndarray] = dataclasses.field(default_factory=list)  # goal sent, with offsets [rad]
    force: list[np.ndarray] = dataclasses.field(default_factory=list)  # actuator torques [N m]

    def arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(t (n,), q (n, 6), goal (n, 6))`` as numpy arrays."""
        t, q, goal = np.array(self.time), np.array(self.q), np.array(self.goal)
        return t, q.reshape(-1, 6), goal.reshape(-1, 6)

    def joint(self, joint: str = "joint1") -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """One joint's columns ``(time, goal, position, load)`` [s, rad, rad, N m], the servo
        CSV's (``servo.write_csv(path, *record.joint("joint2"))``)."""
        j = JOINTS.index(joint)
        t, q, goal = self.arrays()
        return t, goal[:, j], q[:, j], np.array(self.force).reshape(-1, 6)[:, j]


class SimArm(SimArrival, Arm):
    """The MEIOSIS arm simulated by MuJoCo.

    Args:
        scene: simulate the whole scene (table, sheet, marker in its stand); False: the arm alone.
        realtime: step in wall-clock time (for a viewer); False: as fast as the machine can.
        speed: fraction of the servos' no-load speed a move may use, in (0, 1].
        settle: extra time [s] to hold the goal after each move before the arrival wait.
        record: keep a ``Record`` of every step.
        compensation: ``"offset"`` (default), ``"feedforward"``, ``"torque"`` or None
            (module doc).
        timeout: longest wait [s] for the arm to come to rest after a move.
        corrections: rounds of sag correction at rest (0: none).
        payload: mass [kg] held at the tool point (for the gravity offsets and the hold check).
        model: an ``ArmModel`` to simulate instead of the kit's (for instance one whose servos
            were identified, ``servo.servo_model``); None: ``scene`` decides.
        kinematic_calibration: None, a ``calibration.Calibration`` or its TOML path: joint
            zero offsets [rad] applied at the boundary and link lengths [m] for ``move_to``.
        zero_errors: the simulated servos' zero errors [rad] (6,): each reports its joint's
            angle minus its error (a horn mounted a spline off); None: none.
    """

    model = renamed_attribute("model", "mj_model", "SimArm")

    def __init__(
        self,
        scene: bool = True,
        realtime: bool = False,
        speed: float = 0.5,
        settle: float = 0.3,
        record: bool = True,
        compensation: str | None = "offset",
        model: ArmModel | None = None,
        kinematic_calibration: Calibration | str | os.PathLike | None = None,
        zero_errors: ArrayLike | None = None,
        *,
        timeout: float = 3.0,
        corrections: int = 6,
        payload: float = 0.0,
    ):
        import mujoco

        from .model import ArmModel

        scene, realtime, record = (
            as_flag(n, v) for n, v in (("scene", scene), ("realtime", realtime), ("record", record))
        )
        speed = as_number("speed", speed, "a fraction of the servos' no-load speed", 0, 1, True)
        settle, timeout = check_seconds("settle", settle), check_seconds("timeout", timeout)
        corrections = as_integer("corrections", corrections, "rounds of sag correction", 0, 100)
        payload = as_number("payload", payload, "a held mass [kg]", 0.0, 100.0)
        as_instance("model", model, ArmModel, "an ArmModel (ml.load_model(...)), or None", True)
        if not isinstance(compensation, (str, type(None))) or compensation not in COMPENSATIONS:
            raise InputError(f"compensation must be one of {COMPENSATIONS}, got {compensation!r}.")
        self._mujoco = mujoco
        self.arm = model or load_model(model_path("scene.xml") if scene else None)
        self._set_calibration(kinematic_calibration, zero_errors)
        self.mj_model = self.arm.mj_model
        mj = self.mj_model
        self.data = mujoco.MjData(mj)
        mujoco.mj_resetDataKeyframe(mj, self.data, mj.key("home").id)
        mujoco.mj_forward(mj, self.data)
        self._act = [mj.actuator(name).id for name in JOINTS]
        self._grip = mj.actuator("gripper").id
        self.kp = mj.actuator_gainprm[self._act, 0].copy()  # [N m/rad]
        self._ctrl_range = mj.actuator_ctrlrange[self._act].copy()
        self._force_range = mj.actuator_forcerange[self._act].copy()
        self.max_speed = speed * self.arm.joint_speed_limit  # [rad/s]
        self.realtime, self.settle, self.timeout = realtime, settle, timeout
        self.corrections, self.payload = int(corrections), float(payload)
        self.compensation = compensation
        self.saturated = 0
        self.record = Record() if record else None
        self.goal = self.data.ctrl[self._act] + self._shift
        self.observers = []  # callables(data) run after every physics step, e.g. an ink recorder
        self.tick = self.arm.ax12a["resolution"] / self.arm.reductions  # [rad] a servo tick
        self.still_speed = STILL_SPEED / self.arm.reductions  # [rad/s] at the joints
        self._min_time = PERIODS * 2 * np.pi / self._natural_frequencies()  # [s] (6,)
        self._trim = np.zeros(6)  # [rad] sag correction on top of the goal
        self.last_move = None
        if compensation in ("offset", "feedforward"):  # it starts holding home, at rest
            aimed = self.goal - self._shift + self._gravity(self.goal) / self.kp
            self.data.ctrl[self._act] = np.clip(aimed, *self._ctrl_range.T)

    @property
    def arm_model(self) -> ArmModel:
        """The ``ArmModel``; ``mj_model``: its MjModel."""
        return self.arm

    @property
    def q(self) -> np.ndarray:
        """Measured joint angles [rad], shape (6,)."""
        return self.data.qpos[self.arm.qpos_ids] + self._shift

    @property
    def time(self) -> float:
        """Simulated time [s]."""
        return float(self.data.time)

    def check_limits(self, q: ArrayLike) -> np.ndarray:
        """``q`` [rad] (6,) if every joint is inside its limits, else ``JointLimitError``."""
        with warnings.catch_warnings():  # a degrees slip is out of the limits: the error names it
            warnings.simplefilter("ignore", MeiosisWarning)
            q = check_q(q)
        if q.shape != (6,):
            raise InputError(f"move_joints takes one configuration of shape (6,), got {q.shape}.")
        return check_joint_limits(q, self.arm)

    def move_joints(self, q: ArrayLike, duration: float | None = None) -> None:
        """Move to ``q`` [rad] along a quintic in ``duration`` [s] (None: as fast as allowed),
        then arrive (module doc).

        Raises:
            JointLimitError: a joint outside its limits; TorqueLimitError: a pose the servos
                cannot hold; SpeedLimitError: a duration too short (nothing moved).
            ArrivalError: a joint ended more than ``ARRIVAL_TICKS`` from its goal.
        """
        duration = check_seconds("duration", duration, allow_none=True)
        q = self.check_limits(q)
        check_holdable(q, self.arm, self.payload)
        delta = q - self.goal
        turning = np.abs(delta) > 0.5 * self.tick
        if duration is None:
            duration = max(shortest_duration(delta, self.max_speed), float(np.max(self._min_time * turning)))
        else:
            duration = check_duration(duration, delta, self.max_speed, [f"joint {j + 1}" for j in range(6)])
        saturated = self._travel(q, duration)
        if not turning.any():  # already there (within half a tick): hold, nothing to arrive
            self._hold(self.settle)
            return
        self._arrive(duration, saturated)

    def move_to(self, pose_vector: ArrayLike, duration: float | None = None) -> None:
        """Move the tool to the pose vector ``[x, y, z, roll, pitch, yaw]`` (mm, deg), through
        the IK solution nearest the last commanded ``goal`` (the ``Arm`` contract)."""
        duration = check_seconds("duration", duration, allow_none=True)
        p, R = vector_to_pose(pose_vector)
        self.move_joints(ik_nearest(p, R, self.goal, model=self.kinematic_model), duration)

    def grip(self, width_mm: float) -> None:
        """Set the finger gap to ``width_mm`` [mm] (within the model's gripper range)."""
        as_number("width_mm", width_mm, "the finger gap [mm]")  # then named as it was given
        lo, hi = self.arm.gripper_width_range * 1e3
        if not np.isfinite(width_mm) or not lo <= width_mm <= hi:
            raise JointLimitError(
                f"gripper width {width_mm} mm is outside its range {lo:.1f} to "
                f"{hi:.1f} mm (report 4.3.7.a); nothing moved."
            )
        self.data.ctrl[self._grip] = self.arm.width_to_finger(width_mm * 1e-3)
        self._hold(max(self.settle, 0.3))  # the fingers stop on what they hold: no arrival

    def home(self) -> None:
        """Move to the model's ``home`` keyframe."""
        self.move_joints(self.arm.home)

    def close(self) -> None:
        """Nothing to release for the simulator; kept for the ``Arm`` interface."""

    def track(self, traj: Trajectory, settle: float = 0.0, lead_in: float = 1.0) -> Tracking:
        """Follow ``traj`` (a ``trajectory.Trajectory``: ``.t`` [s] at the simulator's step,
        ``.q`` [rad]) and measure the tool's error.

        The arm first travels to the trajectory's start (the quintic alone, then ``settle``:
        tracking measures the servos as they are, without ``move_joints``' arrival and sag
        correction) and rests there for ``lead_in`` [s];
        the error is counted from the trajectory's first sample to its end plus ``settle`` [s].

        Returns:
            Tracking: tool-point error [mm] and eigen-angle error [deg] at every step.
        """
        need = ("t", "q") + (("qd", "qdd") if self.compensation == "feedforward" else ())
        if not all(hasattr(traj, a) for a in need):
            raise InputError(
                f"traj must be a Trajectory (ml.trajectory.joint_trajectory), with "
                f"{', '.join(need)}; got {type(traj).__name__}."
            )
        check_path(traj.t, traj.q, self.arm.limits, np.inf)  # types, shapes, NaN: named
        for a in need[2:]:
            if as_array(f"traj.{a}", getattr(traj, a), None).shape != np.shape(traj.q):
                raise InputError(f"traj.{a} must have the shape of traj.q, {np.shape(traj.q)}.")
        settle, lead_in = check_seconds("settle", settle), check_seconds("lead_in", lead_in)
        dt = self.mj_model.opt.timestep
        if not np.allclose(np.diff(traj.t), dt, rtol=1e-6, atol=1e-12):
            raise InputError(
                f"the trajectory must be sampled every {dt} s (the simulator's step); make it with dt={dt}."
            )
        check_path(traj.t, traj.q, self.arm.limits, self.arm.joint_speed_limit)  # the servos' no-load speed
        if np.abs(self.goal - traj.q[0]).max() > 1e-9:  # the servo as it is: no arrival
            q0 = self.check_limits(traj.q[0])
            self._travel(q0, shortest_duration(q0 - self.goal, self.max_speed))
            self._hold(self.settle)
        trim, steps = self._trim.copy(), int(round(lead_in / dt))
        for k in range(1, steps + 1):  # a path is tracked with the compensation alone: the
            self._trim = trim * (1 - k / steps)  # last move's sag correction fades out
            self._step(self.goal)
        self._trim = np.zeros(6)
        hold = int(round(settle / dt))
        desired = np.vstack([traj.q[1:], np.repeat(traj.q[-1:], hold, axis=0)])
        offsets: list[np.ndarray | None] = [None] * len(desired)
        if self.compensation == "feedforward":
            qd = np.vstack([traj.qd[1:], np.zeros((hold, 6))])
            qdd = np.vstack([traj.qdd[1:], np.zeros((hold, 6))])
            offsets = list(self._inverse(desired, qd, qdd) / self.kp)
        measured, before = [], self.saturated
        for goal, offset in zip(desired, offsets):
            self._step(goal, offset)
            measured.append(self.q)
        return tracking_of(
            traj.t[1] + dt * np.arange(len(desired)),
            desired,
            measured,
            self.kinematic_model,
            self.saturated - before,
            self.compensation,
        )

    def path_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Joint limits [rad] (6, 2) and this arm's speed limit ``max_speed`` [rad/s] (6,)."""
        return self.arm.limits, self.max_speed

    def follow(
        self, t: ArrayLike, q: ArrayLike, settle: float | None = None, lead_in: float = 0.0
    ) -> Tracking:
        """Track the timed joint path ``t`` [s] (n,), ``q`` [rad] (n, 6), every sample checked
        against the limits and ``max_speed`` first (``arm.check_path``).

        The path is resampled at the simulator's step ``dt`` (linear between samples), with
        ``qd = dq/dt`` and ``qdd`` by central finite differences, and handed to ``track``.

        Args:
            settle: time [s] to hold the end and keep measuring (default ``self.settle``);
                then the arm arrives as after ``move_joints``.
            lead_in: time [s] to rest at ``q[0]`` before the path starts.

        Returns:
            Tracking: the tool's error along the path.

        Raises:
            JointLimitError, SpeedLimitError, TorqueLimitError: before anything moves.
            ArrivalError: the end of the path was missed (``move_joints``).
        """
        from .trajectory import Trajectory

        settle = check_seconds("settle", settle, allow_none=True)
        lead_in = check_seconds("lead_in", lead_in)
        dt = self.mj_model.opt.timestep
        given = checked_path(
            t, q, self.path_bounds(), lambda row: check_holdable(row, self.arm, self.payload), dt
        )
        duration = float(given.t[-1] - given.t[0])  # [s]
        times, path = given.t_sent, given.q_sent
        if len(times) == 1:
            times, path = np.array([0.0, dt]), np.repeat(path, 2, axis=0)
        qd = np.gradient(path, dt, axis=0)
        traj = Trajectory(t=times, q=path, qd=qd, qdd=np.gradient(qd, dt, axis=0))
        tracking = self.track(traj, settle=self.settle if settle is None else settle, lead_in=lead_in)
        self._arrive(duration, np.zeros(6, bool))
        return tracking

    def _set_calibration(
        self, calibration: Calibration | str | os.PathLike | None, zero_errors: ArrayLike | None
    ) -> None:
        """``kinematic_calibration``, ``kinematic_model`` and the boundary ``_shift`` [rad]."""
        errors = np.zeros(6) if zero_errors is None else check_q(zero_errors)
        if errors.shape != (6,):
            raise InputError(f"zero_errors must be six angles [rad], got shape {errors.shape}.")
        self.kinematic_calibration, self.kinematic_model = None, self.arm
        offsets = np.zeros(6)
        if calibration is not None:
            from .calibration import for_arm

            self.kinematic_calibration, offsets, self.kinematic_model = for_arm(calibration)
        self.zero_errors = errors
        self._shift = offsets - errors  # q = MuJoCo angle + shift; MuJoCo goal = goal - shift

    def advance(self, goal: ArrayLike, seconds: float) -> None:
        """Hold ``goal`` [rad] (6,), checked against the limits, for ``seconds`` [s] of simulated
        time and return: one tick of a streamed command (the pendant's worker, ``viz.streamer``),
        whose caller ramps ``goal`` at no more than ``max_speed``."""
        seconds = check_seconds("seconds", seconds)
        self.goal = self.check_limits(goal)
        self._hold(seconds)
