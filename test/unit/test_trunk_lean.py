"""The trunk's lean over the support foot (trunk_lean.py): none where the upright trunk works, the least the
support leg needs (toward the support foot, bounded by max_trunk_lean) on a robot whose hip roll cannot
carry an upright trunk, the CoM still over the support foot."""
import math
import os
import sys
from dataclasses import replace

import numpy as np
import pytest
import yaml

from dynamic_kick.controller import KickController, Sensors
from dynamic_kick.engine import GoalUnreachable, KickGoal
from dynamic_kick.geometry import pose_matrix
from dynamic_kick.goal_places import GoalPlaces
from dynamic_kick.kinematics import Kinematics
from dynamic_kick.robot_config import DEFAULT_URDF, DEFAULT_YAML, PACKAGE_ROOT, load_robot_config, load_robot_yaml
from dynamic_kick.robot_yaml import make_robot_yaml_file
from dynamic_kick.trunk_lean import BISECTIONS
from dynamic_kick.urdf_text import read_urdf

sys.path.insert(0, os.path.join(PACKAGE_ROOT, "urdf"))
import gen_random_humanoid  # noqa: E402
from robot_checks import assert_outcome_as_asked  # noqa: E402

SINGLE_SUPPORT = ("raise_foot", "windup", "kick", "move_back")
# seed 114 of urdf/gen_random_humanoid.py (0.62 m, hips 0.44 leg lengths apart, the hip roll 0.39 rad
# inward): with the trunk upright it planned none of the quick grid (the support hip roll at its limit)
LEANING_SEED = 114


def roll_of(T):
    return math.atan2(T[2, 1], T[2, 2])


@pytest.fixture(scope="module")
def leaning_robot(tmp_path_factory):
    out = str(tmp_path_factory.mktemp("lean"))
    urdf, _draw = gen_random_humanoid.build(LEANING_SEED, os.path.join(out, "meshes"))
    path = os.path.join(out, "random_%d.urdf" % LEANING_SEED)
    with open(path, "w") as fh:
        fh.write(urdf.xml("gen_random_humanoid.py, seed %d" % LEANING_SEED, "test"))
    robot = load_robot_config(yaml.safe_load(make_robot_yaml_file(path)))
    return path, robot, Kinematics(robot, read_urdf(path))


def straight_goal(robot, controller):
    """kick_demo's straight kick in front of the right foot (the left foot supports) at 2/3 of the YAML's
    max_kick_speed."""
    return KickGoal(*GoalPlaces.of(robot, controller.engine.params).goal(1.25, -1.125, 0.0, 2 / 3))


def test_the_trunk_stays_upright_where_the_upright_trunk_works():
    """The kid humanoid's kicks (straight, diagonal, to the side, both feet) keep the trunk upright (the
    standing start's roll, 1e-9 rad, aside), each the plan (to rounding) the trunk kept upright by max_trunk_lean 0
    gives: the lean is only where the support leg needs it."""
    robot = load_robot_yaml(DEFAULT_YAML)
    kinematics = Kinematics(robot, read_urdf(DEFAULT_URDF))
    controller = KickController(robot, kinematics)
    assert controller.engine.params.max_trunk_lean > 0
    upright = KickController(robot, Kinematics(robot, read_urdf(DEFAULT_URDF)),   # its own IK warm starts
                             replace(controller.engine.params, max_trunk_lean=0.0))
    places = GoalPlaces.of(robot, controller.engine.params)
    sensors = Sensors(t=0.0, joints=dict(robot.standing_joints))
    for aside, yaw in ((-1.125, 0.0), (1.125, 0.0), (-1.125, 30.0), (1.125, -45.0)):
        goal = KickGoal(*places.goal(1.25, aside, yaw, 2 / 3))
        plan, same = controller.plan_kick(goal, sensors), upright.plan_kick(goal, sensors)
        samples = plan.samples(0.01)
        assert max(abs(roll_of(s.trunk)) for s in samples) < 1e-6
        assert plan.end_time == same.end_time
        # the same plan to rounding: the lean's check of the support leg moves the IK's warm start, so
        # a later solve may differ in the last bit (1e-16)
        assert all(np.allclose(a.trunk, b.trunk, rtol=0, atol=1e-12) and
                   np.allclose(a.flying_foot, b.flying_foot, rtol=0, atol=1e-12)
                   for a, b in zip(samples, same.samples(0.01)))


def test_a_wide_hipped_robot_leans_its_trunk_over_the_support_foot_by_the_least_it_needs(leaning_robot):
    """Seed 114: the straight kick plans with the trunk rolled toward the support foot in single support,
    by no more than max_trunk_lean and by no less than the support leg needs (a step of the lean's
    resolution less leaves its joints infeasible), the CoM balanced over the support foot with the lean
    counted; with max_trunk_lean 0 (and the CoM over the stabilizing point, max_com_shift 0) the same goal
    is refused at a joint limit of the support leg."""
    _path, robot, kinematics = leaning_robot
    controller = KickController(robot, kinematics)
    engine, params = controller.engine, controller.engine.params
    goal = straight_goal(robot, controller)
    sensors = Sensors(t=0.0, joints=dict(robot.standing_joints))
    plan = controller.plan_kick(goal, sensors)
    assert plan.support == "left"
    rolls = [roll_of(s.trunk) for s in plan.samples(0.01) if s.phase in SINGLE_SUPPORT]
    # the top of the trunk toward the left (support) foot: a negative roll about base_link's x
    assert max(rolls) < -0.02 and min(rolls) >= -params.max_trunk_lean - 1e-9
    t_over = plan.phase_times("trunk_to_support")[1]
    trunk, foot = plan.trunk.sample(t_over), plan.foot.sample(t_over)
    com = kinematics.com_for_poses("left", pose_matrix(trunk), pose_matrix(foot))
    assert np.linalg.norm(com[:2] - engine.stabilizing_target("left")) < 0.002
    margin = params.joint_limit_margin
    assert engine.lean.support_feasible("left", trunk, margin)
    less = np.array(trunk, float)
    less[3] += params.max_trunk_lean / 2 ** BISECTIONS
    less, _bias = engine.balanced_trunk("left", less, foot, plan.com_bias_at(t_over))
    assert not engine.lean.support_feasible("left", less, margin)
    # upright with the CoM over the stabilizing point (the late passes' CoM moved toward the ball,
    # com_shift.py, is another way the support leg may get there)
    upright = KickController(robot, kinematics, replace(params, max_trunk_lean=0.0, max_com_shift=0.0))
    with pytest.raises(GoalUnreachable) as refused:
        upright.plan_kick(goal, sensors)
    assert "limit" in str(refused.value)


def test_a_leaning_kick_stays_up_in_the_simulation(leaning_robot):
    """Seed 114's straight kick in the simulation (servo lag and leg self-collision on, the closed loop's
    IMU measured against the planned lean): the robot stays up, the legs apart, the ball within 15 deg of
    straight at within 20 % of the speed asked."""
    pytest.importorskip("pybullet")
    from dynamic_kick.sim import KidSim
    from dynamic_kick.sim_kick import run_kick
    path, robot, kinematics = leaning_robot
    controller = KickController(robot, kinematics)
    goal = straight_goal(robot, controller)
    sim = KidSim(path, robot=robot)
    try:
        o = run_kick(sim, controller, goal, seed=LEANING_SEED)
    finally:
        sim.close()
    assert_outcome_as_asked(o, goal)
