"""The maker's max_kick_speed checked in the simulation (robot_yaml/ball_speed.py): the top speed a robot's
YAML advertises is one at which its ball leaves at the speed asked. Unit tests of the bisection with a
stand-in ball; the check on a light-legged humanoid the package had not seen, in the simulation."""
import os
import sys

import pytest
import yaml

from dynamic_kick.robot_config import PACKAGE_ROOT, load_robot_config
from dynamic_kick.robot_yaml.ball_speed import LOWEST_FRACTION, MIN_BALL_FRACTION, STEPS, top_ball_speed

sys.path.insert(0, os.path.join(PACKAGE_ROOT, "urdf"))
sys.path.insert(0, os.path.dirname(__file__))
from robot_checks import assert_outcome_as_asked  # noqa: E402


class Ball:
    """A stand-in for BallSpeeds: the ball leaves at `fraction(speed)` of the asked speed (None: no kick
    hit it); records the speeds kicked."""

    def __init__(self, fraction):
        self.fraction, self.asked = fraction, []

    def slowest(self, speed):
        self.asked.append(speed)
        return self.fraction(speed)


def test_a_ball_as_fast_as_asked_keeps_the_planners_top_speed():
    ball = Ball(lambda v: 1.03)
    assert top_ball_speed("", "", 1.4, speeds=ball) == (1.4, None)
    assert ball.asked == [1.4]          # one look at the top speed, nothing more


def test_a_ball_slow_at_speed_lowers_the_top_to_where_it_leaves_as_asked():
    """A foot that loses more of its speed the faster it goes (the light leg's impact): the ball at
    1.1 - 0.4 v of the asked, 0.9 at 0.5 m/s. The top comes down from 1.0 m/s to within the bisection's
    resolution below 0.5 m/s, never above it, and the reason names the speed and the ball's fraction."""
    ball = Ball(lambda v: 1.1 - 0.4 * v)
    top, why = top_ball_speed("", "", 1.0, speeds=ball)
    resolution = (1.0 - LOWEST_FRACTION * 1.0) / 2 ** STEPS
    assert 0.5 - resolution <= top <= 0.5 + 1e-9
    assert 1.1 - 0.4 * top >= MIN_BALL_FRACTION - 1e-9
    assert "max_kick_speed 1.00 m/s" in why and "0.70 of the asked" in why


def test_the_bisection_climbs_where_the_threshold_lies_inside_its_range():
    """The ball at 1.3 - 0.5 v of the asked, 0.9 at 0.8 m/s, from a top of 1.2 m/s: the bisection must step
    up as well as down, and ends within its resolution below 0.8 m/s, never above it."""
    ball = Ball(lambda v: 1.3 - 0.5 * v)
    top, _why = top_ball_speed("", "", 1.2, speeds=ball)
    resolution = (1.2 - LOWEST_FRACTION * 1.2) / 2 ** STEPS
    assert 0.8 - resolution <= top <= 0.8 + 1e-9
    assert top > LOWEST_FRACTION * 1.2          # it climbed off the range's bottom


def test_a_ball_slow_at_every_speed_keeps_the_top_and_says_so():
    """Where even the bisection's lowest speed sends the ball slow, the speed is not what loses it: the top
    stays the planner's and the reason says to measure kick_speed_gain."""
    top, why = top_ball_speed("", "", 1.2, speeds=Ball(lambda v: 0.7))
    assert top == 1.2 and "kick_speed_gain" in why


def test_kicks_that_never_hit_the_ball_do_not_lower_the_top():
    """No kick that hit the ball (refused, missed, fell: the planner and the balance say so) is no
    measurement of the ball's speed."""
    assert top_ball_speed("", "", 0.9, speeds=Ball(lambda v: None)) == (0.9, None)


def test_a_light_legged_humanoid_sends_the_ball_at_the_speed_asked(tmp_path):
    """Seed 914 (0.45 m, 2 kg): its leg's 0.14 kg of effective mass at the foot against the 0.205 kg ball
    stops the foot to about 0.6 of its speed at the touch, and at the planner's top speed (1.11 m/s) its
    foot is not brought back before the follow-through: kick_demo's kicks at 14/15 of it sent the ball at
    0.68-0.71 of the asked. With the YAML as make_robot_yaml writes it, a straight kick in front of the
    right foot and one 15 deg inward in front of the left (14/15 of max_kick_speed) send the ball within
    15 deg and 20 % of the asked, the robot up and the legs apart (the simulation, servo lag and leg
    self-collision on); a ball asked faster than the YAML's top is refused with the reason, not kicked
    slow."""
    pytest.importorskip("pybullet")
    from dynamic_kick.controller import KickController
    from dataclasses import replace
    from dynamic_kick.engine import KickGoal
    from dynamic_kick.goal_places import GoalPlaces
    from dynamic_kick.kinematics import Kinematics
    from dynamic_kick.sim import KidSim
    from dynamic_kick.sim_kick import run_kick
    from dynamic_kick.urdf_text import read_urdf
    from test_random_humanoids import generate
    urdf, text = generate(914, tmp_path)
    robot = load_robot_config(yaml.safe_load(text))
    top = robot.kick_defaults["max_kick_speed"]
    assert "not the planner's" in text and top < 1.11
    kinematics = Kinematics(robot, read_urdf(urdf))
    places = GoalPlaces.of(robot)
    sim = KidSim(urdf, robot=robot)
    try:
        for ahead, aside, deg in ((1.25, -1.125, 0.0), (1.25, 1.125, -15.0)):
            goal = KickGoal(*places.goal(ahead, aside, deg, 14 / 15))
            assert_outcome_as_asked(run_kick(sim, KickController(robot, kinematics), goal, seed=3), goal)
        fast = replace(KickGoal(*places.goal(1.25, -1.125, 0.0, 1.0)), kick_speed=top + 0.1)
        o = run_kick(sim, KickController(robot, kinematics), fast, seed=3)
        assert o.status == "rejected" and "above max_kick_speed %.2f m/s" % top in o.reason, (o.status, o.reason)
        assert not o.ball_hit
    finally:
        sim.close()
