#!/usr/bin/env python3
"""An upper bound of the reach: which refused goals no kick of the engine's design can do, because the
flying foot cannot even be at the ball at the moment of contact. For each goal a reach_benchmark --json
file refused, every foot, face (toe or side), contact point along the face (the exhaustive search's 9),
tilt (5), trunk height (trunk_height or lowered by max_trunk_drop) and pelvis turn (none, towards or
away from the kick, max_trunk_turn) is tried: the flying sole at the contact point at kick_height, the
trunk balanced over the support foot, through the robot model (IK, joint limits, the legs' collision
with `--min-leg-distance`, default 0: the legs merely apart). A goal for which none passes cannot be
kicked whatever the windup, run-up, speed or timing; the others might.

  python3 tools/reach_bound.py REACH.json [--urdf U --robot-yaml Y] [--min-leg-distance D]
  (REACH.json: `rosrun dynamic_kick reach_benchmark --json REACH.json` of the same robot; the workspace
  sourced)
"""
import argparse
import collections
import json
import math
import sys
from dataclasses import replace

import numpy as np

from dynamic_kick.candidates import kicks as candidate_kicks
from dynamic_kick.controller import KickController, Sensors
from dynamic_kick.engine import KickGoal
from dynamic_kick.geometry import inverse, pose_matrix
from dynamic_kick.keyframes import KickGeometry
from dynamic_kick.kick_plan import KickSample
from dynamic_kick.kinematics import Kinematics
from dynamic_kick.robot_config import DEFAULT_URDF, DEFAULT_YAML, load_robot_yaml
from dynamic_kick.search import FootSearch
from dynamic_kick.urdf_text import read_urdf

VARIANTS = ({}, {"crouch": True}, {"pelvis_turn": 1}, {"pelvis_turn": -1},
            {"crouch": True, "pelvis_turn": 1}, {"crouch": True, "pelvis_turn": -1})


def contact_verdicts(engine, goal, kicking, start, search="exhaustive"):
    """(variant, FootSearch, candidate, verdict) of every candidate's contact pose (the sole just at the
    ball at the contact, the trunk balanced) through the robot model, for each trunk variant."""
    for variant in VARIANTS:
        fs = FootSearch(engine, goal, kicking, start, search, variant)
        p = fs.params
        for c in candidate_kicks(goal, kicking, engine.robot, p, [p.windup_distance], offsets=9, tilt_count=5):
            g = KickGeometry.of(goal, c, start.footprint, engine.robot, p)
            contact = g.foot_at(g.contact_point, p.kick_height)
            trunk = pose_matrix(fs.balance(contact)[0])
            yield variant, fs, c, fs.check.poses([KickSample(t=0.0, phase="kick", support=fs.support, trunk=trunk,
                                                             flying_foot=pose_matrix(contact), done=False)])


def contact_possible(engine, goal, kicking, start):
    """(True, None) when some candidate's contact pose passes the robot model, else (False, the last
    reason)."""
    reason = None
    for _variant, _fs, _c, verdict in contact_verdicts(engine, goal, kicking, start):
        if verdict.ok:
            return True, None
        reason = verdict.reason
    return False, reason


def tool_arguments(description):
    """The argument parser of the tools that replan a reach_benchmark --json file: the file, the robot."""
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("reach_json")
    ap.add_argument("--urdf", default=DEFAULT_URDF)
    ap.add_argument("--robot-yaml", default=DEFAULT_YAML)
    return ap


def standing_robot(a):
    """(engine, left sole, right sole, CoM bias) of the robot of `a` (tool_arguments) standing: the stance
    and the CoM's offset from base_link as KickController.plan_kick takes them."""
    robot = load_robot_yaml(a.robot_yaml)
    controller = KickController(robot, Kinematics(robot, read_urdf(a.urdf)))
    sensors = Sensors(t=0.0, joints=dict(robot.standing_joints))
    left, right = controller.kinematics.soles_in_base(sensors.joints)
    bias = controller.kinematics.com_in_support("left", sensors.joints)[:2] - inverse(left)[:2, 3]
    return controller.engine, left, right, bias


def main():
    ap = tool_arguments(__doc__.splitlines()[0])
    ap.add_argument("--min-leg-distance", type=float, default=0.0)
    a = ap.parse_args()
    engine, left, right, bias = standing_robot(a)
    engine.params = replace(engine.params, min_leg_distance=a.min_leg_distance)
    rows = json.load(open(a.reach_json))
    by_dir = collections.OrderedDict()
    for r in sorted(rows, key=lambda r: r["goal"]["kick_yaw"]):
        by_dir.setdefault(round(math.degrees(r["goal"]["kick_yaw"])), []).append(r)
    print("%5s %6s %8s %8s %10s %8s" % ("dir", "goals", "planned", "refused", "impossible", "bound"))
    totals = np.zeros(4, int)
    inner = np.zeros(4, int)
    for d, rs in by_dir.items():
        rs = [r for r in rs if r["status"] != "rejected"]
        planned = sum(r["status"] == "planned" for r in rs)
        impossible = 0
        for r in rs:
            if r["status"] != "unreachable":
                continue
            goal = KickGoal(**{k: v for k, v in r["goal"].items() if k in KickGoal.__dataclass_fields__})
            starts = engine.starts(goal, left, right, com_bias=bias)
            if not any(contact_possible(engine, goal, foot, start)[0] for foot, start in starts.items()):
                impossible += 1
        row = np.array([len(rs), planned, len(rs) - planned, impossible])
        totals += row
        if abs(d) <= 45:
            inner += row
        print("%+5d %6d %8d %8d %10d %7.0f%%" % (d, row[0], row[1], row[2], row[3], 100.0 * (row[0] - row[3]) / row[0]))
        sys.stdout.flush()
    for name, t in (("all", totals), ("|dir|<=45", inner)):
        print("%-9s %4d goals: planned %d (%.1f%%), refused %d, of them impossible at the contact %d: "
              "at most %.1f%% can be kicked" % (name, t[0], t[1], 100.0 * t[1] / t[0], t[2], t[3],
                                                100.0 * (t[0] - t[3]) / t[0]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
