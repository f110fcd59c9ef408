"""A class of goals that only the search's later passes reach (search.PASSES: the trunk lowered, the pelvis
turned by the support hip's yaw, the run-up turned): a ball beyond a foot's outer edge kicked 30 degrees
inward. Eq. (2)'s kicks at trunk_height cannot kick it (the kick-ready pose lies beyond the leg's span or
the thighs cross); with the passes it plans, and the planned kick kicks the ball in the simulation (robot
up, direction within 15 deg, speed within 20 %, the legs never touching). Goals placed from the robot's
feet and stance (goal_places)."""
import math
from dataclasses import replace

import pytest

from dynamic_kick.controller import KickController, Sensors
from dynamic_kick.engine import GoalUnreachable, KickGoal
from dynamic_kick.evaluation import Worker, task
from dynamic_kick.goal_places import GoalPlaces
from dynamic_kick.kick_params import KickParams
from dynamic_kick.robot_config import load_robot_yaml
import robot_checks

ROBOT = load_robot_yaml()
PARAMS = KickParams.from_dict(ROBOT.kick_defaults)
PLACES = GoalPlaces.of(ROBOT, PARAMS)
# ahead of the stance, beside a foot's outer edge (aside 1.875: the kid humanoid's |y| = 0.15 m, 0.07 m
# outside the foot's centre), kicked 30 deg across the robot, mirrored
OUTSIDE = [(ahead, side * 1.875, -side * 30) for ahead in (1.0, 1.25) for side in (1, -1)]
# what the later passes add, switched off
WITHOUT = dict(max_trunk_drop=0.0, max_trunk_turn=0.0, max_run_up_turn=0.0)


def controller(kinematics, **params):
    return KickController(ROBOT, kinematics, replace(PARAMS, **params))


def standing():
    return Sensors(t=0.0, joints=dict(ROBOT.standing_joints))


@pytest.mark.parametrize("ahead,aside,deg", OUTSIDE)
def test_a_ball_outside_a_foot_kicked_inward_plans_with_the_passes(kinematics, ahead, aside, deg):
    goal = KickGoal(*PLACES.goal(ahead, aside, deg, 2 / 3))
    with pytest.raises(GoalUnreachable):
        controller(kinematics, **WITHOUT).plan_kick(goal, standing())
    plan = controller(kinematics).plan_kick(goal, standing())
    # the foot on the ball's side kicks it, the trunk lowered and the pelvis turned for it
    assert plan.kicking_foot == ("left" if aside > 0 else "right")
    t = 0.5 * (plan.phases[2][1] + plan.phases[3][2])      # between the windup's start and the kick's end
    trunk = plan.trunk.sample(t)
    assert trunk[2] == pytest.approx(PARAMS.trunk_height - PARAMS.max_trunk_drop, abs=1e-3)
    assert abs(trunk[5]) == pytest.approx(PARAMS.max_trunk_turn, abs=1e-3)
    # and it ends standing: the trunk back at the standing height, the pelvis straight
    end = plan.trunk.sample(plan.end_time)
    assert abs(end[5]) < 1e-6 and end[2] > trunk[2] + 0.5 * PARAMS.max_trunk_drop


@pytest.fixture(scope="module")
def worker():
    return Worker()


@pytest.mark.parametrize("ahead,aside,deg", [OUTSIDE[0], OUTSIDE[3]])
def test_a_ball_outside_a_foot_kicked_inward_is_kicked_in_the_simulation(worker, ahead, aside, deg):
    goal = PLACES.goal(ahead, aside, deg, 2 / 3)
    robot_checks.assert_kicked_as_asked(worker.run(task("dynamic", goal, seed=3)), goal)
