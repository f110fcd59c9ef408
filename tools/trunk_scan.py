#!/usr/bin/env python3
"""Which trunk poses make the refused goals' contacts feasible, and whether the kick then is: for each
goal a reach_benchmark --json file refused (optionally only |direction| <= --max-dir), N random trunk
poses per foot as reach_bound.py --any-trunk draws them (height, pelvis turn, roll, pitch within the
YAML's limits, the CoM anywhere over the support sole), each with one of the candidates' contact poses,
through the robot model; every draw that passes is kept with its trunk parameters in the plan's terms:

  lean_support  the roll toward the support foot (rad; trunk_lean.py's sign), lean_forward the pitch
  (positive: the top forward), turn the pelvis turn toward the kick (search.FootSearch's sign), drop
  below trunk_height, com_x/com_y the CoM's offset from the stabilizing point (com_y toward the flying
  foot positive).

For the first --follow draws per goal that pass, the kick's four poses (kick-ready, the stretch's ends,
the follow-through's end: keyframes.KickGeometry.kick_poses, over the default search's windups and
run-up turns) are checked with (a) that trunk held as drawn, and (b) the same height and orientation
balanced over the stabilizing point for the kick-ready pose (as the plan balances); the table counts
the goals for which some draw passes all four.

  python3 tools/trunk_scan.py REACH.json [--urdf U --robot-yaml Y] [--draws N] [--max-dir DEG]
      [--every K] [--json OUT]
"""
import collections
import json
import math
import sys

import numpy as np

from dynamic_kick.candidates import kicks as candidate_kicks
from dynamic_kick.engine import KickGoal
from dynamic_kick.geometry import pose_matrix
from dynamic_kick.keyframes import KickGeometry
from dynamic_kick.kick_plan import KickSample
from dynamic_kick.search import FootSearch
from reach_bound import contact_possible, plate_contains, standing_robot, tool_arguments, windup_grid


def sample(fs, pose, trunk, phase="kick"):
    return KickSample(t=0.0, phase=phase, support=fs.support, trunk=pose_matrix(trunk),
                      flying_foot=pose_matrix(pose), done=False)


def centred(engine, fs, trunk, foot, target):
    """The trunk moved horizontally so that the CoM (flying foot at `foot`) lies over `target`, or None."""
    trunk = np.array(trunk, float)
    for _ in range(3):
        com = engine.com_model(fs.support, pose_matrix(trunk), foot)
        if com is None:
            return None
        trunk[:2] += target - np.asarray(com[:2])
    return trunk


def kick_passes(fs, c, trunk_of):
    """Whether some default windup and run-up turn of candidate c passes all four kick poses with the
    trunk trunk_of(kick-ready pose) held (None: no such trunk)."""
    for _, _, poses in windup_grid(fs, c, 3):
        trunk = trunk_of(poses["ready"])
        if trunk is None:
            continue
        v = fs.check.poses([sample(fs, poses[n], trunk, "windup" if n == "ready" else "kick")
                            for n in ("ready", "contact_in", "contact_out", "end")])
        if v.ok:
            return True
    return False


def scan_foot(engine, goal, kicking, start, draws, follow, rng):
    """[draw record] of the random trunks with which a candidate's contact pose passes."""
    fs = FootSearch(engine, goal, kicking, start, "exhaustive")
    p = fs.params
    cands = candidate_kicks(goal, kicking, engine.robot, p, [p.windup_distance], offsets=9, tilt_count=5)
    contacts = []
    for c in cands:
        g = KickGeometry.of(goal, c, start.footprint, engine.robot, p)
        contacts.append(pose_matrix(g.foot_at(g.contact_point, p.kick_height)))
    plate = engine.robot.plate(fs.support)
    stab = engine.stabilizing_target(fs.support)
    low = np.array([p.trunk_height - max(p.max_trunk_drop, 0.0), -p.max_trunk_turn, -p.max_trunk_lean,
                    -p.max_trunk_lean, -plate.half_length, -plate.half_width])
    high = np.array([p.trunk_height, p.max_trunk_turn, p.max_trunk_lean, p.max_trunk_lean, plate.half_length,
                     plate.half_width])
    toward_support = 1.0 if fs.support == "right" else -1.0
    towards = np.sign(goal.kick_yaw) if abs(goal.kick_yaw) > 1e-3 else (-1.0 if kicking == "left" else 1.0)
    side = 1.0 if kicking == "left" else -1.0
    out = []
    for _ in range(draws):
        h, yaw, roll, pitch, cx, cy = rng.uniform(low, high)
        i = int(rng.integers(len(contacts)))
        target = plate.centre + np.array([cx, cy])
        trunk = centred(engine, fs, [0.0, 0.0, h, roll, pitch, yaw], contacts[i], target)
        if trunk is None or not plate_contains(plate, engine.com_model(fs.support, pose_matrix(trunk), contacts[i])):
            continue
        if not fs.check.poses([KickSample(t=0.0, phase="kick", support=fs.support, trunk=pose_matrix(trunk),
                                          flying_foot=contacts[i], done=False)]).ok:
            continue
        rec = dict(foot=kicking, face=cands[i].face, lean_support=roll * toward_support, lean_forward=pitch,
                   turn=yaw * towards, drop=p.trunk_height - h, com_x=target[0] - stab[0],
                   com_y=(target[1] - stab[1]) * side)
        if len([r for r in out if "held" in r]) < follow:
            rec["held"] = kick_passes(fs, cands[i], lambda _ready, t=trunk: t)
            shape = [0.0, 0.0, h, roll, pitch, yaw]
            rec["balanced"] = kick_passes(fs, cands[i], lambda ready, s=shape: centred(
                engine, fs, s, pose_matrix(ready), stab))
        out.append(rec)
    return out


def finish(tally, rows, path):
    """Print the tally (counts by what they count); the rows to the JSON file `path` when given."""
    for k, n in tally.items():
        print("%4d  %s" % (n, k))
    if path:
        with open(path, "w") as f:
            json.dump(rows, f, indent=1)
    return 0


def main():
    ap = tool_arguments(__doc__.splitlines()[0])
    ap.add_argument("--draws", type=int, default=2000)
    ap.add_argument("--follow", type=int, default=8, help="draws per foot followed through the kick")
    ap.add_argument("--max-dir", type=float, default=45.0)
    ap.add_argument("--every", type=int, default=1)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--json")
    a = ap.parse_args()
    rng = np.random.default_rng(a.seed)
    engine, left, right, bias = standing_robot(a)
    rows = [r for r in json.load(open(a.reach_json)) if r["status"] == "unreachable"
            and abs(math.degrees(r["goal"]["kick_yaw"])) <= a.max_dir + 0.5][::max(a.every, 1)]
    result, tally = [], collections.Counter()
    for r in rows:
        goal = KickGoal(**{k: v for k, v in r["goal"].items() if k in KickGoal.__dataclass_fields__})
        starts = engine.starts(goal, left, right, com_bias=bias)
        plan_trunk = any(contact_possible(engine, goal, f, s)[0] for f, s in starts.items())
        recs = []
        for foot, start in starts.items():
            recs += scan_foot(engine, goal, foot, start, a.draws, a.follow, rng)
        held = any(x.get("held") for x in recs)
        bal = any(x.get("balanced") for x in recs)
        tally["goals"] += 1
        tally["plan's trunks meet the contact"] += plan_trunk
        tally["a random trunk meets the contact"] += bool(recs)
        tally["... and the kick's 4 poses, trunk held as drawn"] += held
        tally["... and the kick's 4 poses, trunk balanced for kick-ready"] += bal
        med = lambda k: np.median([x[k] for x in recs]) if recs else float("nan")
        print("(%.2f, %+.2f) %+3.0f deg: plan's trunk %s, %4d draws pass (%s) med lean_support %+.2f "
              "forward %+.2f turn %+.2f drop %.3f com %+.3f %+.3f; kick held %s balanced %s" % (
                  goal.ball_x, goal.ball_y, math.degrees(goal.kick_yaw), plan_trunk, len(recs),
                  dict(collections.Counter(x["foot"] for x in recs)), med("lean_support"), med("lean_forward"),
                  med("turn"), med("drop"), med("com_x"), med("com_y"), held, bal))
        sys.stdout.flush()
        result.append(dict(goal=r["goal"], plan_trunk=plan_trunk, draws=recs))
    return finish(tally, result, a.json)


if __name__ == "__main__":
    sys.exit(main())
