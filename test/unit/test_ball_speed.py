"""The maker's max_kick_speed checked in the simulation (robot_yaml/ball_speed.py): the top speed a robot's
YAML advertises is one at which its ball leaves at the speed asked. Unit tests of the bisection with a
stand-in ball; the check on a light-legged humanoid the package had not seen, in the simulation."""
import os
import sys

import pytest
import yaml

from dynamic_kick.robot_config import PACKAGE_ROOT, load_robot_config
from dynamic_kick.robot_yaml.ball_speed import (DEMO_GOALS, FELL, LOWEST_FRACTION, MIN_BALL_FRACTION, MISSED, STEPS,
                                                BallSpeeds, top_ball_speed)

sys.path.insert(0, os.path.join(PACKAGE_ROOT, "urdf"))
sys.path.insert(0, os.path.dirname(__file__))
from robot_checks import assert_outcome_as_asked  # noqa: E402


class Ball:
    """A stand-in for BallSpeeds: `fraction(speed)` is each kick's outcome at that max_kick_speed (one for
    all four, or a list: the ball's speed over the asked, FELL, MISSED, or None where it did not plan);
    records the speeds kicked."""

    def __init__(self, fraction):
        self.fraction, self.asked = fraction, []

    def kicks(self, speed, stop=False):
        self.asked.append(speed)
        out = self.fraction(speed)
        return list(out) if isinstance(out, (list, tuple)) else [out] * len(DEMO_GOALS)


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


def test_kicks_the_planner_refuses_do_not_lower_the_top():
    """A kick that does not plan at a speed is the planner's refusal, which bounds the speed already: it
    does not lower the top, and the others' balls decide."""
    assert top_ball_speed("", "", 0.9, speeds=Ball(lambda v: None)) == (0.9, None)
    assert top_ball_speed("", "", 0.9, speeds=Ball(lambda v: [None, 1.02, None, 0.97])) == (0.9, None)


def test_a_kick_that_falls_at_speed_lowers_the_top_and_the_note_says_which():
    """All four kicks fall above 0.8 m/s (their balls as fast as asked) and stand below it: a speed at which
    the robot goes over is no speed to advertise. The top comes down from 1.2 m/s to within the
    bisection's resolution below 0.8, and the reason names the kick that fell and the speed."""
    ball = Ball(lambda v: FELL if v > 0.8 else 1.0)
    top, why = top_ball_speed("", "", 1.2, speeds=ball)
    resolution = (1.2 - LOWEST_FRACTION * 1.2) / 2 ** STEPS
    assert 0.8 - resolution <= top <= 0.8 + 1e-9
    assert "max_kick_speed 1.20 m/s the straight kick in front of the right foot fell" in why, why


def test_one_kick_that_misses_lowers_the_top_while_the_others_are_fine():
    """Three kicks send the ball as asked at every speed; the fourth (-15 deg in front of the left foot)
    misses the ball above 1.0 m/s: the top is the fastest at which it hits, and the reason says which kick
    missed at which speeds."""
    ball = Ball(lambda v: [1.0, 1.0, 1.0, MISSED if v > 1.0 else 0.95])
    top, why = top_ball_speed("", "", 1.6, speeds=ball)
    resolution = (1.6 - LOWEST_FRACTION * 1.6) / 2 ** STEPS
    assert 1.0 - resolution <= top <= 1.0 + 1e-9
    assert "max_kick_speed 1.60 m/s the -15 deg kick in front of the left foot missed the ball" in why, why
    assert "at 1.20 m/s the -15 deg kick in front of the left foot missed the ball" in why, why


def test_a_fall_at_the_lowest_speed_does_not_keep_a_top_whose_balls_are_slow():
    """The straight kick with the right foot sends the ball slow above 0.8 m/s (1.2 - 0.5 v of the asked)
    while the left one falls at the bisection's lowest speed (0.6 m/s) alone (a slower kick that balances
    worse): the fall is not what the speed does, so the top still comes down to where the balls are as
    asked, not the planner's slow-ball top, and the reason says the fall at the lowest speed."""
    ball = Ball(lambda v: [1.3 - 0.5 * v, FELL if v < 0.61 else 1.0, 1.0, 1.0])
    top, why = top_ball_speed("", "", 1.2, speeds=ball)
    resolution = (1.2 - LOWEST_FRACTION * 1.2) / 2 ** STEPS
    assert 0.8 - resolution <= top <= 0.8 + 1e-9
    assert "at 0.60 m/s too the straight kick in front of the left foot fell" in why and "not the speed's" in why, why


def test_a_trial_kick_gives_the_same_ball_whatever_was_kicked_before():
    """The maker's figure of a kick must not depend on what the simulation ran before it (one world whose
    clock ran on across resets gave 0.941, 0.941, 0.942 of the asked for the same kick): the kid's
    straight kick in front of the right foot, measured twice and again after a -15 deg kick with the left
    at another speed, sends the ball at exactly the same fraction of the asked."""
    pytest.importorskip("pybullet")
    with open(os.path.join(PACKAGE_ROOT, "urdf", "kid_humanoid.yaml")) as fh:
        text = fh.read()
    speeds = BallSpeeds(text, os.path.join(PACKAGE_ROOT, "urdf", "kid_humanoid.urdf"))
    top = speeds.worker.robot.kick_defaults["max_kick_speed"]
    straight, other = [DEMO_GOALS[0]], [DEMO_GOALS[3]]
    first = speeds.kicks(top, goals=straight)
    assert isinstance(first[0], float) and first[0] > 0.5, first      # the kick hit the ball: a figure
    assert speeds.kicks(top, goals=straight) == first
    between = speeds.kicks(0.8 * top, goals=other)
    assert isinstance(between[0], float), between
    assert speeds.kicks(top, goals=straight) == first


def test_a_light_legged_humanoid_sends_the_ball_at_the_speed_asked(tmp_path):
    """Seed 914 (0.45 m, 2 kg): its leg's 0.14 kg of effective mass at the foot against the 0.205 kg ball
    stops the foot to about 0.6 of its speed at the touch, and at the planner's top speed (1.11 m/s) its
    foot is not brought back before the follow-through: kick_demo's kicks at 14/15 of it sent the ball at
    0.68-0.71 of the asked. With the YAML as make_robot_yaml writes it, its max_kick_speed is below the
    planner's (the YAML made without the simulated check) and the NOTE says why; each of kick_demo's four
    kicks (14/15 of max_kick_speed) that plans sends the ball within 15 deg and 20 % of the asked, the robot
    up and the legs apart (the simulation, servo lag and leg self-collision on), and the straight kicks
    plan; a ball asked faster than the YAML's top is refused with the reason, not kicked slow. Each kick
    starts in a new world, as the maker's trials do (at 0.62 m/s its +15 deg kick is near its balance's
    edge: kicked in a world whose clock had run 11 s, its trunk tipped past 20 deg once in two tries)."""
    pytest.importorskip("pybullet")
    from dynamic_kick.controller import KickController
    from dataclasses import replace
    from dynamic_kick.engine import KickGoal
    from dynamic_kick.goal_places import GoalPlaces
    from dynamic_kick.kinematics import Kinematics
    from dynamic_kick.robot_yaml import make_robot_yaml_file
    from dynamic_kick.sim import KidSim
    from dynamic_kick.sim_kick import run_kick
    from dynamic_kick.urdf_text import read_urdf
    from test_random_humanoids import generate
    urdf, text = generate(914, tmp_path)
    robot = load_robot_config(yaml.safe_load(text))
    top = robot.kick_defaults["max_kick_speed"]
    planners = load_robot_config(yaml.safe_load(make_robot_yaml_file(urdf, check_ball_speed=False)))
    assert top < planners.kick_defaults["max_kick_speed"] and "not the planner's" in text
    places = GoalPlaces.of(robot)

    def kick(goal):
        """A kick from the robot standing in a new world, as the maker's trials (another noise seed, watched
        kick_benchmark's 2 s past its end)."""
        sim = KidSim(urdf, robot=robot)
        try:
            return run_kick(sim, KickController(robot, Kinematics(robot, read_urdf(urdf))), goal, seed=7)
        finally:
            sim.close()

    kicked = []
    for ahead, aside, deg in DEMO_GOALS:
        goal = KickGoal(*places.goal(ahead, aside, deg, 14 / 15))
        o = kick(goal)
        if o.status != "kicked" and deg != 0:
            assert not o.ball_hit     # a side kick the planner refuses: refused, nothing moved
            continue
        assert_outcome_as_asked(o, goal)
        kicked.append(deg)
    assert kicked.count(0.0) == 2, kicked
    fast = replace(KickGoal(*places.goal(1.25, -1.125, 0.0, 1.0)), kick_speed=top + 0.1)
    o = kick(fast)
    assert o.status == "rejected" and "above max_kick_speed %.2f m/s" % top in o.reason, (o.status, o.reason)
    assert not o.ball_hit
