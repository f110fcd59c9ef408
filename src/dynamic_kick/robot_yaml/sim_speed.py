"""The ball's speed the robot sends, measured in the simulation (`make_robot_yaml --measure-speed`): the
YAML's kick_speed_gain and max_kick_speed from kicks, not only from the servos' limits. The foot meets the
ball inelastically and the servos push it on: a light leg on weak servos sends the ball at 0.6-0.8 of the
foot's speed, and a foot asked faster than the servos' torque drives it arrives slower than planned
(Known limits in the README). Neither is in the plan; both show in the ball's speed.

The straight kicks in front of each foot (kick_demo's, 14/15 of max_kick_speed) are kicked in the
simulation (ideal robot, lockstep): v got/asked within TOLERANCE of 1 keeps the YAML. Else the gain is
set to the ratio (the foot driven that much faster, or slower) and the kicks are kicked again; a ball
still too slow means the robot cannot send it that fast, and max_kick_speed comes down to the fastest
ball either run sent (then a last run corrects the gain once more). Plain Python over the in-process
simulation (pybullet)."""
import math
import os
import re
import statistics
import tempfile
from typing import List, Optional, Tuple

import yaml

TOLERANCE = 0.1            # v got/asked this near 1: the measurement's spread, nothing to correct
SPEED_FRACTION = 14 / 15   # of max_kick_speed: the speed the kicks are measured at (kick_demo's)
GOALS = ((1.25, -1.125), (1.25, 1.125))   # (ahead, aside) in goal_places' units: in front of each foot
GAIN_RANGE = (0.4, 2.0)    # a measured gain outside this is no kick's: not used


class _Kicks:
    """The straight kicks of a robot YAML's text in the simulation, at a gain and a top speed."""

    def __init__(self, yaml_text: str, urdf_path: str):
        from ..evaluation import Worker
        from ..goal_places import GoalPlaces
        from ..kick_params import KickParams
        fd, self._path = tempfile.mkstemp(suffix=".yaml")
        with os.fdopen(fd, "w") as fh:
            fh.write(yaml_text)
        self.worker = Worker(self._path, urdf_path)
        self.places = GoalPlaces.of(self.worker.robot, KickParams.from_dict(self.worker.robot.kick_defaults))
        self.runs: List[str] = []

    def close(self):
        os.unlink(self._path)

    def ratio(self, gain: float, top: float) -> Optional[float]:
        """The median v got/asked of the straight kicks at SPEED_FRACTION x top with this gain, over those
        that planned, hit the ball and stayed up; None if none did."""
        from ..evaluation import task
        speed = SPEED_FRACTION * top
        ratios, outcomes = [], []
        for i, (ahead, aside) in enumerate(GOALS):
            goal = (self.places.x(ahead), self.places.y(aside), 0.0, speed)
            d = self.worker.run(task("dynamic", goal, seed=i, params=dict(kick_speed_gain=gain, max_kick_speed=top)))
            if d["status"] == "kicked" and d["ball_hit"] and not d["fell"]:
                ratios.append(d["ball_speed"] / speed)
                outcomes.append("%.2f" % ratios[-1])
            else:
                outcomes.append("fell" if d["status"] == "kicked" and d["fell"] else d["status"])
        self.runs.append("gain %.2f at %.2f m/s: %s" % (gain, speed, ", ".join(outcomes)))
        return statistics.median(ratios) if ratios else None


def measured_speed(yaml_text: str, urdf_path: str) -> Tuple[float, float, str]:
    """(kick_speed_gain, max_kick_speed, what was measured) for the robot of the YAML's text; its own
    values where the kicks come within TOLERANCE or cannot be measured."""
    kick = yaml.safe_load(yaml_text)["kick"]
    gain, top = float(kick.get("kick_speed_gain", 1.0)), float(kick["max_kick_speed"])
    kicks = _Kicks(yaml_text, urdf_path)
    try:
        r0 = kicks.ratio(gain, top)
        if r0 is None or abs(r0 - 1) <= TOLERANCE or not GAIN_RANGE[0] <= gain * r0 <= GAIN_RANGE[1]:
            return gain, top, "; ".join(kicks.runs)
        gain *= r0
        r1 = kicks.ratio(gain, top)
        if r1 is not None and r1 >= 1 - TOLERANCE:
            if r1 > 1 + TOLERANCE:
                gain *= r1
            return gain, top, "; ".join(kicks.runs)
        # the ball too slow with the foot driven faster (or that kick refused): the robot's fastest ball is
        # the fastest either run sent
        top = math.floor(min(1.0, max(r0, r1 or 0.0)) * top * 100) / 100
        r2 = kicks.ratio(gain, top)
        if r2 is not None and abs(r2 - 1) > TOLERANCE and GAIN_RANGE[0] <= gain * r2 <= GAIN_RANGE[1]:
            gain *= r2
        return gain, top, "; ".join(kicks.runs)
    finally:
        kicks.close()


def with_measured_speed(yaml_text: str, urdf_path: str) -> str:
    """The YAML's text with kick_speed_gain and max_kick_speed from the simulation (measured_speed), each
    commented with the runs."""
    kick = yaml.safe_load(yaml_text)["kick"]
    gain, top, runs = measured_speed(yaml_text, urdf_path)
    if abs(gain - float(kick.get("kick_speed_gain", 1.0))) < 5e-3 and abs(top - float(kick["max_kick_speed"])) < 5e-3:
        note = "# NOTE: the straight kicks in the simulation (make_robot_yaml --measure-speed), v got/asked: %s: " \
               "kick_speed_gain and max_kick_speed kept" % runs
        return _after_header(yaml_text, note)
    why = "measured in the simulation (--measure-speed): straight kicks, v got/asked %s" % runs
    text = _set(yaml_text, "kick_speed_gain", "%.2f" % gain, "ball speed per foot speed at contact, " + why)
    if abs(top - float(kick["max_kick_speed"])) >= 5e-3:
        text = _set(text, "max_kick_speed", "%.2f" % top, "m/s: the fastest ball the straight kicks sent, " + why)
    return text


def _set(text: str, key: str, value: str, comment: str) -> str:
    line = "  %s: %s" % (key, value)
    new, n = re.subn(r"(?m)^  %s: .*$" % key, "%s%s# %s" % (line, " " * max(2, 30 - len(line)), comment), text)
    if n != 1:
        raise ValueError("the YAML has %d lines of kick.%s" % (n, key))
    return new


def _after_header(text: str, line: str) -> str:
    lines = text.splitlines()
    at = next(i for i, l in enumerate(lines) if not l.startswith("#"))
    return "\n".join(lines[:at] + [line] + lines[at:]) + "\n"
