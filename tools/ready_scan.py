#!/usr/bin/env python3
"""Whether a dense, continuous set of kick-ready points finds kicks the search's grid lacks: for each goal a
reach_benchmark --json file refused, every foot, trunk variant (tools/reach_bound.py's six), face, contact
point (9) and tilt (5) whose poses from the constant-speed stretch on pass the robot model (the search's
family check, kick_families.py) has its kick-ready pose checked (IK, joint limits, the legs
min_leg_distance apart, the trunk where the search's trunk model puts it) at the default search's
windups x run-up turns (9 x 5) and on a dense grid over the same ranges (--windups x --turns); a family
whose dense kick-ready points pass where the grid's do not then has its kick's poses checked as stage 2
does (the trunk balanced, the servos through the contact and on the run-up). Prints per goal the
families, how many have a kick-ready point on the grid, on the dense set, on the dense set only, and of
those how many pass stage 2; the failing kick-ready poses' causes (the joint at its limit, out of reach,
the two links of a collision).

  python3 tools/ready_scan.py REACH.json [--urdf U --robot-yaml Y] [--every N] [--windups 19 --turns 13]
"""
import collections
import json
import math
import re
import sys
from dataclasses import replace

import numpy as np

from dynamic_kick.candidates import approaches, windup_distances
from dynamic_kick.candidates import kicks as candidate_kicks
from dynamic_kick.engine import KickGoal
from dynamic_kick.geometry import pose_matrices
from dynamic_kick.search import FootSearch
from reach_bound import VARIANTS, standing_robot, tool_arguments   # tools/, beside this script


def cause(check):
    """What stopped a kick-ready pose: the joint at its limit, out of reach, or the colliding links."""
    if check.kind == "collision":
        return "collision %s/%s" % check.links
    if "out of reach" in check.reason:
        return "out of reach"
    m = re.search(r"limits \(([A-Za-z_]+)", check.reason)
    return "limit %s" % m.group(1) if m else check.reason[-60:]


def ready_checks(fs, c, points):
    """The robot model's verdict on c's kick-ready pose for each (windup, turn) of `points`."""
    p = fs.params
    g = fs.family_geometry(c)
    base, gain, raised = fs.trunk_model()
    out = []
    for w, u in points:
        ready = g.foot_at(g.ready_surface_point(w, p, u), p.kick_height)
        trunk = np.array(base, float)
        trunk[:2] += gain @ (ready[:2] - raised[:2])
        T, F = pose_matrices([trunk, ready])
        out.append(fs.check.servos.validate_poses(fs.support, T[None], F[None], "windup", p.min_leg_distance))
    return out


def scan_goal(engine, goal, starts, a):
    counts, causes = collections.Counter(), collections.Counter()
    for foot, start in starts.items():
        for variant in VARIANTS:
            fs = FootSearch(engine, goal, foot, start, "default", dict(variant, run_up_turns=5))
            p = fs.params
            grid_w, grid_u = windup_distances(p, engine.min_run_up), approaches(p, 5)
            grid = [(w, u) for w in grid_w for u in grid_u]
            dense = [(float(w), float(u)) for w in np.linspace(min(grid_w), max(grid_w), a.windups)
                     for u in np.linspace(-p.max_run_up_turn, p.max_run_up_turn, a.turns)]
            for c in candidate_kicks(goal, foot, engine.robot, p, [p.windup_distance], offsets=9, tilt_count=5):
                if not fs.family_verdict(c).ok:
                    continue
                counts["families"] += 1
                on_grid = any(v.ok for v in ready_checks(fs, c, grid))
                checks = ready_checks(fs, c, dense)
                passing = [pt for pt, v in zip(dense, checks) if v.ok]
                causes.update(cause(v) for v in checks if not v.ok)
                counts["grid"] += on_grid
                counts["dense"] += bool(passing)
                if passing and not on_grid:
                    counts["dense only"] += 1
                    k = next((k for k in (replace(c, windup=w, approach=u) for w, u in passing)
                              if fs.kick_poses(k, fs.geometry(k)).ok), None)
                    counts["of them stage 2"] += k is not None
    return counts, causes


def main():
    ap = tool_arguments(__doc__.splitlines()[0])
    ap.add_argument("--every", type=int, default=1, help="every N-th refused goal")
    ap.add_argument("--windups", type=int, default=19, help="dense windups from the grid's shortest to its longest")
    ap.add_argument("--turns", type=int, default=13, help="dense run-up turns over +-max_run_up_turn")
    a = ap.parse_args()
    engine, left, right, bias = standing_robot(a)
    rows = [r for r in json.load(open(a.reach_json)) if r["status"] == "unreachable"][::max(a.every, 1)]
    goals, all_causes = collections.Counter(), collections.Counter()
    for r in rows:
        goal = KickGoal(**{k: v for k, v in r["goal"].items() if k in KickGoal.__dataclass_fields__})
        counts, causes = scan_goal(engine, goal, engine.starts(goal, left, right, com_bias=bias), a)
        all_causes.update(causes)
        goals.update(k for k, n in counts.items() if n)
        goals["dense, none on the grid"] += counts["dense"] > 0 and counts["grid"] == 0
        print("(%.3f, %+.3f) %+4.0f deg %.1f m/s  %s  %s" % (
            goal.ball_x, goal.ball_y, math.degrees(goal.kick_yaw), goal.kick_speed, dict(counts),
            dict(causes.most_common(3))))
        sys.stdout.flush()
    print("%d refused goals; goals with a family whose shared poses pass %d, with a kick-ready point on the grid "
          "%d, on the dense set %d (%d with none on the grid), with a family that has one on the dense set only %d, "
          "its kick passing stage 2 %d" % (
              len(rows), goals["families"], goals["grid"], goals["dense"], goals["dense, none on the grid"],
              goals["dense only"], goals["of them stage 2"]))
    print("the failing dense kick-ready poses: %s" % ", ".join("%s %d" % kv for kv in all_causes.most_common(8)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
