"""Pick the marker from its stand and place it in the holder, in MuJoCo with contacts (4.3.7)."""

import numpy as np
import pytest

import meiosis_lab as ml
from meiosis_lab.marker.pick_place import plan_pick_place, run_plan, scene_places
from meiosis_lab.sim import SimArm


def test_ten_of_ten_from_randomised_starting_poses():
    rng = np.random.default_rng(4370)
    errors = []
    for _ in range(10):
        arm = SimArm(compensation="offset", record=False)
        start = arm.arm.home + np.radians(rng.uniform(-25, 25, 6))
        arm.move_joints(np.clip(start, *arm.arm.limits.T))
        run_plan(arm, plan_pick_place(arm.q))
        marker, holder = arm.data.body("marker").xpos, arm.data.body("holder").xpos
        errors.append(np.linalg.norm(marker[:2] - holder[:2]))
        assert marker[2] == pytest.approx(scene_places()[0][2] - 0.0515, abs=2e-3)  # standing in it
    assert max(errors) < 0.005, np.round(np.array(errors) * 1e3, 2)


def test_the_plan_is_checked_before_anything_moves():
    arm = SimArm(record=True)
    _grasp, _ = scene_places()
    with pytest.raises(ml.UnreachableError, match=r"the waypoint above the holder at .* mm out of reach"):
        plan_pick_place(arm.q, place=np.array([0.0, 0.9, 0.1]))
    assert len(arm.record.time) == 0


def test_plan_steps_are_arm_calls_inside_the_limits():
    steps = plan_pick_place(ml.load_model().home)
    assert [s.kind for s in steps].count("grip") == 3
    for s in steps:
        if s.kind == "move":
            ml.check_joint_limits(s.value)


def test_bad_arguments_name_what_is_wrong():
    home = ml.load_model().home
    with pytest.raises(ml.InputError, match="q_start must be joint angles"):
        plan_pick_place("home")
    with pytest.raises(ml.InputError, match="grasp must be a tool point"):
        plan_pick_place(home, grasp=[0.1, 0.2])
    with pytest.raises(ml.InputError, match="scene must be the scene's ArmModel"):
        scene_places("scene.xml")
    with pytest.raises(ml.InputError, match="arm must be an Arm"):
        run_plan(None, [])
