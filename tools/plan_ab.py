#!/usr/bin/env python3
"""Two settings of the planner compared in one process: each goal of a reach_benchmark --json file planned
under A and under B in turn (alternating which goes first, so the machine's load falls on both alike),
with the CPU time of each answer; prints per setting and outcome the count and the CPU median, p95 and
max, and the goals B plans that A does not and the other way round.

  python3 tools/plan_ab.py REACH.json [--status unreachable,planned] [--every N]
                           [--a KEY=VALUE ...] [--b KEY=VALUE ...] [--gate-a 0|1] [--gate-b 0|1]
                           [--urdf U --robot-yaml Y] [--json OUT]
  (--a/--b: kick parameters other than the YAML's; --gate-a/--gate-b: search.CONTACT_GATE; the
  workspace sourced)
"""
import argparse
import json
import statistics
import sys
import time
from dataclasses import replace

from dynamic_kick import search
from dynamic_kick.controller import KickController, Sensors
from dynamic_kick.engine import GoalUnreachable, KickGoal, KickParams
from dynamic_kick.kinematics import Kinematics
from dynamic_kick.robot_config import DEFAULT_URDF, DEFAULT_YAML, load_robot_yaml
from dynamic_kick.urdf_text import read_urdf


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("reach_json")
    ap.add_argument("--status", default="unreachable,planned", help="the goals of these outcomes in the file")
    ap.add_argument("--every", type=int, default=1, help="every N-th of them")
    ap.add_argument("--a", nargs="*", default=[], metavar="KEY=VALUE")
    ap.add_argument("--b", nargs="*", default=[], metavar="KEY=VALUE")
    ap.add_argument("--gate-a", type=int, default=1)
    ap.add_argument("--gate-b", type=int, default=1)
    ap.add_argument("--urdf", default=DEFAULT_URDF)
    ap.add_argument("--robot-yaml", default=DEFAULT_YAML)
    ap.add_argument("--json", help="the goals gained and lost by B here")
    a = ap.parse_args()
    robot = load_robot_yaml(a.robot_yaml)
    kinematics = Kinematics(robot, read_urdf(a.urdf))

    def controller(sets):
        values = {k: float(v) for k, v in (i.split("=", 1) for i in sets)}
        return KickController(robot, kinematics, replace(KickParams.from_dict(robot.kick_defaults), **values))
    settings = {"A": (controller(a.a), a.gate_a == 1), "B": (controller(a.b), a.gate_b == 1)}
    sensors = Sensors(t=0.0, joints=dict(robot.standing_joints))
    rows = [r for r in json.load(open(a.reach_json)) if r["status"] in a.status.split(",")][::a.every]
    results = {"A": [], "B": []}
    for i, r in enumerate(rows):
        goal = KickGoal(**{k: v for k, v in r["goal"].items() if k in KickGoal.__dataclass_fields__})
        for name in ("A", "B") if i % 2 == 0 else ("B", "A"):
            c, gate = settings[name]
            search.CONTACT_GATE = gate
            t = time.process_time()
            try:
                c.plan_kick(goal, sensors)
                status = "planned"
            except GoalUnreachable:
                status = "unreachable"
            results[name].append((status, 1000.0 * (time.process_time() - t), r["goal"]))
    for name, rs in results.items():
        for status in ("planned", "unreachable"):
            ts = sorted(x[1] for x in rs if x[0] == status)
            if ts:
                print("%s %-11s %4d  CPU ms median %.1f, p95 %.1f, max %.1f" % (
                    name, status, len(ts), statistics.median(ts), ts[int(0.95 * (len(ts) - 1))], ts[-1]))
    gained = [b[2] for a_, b in zip(results["A"], results["B"]) if b[0] == "planned" and a_[0] != "planned"]
    lost = [b[2] for a_, b in zip(results["A"], results["B"]) if b[0] != "planned" and a_[0] == "planned"]
    print("B plans %d goals A does not, A %d that B does not (of %d)" % (len(gained), len(lost), len(rows)))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(dict(gained=gained, lost=lost), f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
