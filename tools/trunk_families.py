#!/usr/bin/env python3
"""Which one-parameter trunk family lets the refused goals' kicks pass: for each goal a reach_benchmark
--json file refused (|direction| <= --max-dir), each foot, the plan's first two trunks (trunk_height,
lowered by max_trunk_drop) and each family below at amounts up to its bound, the kick's four poses
(kick-ready, the stretch's ends, the follow-through's end) with the trunk balanced for the kick-ready
pose and held, as the search's stage 2 checks them, over the default search's candidates (faces,
contact points, tilts), windups and run-up turns. A goal counts under a family when some amount passes
all four poses and the plan's own trunk (amount 0) does not.

  lean_ball     the trunk's top leaned horizontally toward the ball (from the support sole), roll and
                pitch, up to max_trunk_lean
  roll_flying   rolled toward the flying foot, up to max_trunk_lean
  pitch_fwd     pitched forward, up to max_trunk_lean
  pitch_back    pitched back, up to max_trunk_lean
  com_ball      the CoM balanced over a point moved from the stabilizing point toward the ball, up to the
                support plate's edge less --com-margin
  python3 tools/trunk_families.py REACH.json [--urdf U --robot-yaml Y] [--every K] [--json OUT]
"""
import collections
import json
import math
import sys

import numpy as np

from dynamic_kick.candidates import kicks as candidate_kicks
from dynamic_kick.engine import KickGoal
from dynamic_kick.geometry import pose_matrix
from dynamic_kick.keyframes import balanced_trunk
from dynamic_kick.search import FootSearch
from reach_bound import standing_robot, tool_arguments
from trunk_scan import finish, kick_passes

FAMILIES = ("lean_ball", "roll_flying", "pitch_fwd", "pitch_back", "com_ball")
AMOUNTS = (0.25, 0.5, 0.75, 1.0)


def trunk_for(fs, family, amount, ready, com_margin):
    """The trunk (6-vector) of `family` at `amount` (fraction of its bound) balanced for the kick-ready
    pose, or None."""
    e, p = fs.engine, fs.params
    target = e.stabilizing_target(fs.support)
    plate = e.robot.plate(fs.support)
    # the ball in the support sole frame (the footprint maps base_footprint there: KickGeometry.of)
    ball_s = (np.asarray(fs.start.footprint) @ np.array([fs.goal.ball_x, fs.goal.ball_y, 0.0, 1.0]))[:2]
    u = ball_s - plate.centre
    u = u / max(np.linalg.norm(u), 1e-9)
    roll, pitch, lean = 0.0, p.trunk_pitch, amount * p.max_trunk_lean
    away = -1.0 if fs.support == "right" else 1.0    # roll sign toward the flying foot
    if family == "lean_ball":
        pitch += lean * u[0]
        roll += -lean * u[1]
    elif family == "roll_flying":
        roll += away * lean
    elif family == "pitch_fwd":
        pitch += lean
    elif family == "pitch_back":
        pitch -= lean
    elif family == "com_ball":
        reach = np.array([plate.half_length - com_margin, plate.half_width - com_margin]) * amount
        target = target + np.clip(u * np.max(reach) * 2, -reach, reach)
    shape = np.array([0.0, 0.0, p.trunk_height, roll, pitch, fs.trunk_yaw])
    trunk, _bias = balanced_trunk(e.com_model, target, fs.support, shape, ready, fs.start.com_bias)
    return trunk


def passes(fs, cands, trunk_of):
    """Whether some candidate of cands passes the kick's four poses with the trunk trunk_of(ready)."""
    return any(kick_passes(fs, c, trunk_of) for c in cands)


def main():
    ap = tool_arguments(__doc__.splitlines()[0])
    ap.add_argument("--max-dir", type=float, default=45.0)
    ap.add_argument("--every", type=int, default=1)
    ap.add_argument("--com-margin", type=float, default=0.01)
    ap.add_argument("--json")
    a = ap.parse_args()
    engine, left, right, bias = standing_robot(a)
    rows = [r for r in json.load(open(a.reach_json)) if r["status"] == "unreachable"
            and abs(math.degrees(r["goal"]["kick_yaw"])) <= a.max_dir + 0.5][::max(a.every, 1)]
    tally, out = collections.Counter(), []
    for r in rows:
        goal = KickGoal(**{k: v for k, v in r["goal"].items() if k in KickGoal.__dataclass_fields__})
        starts = engine.starts(goal, left, right, com_bias=bias)
        found = {}
        plan_ok = False
        for variant in ({}, {"crouch": True}):
            for foot, start in starts.items():
                fs = FootSearch(engine, goal, foot, start, "default", variant)
                cands = candidate_kicks(goal, foot, engine.robot, fs.params, [fs.params.windup_distance],
                                        offsets=3, tilt_count=3)
                if passes(fs, cands, lambda ready: fs.balance(ready)[0]):
                    plan_ok = True
                for fam in FAMILIES:
                    if fam in found:
                        continue
                    for amount in AMOUNTS:
                        if passes(fs, cands, lambda ready: trunk_for(fs, fam, amount, ready, a.com_margin)):
                            found[fam] = (amount, foot, bool(variant))
                            break
        tally["goals"] += 1
        tally["plan's trunk passes the 4 poses"] += plan_ok
        for fam in FAMILIES:
            tally["%s passes" % fam] += fam in found
            tally["%s gains (plan's fails)" % fam] += fam in found and not plan_ok
        tally["any family gains"] += bool(found) and not plan_ok
        print("(%.2f, %+.2f) %+3.0f deg %.1f: plan %s %s" % (goal.ball_x, goal.ball_y, math.degrees(goal.kick_yaw),
                                                         goal.kick_speed, plan_ok, found))
        sys.stdout.flush()
        out.append(dict(goal=r["goal"], plan=plan_ok, found={k: list(v) for k, v in found.items()}))
    return finish(tally, out, a.json)


if __name__ == "__main__":
    sys.exit(main())
