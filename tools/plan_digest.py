#!/usr/bin/env python3
"""Whether two trees plan the same kicks, goal by goal: each goal of the quick grid (or the whole region)
planned in-process from the standing robot, its outcome and a digest of the plan (every 10 ms sample's
trunk and flying foot, rounded to 1e-6), or an UNREACHABLE answer's reason, written to a JSON file;
--compare says which goals' answers differ, and apart from them which refusals' reasons.

  python3 tools/plan_digest.py OUT.json [--urdf U --robot-yaml Y] [--region]
  python3 tools/plan_digest.py --compare A.json B.json
  (the workspace sourced; for "before", the same command with another tree's src/ first on PYTHONPATH)
"""
import argparse
import hashlib
import json
import sys
import time

import numpy as np


def digests(urdf, robot_yaml, region):
    from dynamic_kick.controller import KickController
    from dynamic_kick.engine import GoalRejected, GoalUnreachable, KickParams
    from dynamic_kick.goal_places import GoalPlaces
    from dynamic_kick.kinematics import Kinematics
    from dynamic_kick.reach_region import QUICK, REGION, region_goals
    from dynamic_kick.robot_config import load_robot_yaml
    from dynamic_kick.urdf_text import read_urdf
    robot = load_robot_yaml(robot_yaml)
    kinematics = Kinematics(robot, read_urdf(urdf))
    params = KickParams.from_dict(robot.kick_defaults)
    engine = KickController(robot, kinematics, params).engine
    left, right = kinematics.soles_in_base(dict(robot.standing_joints))
    rows, cpu = [], 0.0
    for g in region_goals(REGION if region else QUICK, GoalPlaces.of(robot, params)):
        start = time.process_time()
        try:
            plan = engine.plan(g, left, right)
        except GoalRejected:
            rows.append(dict(status="rejected"))
            continue
        except GoalUnreachable as e:
            rows.append(dict(status="unreachable", reason=str(e)))
            cpu += time.process_time() - start
            continue
        cpu += time.process_time() - start
        poses = np.array([np.concatenate([s.trunk.ravel(), s.flying_foot.ravel()]) for s in plan.samples(0.01)])
        rows.append(dict(status="planned", foot=plan.kicking_foot, end=round(plan.end_time, 6),
                         digest=hashlib.md5(np.round(poses, 6).tobytes()).hexdigest()))
    return rows, cpu


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", nargs="?")
    ap.add_argument("--urdf")
    ap.add_argument("--robot-yaml")
    ap.add_argument("--region", action="store_true", help="the whole region, not the quick grid")
    ap.add_argument("--compare", nargs=2, metavar=("A", "B"))
    a = ap.parse_args()
    if a.compare:
        rows = [json.load(open(path)) for path in a.compare]
        # the answers (outcome, foot, plan digest); the UNREACHABLE reasons (where both files have them) apart
        answers = [[{k: v for k, v in r.items() if k != "reason"} for r in rs] for rs in rows]
        differ = [i for i, (x, y) in enumerate(zip(*answers)) if x != y]
        print("%d of %d goals the same%s" % (len(rows[0]) - len(differ), len(rows[0]),
                                             "; differ: %s" % differ if differ else ""))
        reasons = [i for i, (x, y) in enumerate(zip(*rows)) if "reason" in x and "reason" in y]
        other = [i for i in reasons if rows[0][i]["reason"] != rows[1][i]["reason"]]
        if reasons:
            print("%d of %d refusals' reasons the same%s" % (len(reasons) - len(other), len(reasons),
                                                             "; differ: %s" % other if other else ""))
        return 1 if differ or len(rows[0]) != len(rows[1]) else 0
    from dynamic_kick.robot_config import DEFAULT_URDF, DEFAULT_YAML
    rows, cpu = digests(a.urdf or DEFAULT_URDF, a.robot_yaml or DEFAULT_YAML, a.region)
    with open(a.out, "w") as fh:
        json.dump(rows, fh, indent=0)
    print("planned %d of %d goals (%.1f s CPU)" % (sum(r["status"] == "planned" for r in rows),
                                                  sum(r["status"] != "rejected" for r in rows), cpu))
    return 0


if __name__ == "__main__":
    sys.exit(main())
