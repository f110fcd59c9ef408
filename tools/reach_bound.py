#!/usr/bin/env python3
"""An upper bound of the reach: which refused goals no kick of the engine's design can do, because the
flying foot cannot even be at the ball at the moment of contact. For each goal a reach_benchmark --json
file refused, every foot, face (toe or side), contact point along the face (the exhaustive search's 9),
tilt (5), trunk height (trunk_height or lowered by max_trunk_drop), pelvis turn (none, towards or
away from the kick, max_trunk_turn) and the CoM over the stabilizing point or moved toward the ball
(the late passes: com_shift.py) is tried: the flying sole at the contact point at kick_height, the
trunk balanced over the support foot, through the robot model (IK, joint limits, the legs' collision
with `--min-leg-distance`, default 0: the legs merely apart). A goal for which none passes cannot be
kicked whatever the windup, run-up, speed or timing; the others might.

--any-trunk N loosens the trunk (a looser bound: what the robot could do at all, not what the plan's
trunk does): for a goal that none of those passes, N trunk poses per foot are drawn at random, each
with one of the candidates' contact poses — the trunk height anywhere from trunk_height -
max_trunk_drop to trunk_height, the pelvis turn within +-max_trunk_turn, the trunk's roll and pitch
within +-max_trunk_lean, and the trunk moved horizontally so that the CoM lies at a random point of
the support foot's plate (not only over the stabilizing point) — through the same robot model. The
table then counts a goal impossible only when none of them passes either; the draws that found a pose
say how near the sampling is to converging (the median and largest draw needed).

  python3 tools/reach_bound.py REACH.json [--urdf U --robot-yaml Y] [--min-leg-distance D] [--any-trunk N]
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

from dynamic_kick.candidates import approaches, kicks as candidate_kicks, windup_distances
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
            {"crouch": True, "pelvis_turn": 1}, {"crouch": True, "pelvis_turn": -1},
            {"com_shift": True}, {"com_shift": True, "crouch": True})   # the search's late passes' trunks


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


def random_trunk_possible(engine, goal, kicking, start, draws, rng):
    """The draw (1-based) of the first of `draws` random trunk poses (--any-trunk) with which one of the
    candidates' contact poses passes the robot model, or None."""
    fs = FootSearch(engine, goal, kicking, start, "exhaustive")
    p = fs.params
    contacts = []
    for c in candidate_kicks(goal, kicking, engine.robot, p, [p.windup_distance], offsets=9, tilt_count=5):
        g = KickGeometry.of(goal, c, start.footprint, engine.robot, p)
        contacts.append(pose_matrix(g.foot_at(g.contact_point, p.kick_height)))
    plate = engine.robot.plate(fs.support)
    low = np.array([p.trunk_height - max(p.max_trunk_drop, 0.0), -p.max_trunk_turn, -p.max_trunk_lean,
                    -p.max_trunk_lean, -plate.half_length, -plate.half_width])
    high = np.array([p.trunk_height, p.max_trunk_turn, p.max_trunk_lean, p.max_trunk_lean, plate.half_length,
                     plate.half_width])
    for k in range(draws):
        h, yaw, roll, pitch, cx, cy = rng.uniform(low, high)
        foot = contacts[rng.integers(len(contacts))]
        target = plate.centre + np.array([cx, cy])
        trunk = np.array([0.0, 0.0, h, roll, pitch, yaw])
        com = None
        for _ in range(3):   # the CoM follows the trunk nearly rigidly: two steps put it at the target
            com = engine.com_model(fs.support, pose_matrix(trunk), foot)
            if com is None:
                break
            trunk[:2] += target - np.asarray(com[:2])
        if com is None or not plate_contains(plate, engine.com_model(fs.support, pose_matrix(trunk), foot)):
            continue
        verdict = fs.check.poses([KickSample(t=0.0, phase="kick", support=fs.support, trunk=pose_matrix(trunk),
                                             flying_foot=foot, done=False)])
        if verdict.ok:
            return k + 1
    return None


def windup_grid(fs, c, turns):
    """(candidate, its KickGeometry, its four kick poses) for candidate c at each of the default windups (nine, the
    longest 3x the shortest run-up) and `turns` run-up turns: the grid reach_gap and trunk_scan walk."""
    p = fs.params
    for w in windup_distances(p, fs.engine.min_run_up, count=9, longest=3.0):
        for u in approaches(p, turns):
            k = replace(c, windup=w, approach=u)
            g = KickGeometry.of(fs.goal, k, fs.start.footprint, fs.robot, p)
            yield k, g, g.kick_poses(k.windup, p, k.approach)


def plate_contains(plate, com):
    """Whether the CoM (x, y, ...) lies over the foot plate (None: the legs could not take the poses)."""
    if com is None:
        return False
    d = np.abs(np.asarray(com[:2]) - plate.centre)
    return bool(d[0] <= plate.half_length and d[1] <= plate.half_width)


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
    ap.add_argument("--any-trunk", type=int, default=0, metavar="N",
                    help="N random trunk poses per foot for a goal the plan's trunks cannot meet (a looser bound)")
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    rng = np.random.default_rng(a.seed)
    draws_needed = []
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
            if any(contact_possible(engine, goal, foot, start)[0] for foot, start in starts.items()):
                continue
            found = None
            for foot, start in starts.items() if a.any_trunk else ():
                found = random_trunk_possible(engine, goal, foot, start, a.any_trunk, rng)
                if found is not None:
                    draws_needed.append(found)
                    break
            if found is None:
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
    if a.any_trunk:
        print("any trunk: %d goals the plan's trunks cannot meet have a random trunk pose that does (draws needed: "
              "median %s, largest %s of %d per foot)" % (len(draws_needed), int(np.median(draws_needed)) if draws_needed
                                                        else "-", max(draws_needed, default="-"), a.any_trunk))
    return 0


if __name__ == "__main__":
    sys.exit(main())
