"""Sag correction as a servo engineer bounds it (``sag``, ``holding``): at rest, on the side the
load pushes, never aimed so far that the servo would hold with more than ``DEMAND_CEILING`` of
its torque, never on one near its limit; the poses a servo could not be brought back to are
refused before moving; and a corrected servo's next path starts from its aim.

The unit tests judge the aims against the e-manual's compliance curve (``servo.compliance``,
the emulator's own), at random rest states. The emulated arm shows the overload that came after
a correction at a heavy pose (the next path started where the servo rested and dropped it by its
sag), gone with the path starting from the aim; and the bounded correction landing there.
"""

import numpy as np
import pytest

from meiosis_lab.arm import available_torque, holding_torque
from meiosis_lab.errors import TorqueLimitError
from meiosis_lab.hardware import EmulatedBus, RealArm, ServoMounting
from meiosis_lab.hardware.driver import holding
from meiosis_lab.hardware.driver import settle as settle_module
from meiosis_lab.hardware.driver.bus_errors import OverloadError
from meiosis_lab.hardware.driver.control_table import LOAD_UNIT
from meiosis_lab.hardware.driver.control_table import ControlTable as CT
from meiosis_lab.hardware.driver.holding import HOLD_FRACTION, lift_speeds, path_loads
from meiosis_lab.hardware.driver.motion import Sample
from meiosis_lab.hardware.driver.sag import DEMAND_CEILING, NEAR_LIMIT, sag_aims
from meiosis_lab.model import default_model
from meiosis_lab.servo.compliance import compliance_ramp

MODEL = default_model()
SERVOS = ServoMounting.default(MODEL).joints(MODEL)[:6]
PUNCH = 32  # the AX-12A's default punch, as RealArm leaves it


def _demand(aim, position):
    """Share of the torque limit the compliance curve drives at ``aim - position`` [ticks]."""
    return float(compliance_ramp(abs(aim - position), 1, 32, PUNCH))


def _rest(rng, load):
    """A servo at rest sagging under ``load`` (share of the limit, signed) as the curve says."""
    goal = int(rng.integers(300, 700))
    sag = 0 if abs(load) < 0.05 else round(1 + 32 * (abs(load) - PUNCH / 1023) / (1 - PUNCH / 1023))
    position = goal - int(np.sign(load)) * sag
    return goal, Sample(position, 0, round(load / LOAD_UNIT), False)


@pytest.mark.parametrize("seed", range(5))
def test_an_aim_never_holds_with_more_than_the_ceiling_nor_passes_what_the_load_explains(seed):
    rng = np.random.default_rng(seed)
    loads = rng.uniform(-0.99, 0.99, 6)
    rests = [_rest(rng, x) for x in loads]
    goals = [g for g, _ in rests]
    samples = [s for _, s in rests]
    aims = [g + int(rng.integers(-5, 6)) for g in goals]  # an earlier round's aims
    changed = sag_aims(SERVOS, goals, aims, samples)
    for n, (g, s) in enumerate(rests):
        load = s.load * LOAD_UNIT
        if abs(load) >= NEAR_LIMIT:
            assert n not in changed  # near its limit: left where it rests
            continue
        aim = changed.get(n, aims[n])
        if n in changed:
            assert _demand(aim, g) <= DEMAND_CEILING + 1.0 / 32  # holding there; a tick's rounding
            past = (aim - g) * np.sign(load)  # [ticks] past the goal, on the load's side
            assert past <= abs(load) * 32 + 2 + 0.5  # whole ticks: rounded
            assert (g - aim) * np.sign(load) <= 2  # the other side: two ticks at most


def test_a_servo_resting_on_its_goal_or_without_load_keeps_its_aim_or_gets_two_ticks():
    goal, position = 500, 497
    idle = Sample(position, 0, 0, False)  # off its goal, no load behind it: friction
    assert abs(sag_aims(SERVOS[:1], [goal], [goal], [idle])[0] - goal) <= 2
    there = Sample(goal, 0, 600, False)
    assert sag_aims(SERVOS[:1], [goal], [goal + 10], [there]) == {}


def test_lifting_speeds_follow_the_torque_speed_line():
    no_load, limit = 6.0, 3.0
    speeds = lift_speeds(limit, no_load, [0.0, 0.3, 0.6, 0.85])
    expected = np.clip(no_load * (1 - np.array([0.0, 0.3, 0.6, 0.85]) - 0.1), 0.1 * limit, limit)
    np.testing.assert_allclose(speeds, expected)
    assert speeds[0] == limit and np.all(np.diff(speeds) <= 0)


def _heavy_pose(share):
    """A pose where joint 2 needs about ``share`` of its stall torque: from ``home``, the elbow
    nearly straight and the upper arm lowered toward the horizontal (well above the table),
    where the load along the way rises to its end."""
    have = available_torque(MODEL)[1]
    best = None
    for q2 in np.linspace(0.3, MODEL.home[1], 300):
        q = MODEL.home.copy()
        q[1:3] = q2, -0.4
        r = abs(holding_torque(q, MODEL)[1]) / have
        if path_loads(MODEL.home, q, MODEL)[1] <= share + 0.005 and (
            best is None or abs(r - share) < best[0]
        ):
            best = (abs(r - share), q)
    assert best is not None and best[0] < 0.01
    return best[1]


def _naive_aims(servos, goals, aims, samples, slope=32):
    """The correction before the bounds: the remaining error added to the aim, capped only by
    what the load explains (``|load| x slope + 2`` ticks past the goal), at any load."""
    out = {}
    for n, (g, s) in enumerate(zip(goals, samples)):
        if abs(g - s.position) >= 1:
            cap = abs(s.load) * LOAD_UNIT * slope + 2
            aim = int(round(min(max(aims[n] + g - s.position, g - cap), g + cap)))
            if aim != aims[n]:
                out[n] = aim
    return out


@pytest.fixture
def emu():
    with EmulatedBus() as e:
        yield e


def _lift_at_the_limit(limit, no_load, loads):
    return np.full(len(loads), limit)  # the plan before the torque-speed line


def _there_and_back(emu, monkeypatch, start_at_present: bool):
    """The move before the fixes, to a pose where joint 2 holds 89 % of its stall torque (the
    simulation's 90 % check lets it through), corrected as before, then back home; with
    ``start_at_present`` the path home starts where the servos rest, not where they are aimed."""
    monkeypatch.setattr(settle_module, "sag_aims", _naive_aims)
    monkeypatch.setattr(holding, "HOLD_FRACTION", 0.9)
    monkeypatch.setattr(holding, "lift_speeds", _lift_at_the_limit)
    if start_at_present:
        monkeypatch.setattr(
            RealArm, "_aims", lambda self, ids: [self._read(i, CT.PRESENT_POSITION) for i in ids]
        )
    q = _heavy_pose(0.89)
    with RealArm(emu.port) as arm:
        arm.move_joints(MODEL.home)
        arm.move_joints(q)
        assert arm.last_move.corrections >= 1  # joint 2 sagged, and was aimed past its goal
        try:
            arm.move_joints(MODEL.home)
            return [s.error_bits for s in arm.status()]
        finally:
            arm.restore_torque()


def test_a_path_from_where_a_corrected_servo_rests_overloads_it(emu, monkeypatch):
    """The hazard: the corrected joint 2, aimed 30 ticks past where it rests, is told to go
    where it rests, drops by its sag, and must lift 89 % of its stall torque from a standstill
    at the speed limit: pinned at its limit, it shuts down."""
    with pytest.raises(OverloadError, match="joint2"):
        _there_and_back(emu, monkeypatch, start_at_present=True)


def test_a_path_from_where_a_corrected_servo_is_aimed_does_not(emu, monkeypatch):
    assert _there_and_back(emu, monkeypatch, start_at_present=False) == [0] * 7


def test_the_bounded_correction_lands_a_heavy_pose_without_an_overload(emu):
    q = _heavy_pose(HOLD_FRACTION - 0.02)
    with RealArm(emu.port) as arm:
        arm.move_joints(MODEL.home)
        arm.move_joints(q)
        true_q = np.array(emu.state()["coords"][:6])
        tick = SERVOS[1].resolution / SERVOS[1].reduction
        assert abs(true_q[1] - q[1]) <= 2.5 * tick  # the arrival tolerance, and the reading's half tick
        assert all(s.error_bits == 0 and s.torque_limit > 0 for s in arm.status())


def test_a_pose_past_the_margin_is_refused_before_anything_moves(emu):
    q = _heavy_pose(0.89)  # holdable in simulation (90 %), not with the correction's margin
    with RealArm(emu.port) as arm:
        arm.move_joints(MODEL.home)
        before = np.array(emu.state()["coords"][:6])
        with pytest.raises(TorqueLimitError, match=r"joint2 would need .* N m.*85%"):
            arm.move_joints(q)
        assert np.abs(np.array(emu.state()["coords"][:6]) - before).max() < 1e-3
