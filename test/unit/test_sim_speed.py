"""make_robot_yaml --measure-speed (robot_yaml/sim_speed.py): the YAML's kick_speed_gain and max_kick_speed
from straight kicks in the simulation. The rule on a stand-in for the simulation (a robot whose ball
leaves at a fixed share of the foot's speed, up to the fastest foot its servos drive); the simulation's
side is the survey's (tools/random_survey.py --measure-speed)."""
import math

import pytest
import yaml

from dynamic_kick.robot_yaml import sim_speed

YAML = "# header\nframes: {}\nkick:\n  kick_speed_gain: 1.0         # x\n  max_kick_speed: 1.5          # y\n"


class _Robot:
    """The ball leaves at `transfer` x the foot's speed, the foot no faster than `foot_top` m/s; kicks
    whose foot speed is above `plan_top` do not plan."""

    def __init__(self, transfer, foot_top=math.inf, plan_top=math.inf):
        self.transfer, self.foot_top, self.plan_top = transfer, foot_top, plan_top

    def __call__(self, _text, _urdf):
        robot, runs = self, []

        class Kicks:
            def __init__(self):
                self.runs = runs

            def ratio(self, gain, top):
                asked = sim_speed.SPEED_FRACTION * top
                foot = asked / gain
                runs.append("gain %.2f at %.2f" % (gain, asked))
                if foot > robot.plan_top:
                    return None
                return robot.transfer * min(foot, robot.foot_top) / asked

            def close(self):
                pass
        return Kicks()


def measured(monkeypatch, robot):
    monkeypatch.setattr(sim_speed, "_Kicks", robot)
    return sim_speed.measured_speed(YAML, "robot.urdf")


def test_a_robot_that_sends_the_ball_as_asked_keeps_its_yaml(monkeypatch):
    gain, top, runs = measured(monkeypatch, _Robot(transfer=1.05))
    assert (gain, top) == (1.0, 1.5) and runs.count("gain") == 1


def test_a_light_leg_drives_its_foot_faster(monkeypatch):
    gain, top, _ = measured(monkeypatch, _Robot(transfer=0.7))
    assert gain == pytest.approx(0.7) and top == 1.5


def test_a_fast_ball_slows_the_foot(monkeypatch):
    gain, top, _ = measured(monkeypatch, _Robot(transfer=1.3))
    assert gain == pytest.approx(1.3) and top == 1.5


def test_a_robot_whose_servos_cannot_drive_the_foot_faster_advertises_its_fastest_ball(monkeypatch):
    """Transfer 0.7, the foot no faster than 1.5 m/s: the fastest ball is 1.05 m/s; the YAML's top speed
    comes down so that its 14/15 is a ball the robot sends, and a ball asked at it goes as asked."""
    robot = _Robot(transfer=0.7, foot_top=1.5)
    gain, top, _ = measured(monkeypatch, robot)
    assert top < 1.5 and gain == pytest.approx(0.7, abs=0.05)
    asked = sim_speed.SPEED_FRACTION * top
    assert abs(robot.transfer * min(asked / gain, robot.foot_top) / asked - 1) <= sim_speed.TOLERANCE


def test_a_kick_refused_with_the_new_gain_lowers_the_top_speed(monkeypatch):
    gain, top, _ = measured(monkeypatch, _Robot(transfer=0.7, plan_top=1.6))
    assert top < 1.5 and sim_speed.SPEED_FRACTION * top / gain <= 1.6


def test_the_yaml_says_what_was_measured(monkeypatch):
    monkeypatch.setattr(sim_speed, "_Kicks", _Robot(transfer=0.7, foot_top=1.5))
    text = sim_speed.with_measured_speed(YAML, "robot.urdf")
    kick = yaml.safe_load(text)["kick"]
    assert kick["kick_speed_gain"] < 0.75 and kick["max_kick_speed"] < 1.5
    assert text.count("measured in the simulation (--measure-speed)") == 2
    monkeypatch.setattr(sim_speed, "_Kicks", _Robot(transfer=1.0))
    kept = sim_speed.with_measured_speed(YAML, "robot.urdf")
    assert yaml.safe_load(kept)["kick"] == yaml.safe_load(YAML)["kick"] and "# NOTE: the straight kicks" in kept
