"""Goals relative to the robot's feet (dynamic_kick.goal_places): on the kid humanoid the demo's and the
benchmark's goals are the metres they were; on the small humanoid they follow its feet and stance."""
import importlib.machinery
import importlib.util
import math
import os

import pytest

from dynamic_kick.goal_places import GoalPlaces
from dynamic_kick.robot_config import PACKAGE_ROOT, load_robot_yaml

KID = GoalPlaces.of(load_robot_yaml())
SMALL = GoalPlaces.of(load_robot_yaml(os.path.join(PACKAGE_ROOT, "urdf", "small_humanoid.yaml")))


def script(name):
    path = os.path.join(PACKAGE_ROOT, "scripts", name)
    loader = importlib.machinery.SourceFileLoader(name, path)
    module = importlib.util.module_from_spec(importlib.util.spec_from_loader(name, loader))
    loader.exec_module(module)
    return module


def test_kid_units():
    assert (KID.reach, KID.half_stance, KID.max_kick_speed) == pytest.approx((0.16, 0.08, 1.5))
    assert KID.goal(1.25, -1.125, 15, 14 / 15) == pytest.approx((0.20, -0.09, math.radians(15), 1.4))


def test_kid_benchmark_grid_is_the_old_metres():
    kb = script("kick_benchmark")
    full = kb.in_metres(kb.FULL, KID)
    assert full["xs"] == pytest.approx([0.10, 0.15, 0.20, 0.25, 0.30])
    assert full["ys"] == pytest.approx([-0.20, -0.15, -0.10, -0.05, 0.0, 0.05, 0.10, 0.15, 0.20])
    assert full["speeds"] == pytest.approx([0.7, 1.3])
    quick = kb.in_metres(kb.QUICK, KID)
    assert quick["xs"] == pytest.approx([0.15, 0.25]) and quick["speeds"] == pytest.approx([0.8, 1.4])
    demo = script("kick_demo")
    assert [KID.goal(*k[1:]) for k in demo.KICKS][5] == pytest.approx((0.20, 0.05, math.radians(-60), 1.0))


def test_small_goals_follow_its_feet():
    """The small robot's ball in front of its foot: ahead of the toes, beside the centre line by half
    the stance, at a speed its servos manage."""
    robot = load_robot_yaml(os.path.join(PACKAGE_ROOT, "urdf", "small_humanoid.yaml"))
    x, y, _yaw, v = SMALL.goal(1.0, 1.0, 0, 1.0)
    assert x == pytest.approx(robot.sole_length / 2 + 0.07) and y == pytest.approx(robot.foot_distance / 2)
    assert v == pytest.approx(robot.kick_defaults["max_kick_speed"])
    assert SMALL.reach < KID.reach and SMALL.half_stance < KID.half_stance


@pytest.mark.parametrize("name", ["kid_humanoid", "small_humanoid", "teen_humanoid", "cad_humanoid"])
def test_the_simulations_starting_ball_is_clear_of_every_robots_feet(name):
    """sim_node's ball where the launch files give no metres: 1.25 reaches ahead, the kid's old 0.2 m
    (a fixed 0.2 m would overlap the teen's 0.27 m feet: 0.135 m + the 0.07 m ball)."""
    from dynamic_kick.geometry import distance_to_rectangle
    from dynamic_kick.goal_places import ball_place
    import numpy as np
    robot = load_robot_yaml(os.path.join(PACKAGE_ROOT, "urdf", name + ".yaml"))
    for aside in (0.0, -1.125):
        x, y = ball_place(robot, "", "", 1.25, aside)
        for side in (1, -1):
            foot = np.eye(4)
            foot[1, 3] = side * robot.foot_distance / 2
            assert distance_to_rectangle((x, y), foot, robot.sole_length, robot.sole_width) > 0.07 + 0.01
    if name == "kid_humanoid":
        assert ball_place(robot, "", "", 1.25, -1.125) == pytest.approx((0.2, -0.09))
    assert ball_place(robot, "0.3", 0.1) == (0.3, 0.1)
