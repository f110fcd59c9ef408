"""The CoM held toward the ball in single support (com_shift.py, the search's late passes): the target
lies on the way from the stabilizing point to the ball, max_com_shift of the way to the support sole's
edge; a ball far ahead beside the flying foot, which the flying leg cannot reach with the CoM over the
stabilizing point, is kicked with the CoM moved toward it, and the kick does what was asked."""
from dataclasses import replace

import numpy as np
import pytest

from dynamic_kick.com_shift import shifted_target
from dynamic_kick.controller import KickController, Sensors
from dynamic_kick.engine import GoalUnreachable, KickGoal
from dynamic_kick.geometry import pose_matrix
from dynamic_kick.goal_places import GoalPlaces
from dynamic_kick.kinematics import Kinematics
from dynamic_kick.robot_config import DEFAULT_URDF, DEFAULT_YAML, load_robot_yaml
from dynamic_kick.urdf_text import read_urdf

from robot_checks import assert_outcome_as_asked

SINGLE_SUPPORT = ("raise_foot", "windup", "kick", "move_back")


def test_the_target_lies_toward_the_ball_a_fraction_of_the_way_to_the_sole_edge():
    """For balls ahead, beside, behind and diagonal of the support foot: the target lies on the line from
    the stabilizing point to the ball, inside the plate, the fraction's share of the way to its edge
    (fraction 1: on the edge); fraction 0, or a ball over the stabilizing point, leaves the stabilizing
    point as it is."""
    plate = load_robot_yaml(DEFAULT_YAML).plate("left")
    half = np.array([plate.half_length, plate.half_width])
    stab = plate.centre + np.array([0.01, -0.005])
    for ball in ([0.25, 0.0], [0.0, -0.2], [-0.3, 0.05], [0.2, -0.15], [0.1, 0.3]):
        ball = stab + np.array(ball)
        edge = shifted_target(plate, stab, ball, 1.0)
        assert np.max(np.abs(edge - plate.centre) - half) == pytest.approx(0.0, abs=1e-9)   # on the edge
        for fraction in (0.25, 0.5, 0.75):
            t = shifted_target(plate, stab, ball, fraction)
            assert np.all(np.abs(t - plate.centre) <= half + 1e-12)
            assert np.linalg.norm(t - stab) == pytest.approx(fraction * np.linalg.norm(edge - stab))
            u, v = (t - stab) / np.linalg.norm(t - stab), (ball - stab) / np.linalg.norm(ball - stab)
            assert u @ v == pytest.approx(1.0)
        assert np.array_equal(shifted_target(plate, stab, ball, 0.0), stab)
    assert np.array_equal(shifted_target(plate, stab, stab, 0.5), stab)


@pytest.fixture(scope="module")
def kid():
    robot = load_robot_yaml(DEFAULT_YAML)
    return robot, Kinematics(robot, read_urdf(DEFAULT_URDF))


def far_ball(robot, controller):
    """A ball far ahead of the left foot, beside it (1.6 reaches ahead, 1.25 half stances aside), kicked
    15 deg outward at 2/3 of max_kick_speed."""
    return KickGoal(*GoalPlaces.of(robot, controller.engine.params).goal(1.625, 1.25, 15.0, 2 / 3))


def test_a_far_ball_beside_the_flying_foot_is_planned_with_the_com_toward_it(kid):
    """Refused with the CoM over the stabilizing point (max_com_shift 0: the leg cannot reach the kick's
    poses); planned with it, the left foot kicking, the CoM over the support sole moved toward the ball
    in single support by at least a third of max_com_shift's share of the way to the sole's edge."""
    robot, kinematics = kid
    controller = KickController(robot, kinematics)
    engine, params = controller.engine, controller.engine.params
    assert params.max_com_shift > 0
    goal = far_ball(robot, controller)
    sensors = Sensors(t=0.0, joints=dict(robot.standing_joints))
    held = KickController(robot, Kinematics(robot, read_urdf(DEFAULT_URDF)), replace(params, max_com_shift=0.0,
                                                                                   max_swing_turn=0.0))
    with pytest.raises(GoalUnreachable):
        held.plan_kick(goal, sensors)
    plan = controller.plan_kick(goal, sensors)
    assert plan.support == "right"
    stab = engine.stabilizing_target("right")
    plate = robot.plate("right")
    full = shifted_target(plate, stab, plan.ball, params.max_com_shift)
    toward = (plan.ball - stab) / np.linalg.norm(plan.ball - stab)
    # at the kick's start (the kick-ready pose, for which the trunk is balanced and then held)
    t0 = plan.phase_times("kick")[0]
    com = kinematics.com_for_poses("right", pose_matrix(plan.trunk.sample(t0)), pose_matrix(plan.foot.sample(t0)))
    assert (com[:2] - stab) @ toward >= np.linalg.norm(full - stab) / 3
    for s in plan.samples(0.01):
        if s.phase in SINGLE_SUPPORT:
            c = kinematics.com_for_poses("right", s.trunk, s.flying_foot)
            assert np.all(np.abs(c[:2] - plate.centre) <= [plate.half_length, plate.half_width]), (s.phase, c)


def test_a_kick_with_the_com_toward_the_ball_does_what_was_asked(kid):
    """That kick in the simulation (servo lag and leg self-collision on, closed loop): the robot stays up,
    the legs apart, the ball within 15 deg and 20 % of the direction and speed asked."""
    pytest.importorskip("pybullet")
    from dynamic_kick.sim import KidSim
    from dynamic_kick.sim_kick import run_kick
    robot, kinematics = kid
    controller = KickController(robot, kinematics)
    goal = far_ball(robot, controller)
    sim = KidSim(DEFAULT_URDF, robot=robot)
    try:
        o = run_kick(sim, controller, goal, seed=3)
    finally:
        sim.close()
    assert_outcome_as_asked(o, goal)
