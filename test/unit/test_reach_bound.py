"""tools/reach_bound.py, the reach's upper bound: a kick that plans has a contact pose the robot model
passes; a ball far out beside one foot, kicked across the robot, cannot be met by either foot at all
(the leg's span), whatever the windup, speed or timing — nor with any trunk pose within the YAML's
limits (--any-trunk)."""
import importlib.util
import os

import numpy as np
import pytest

from dynamic_kick.controller import KickController, Sensors
from dynamic_kick.engine import KickGoal
from dynamic_kick.geometry import inverse
from dynamic_kick.goal_places import GoalPlaces
from dynamic_kick.robot_config import load_robot_yaml

TOOL = os.path.join(os.path.dirname(__file__), "..", "..", "tools", "reach_bound.py")


@pytest.fixture(scope="module")
def bound():
    spec = importlib.util.spec_from_file_location("reach_bound", TOOL)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def setup(kinematics):
    robot = load_robot_yaml()
    controller = KickController(robot, kinematics)
    sensors = Sensors(t=0.0, joints=dict(robot.standing_joints))
    left, right = kinematics.soles_in_base(sensors.joints)
    bias = kinematics.com_in_support("left", sensors.joints)[:2] - inverse(left)[:2, 3]
    return robot, controller, sensors, left, right, bias


def possible(bound, setup, goal):
    robot, controller, _sensors, left, right, bias = setup
    starts = controller.engine.starts(goal, left, right, com_bias=bias)
    return {foot: bound.contact_possible(controller.engine, goal, foot, start)[0] for foot, start in starts.items()}


def test_a_kick_that_plans_can_be_at_the_ball(bound, setup):
    robot, controller, sensors = setup[:3]
    places = GoalPlaces.of(robot, controller.engine.params)
    goal = KickGoal(*places.goal(1.25, -1.0, 0.0, 0.5))      # ahead of the right foot, straight
    assert controller.plan_kick(goal, sensors).kicking_foot == "right"
    assert possible(bound, setup, goal)["right"]


def test_a_far_ball_kicked_across_cannot_be_met_by_either_foot(bound, setup):
    robot, controller = setup[:2]
    places = GoalPlaces.of(robot, controller.engine.params)
    # far out beside the left foot (1.875 half stances), kicked 90 deg to the right
    goal = KickGoal(*places.goal(1.25, 1.875, -90.0, 0.5))
    assert possible(bound, setup, goal) == {"left": False, "right": False}


def test_any_trunk_meets_what_the_plan_trunks_do_and_not_a_ball_beyond_the_legs(bound, setup):
    """--any-trunk: a random trunk pose within the YAML's limits, the CoM anywhere over the support
    foot, finds a contact pose for a goal that plans; for the far ball kicked across, none of many."""
    robot, controller, sensors, left, right, bias = setup
    places = GoalPlaces.of(robot, controller.engine.params)
    engine = controller.engine
    near = KickGoal(*places.goal(1.25, -1.0, 0.0, 0.5))
    assert controller.plan_kick(near, sensors).kicking_foot == "right"
    start = engine.starts(near, left, right, com_bias=bias)["right"]
    assert bound.random_trunk_possible(engine, near, "right", start, 300, np.random.default_rng(1)) is not None
    far = KickGoal(*places.goal(1.25, 1.875, -90.0, 0.5))
    for foot, start in engine.starts(far, left, right, com_bias=bias).items():
        assert bound.random_trunk_possible(engine, far, foot, start, 300, np.random.default_rng(2)) is None
