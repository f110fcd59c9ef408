#!/usr/bin/env python3
"""Two settings of the planner compared in one process: each goal of a reach_benchmark --json file planned
under A and under B in turn (alternating which goes first, so the machine's load falls on both alike),
with the CPU time of each answer; prints per setting and outcome the count and the CPU median, p95 and
max, and the goals B plans that A does not and the other way round.

  python3 tools/plan_ab.py REACH.json [--status unreachable,planned] [--every N] [--slowest N]
                           [--a KEY=VALUE ...] [--b KEY=VALUE ...] [--gate-a 0|1] [--gate-b 0|1]
                           [--rev-a REV] [--passes-b JSON] [--urdf U --robot-yaml Y] [--json OUT]
  (--a/--b: kick parameters other than the YAML's; --gate-a/--gate-b: search.CONTACT_GATE; --rev-a: A is
  the planner of that git revision (e.g. main: its src/dynamic_kick, loaded beside this tree's as another
  package, with this build's IK binding); the workspace sourced)
"""
import argparse
import importlib
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import replace

import dynamic_kick

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def package_of(rev):
    """The dynamic_kick package of git revision `rev` as package `dynamic_kick_a` (its planning modules
    import each other relatively), with this build's IK binding; None: this tree's."""
    if rev is None:
        return dynamic_kick
    where = tempfile.mkdtemp(prefix="plan_ab_")
    archive = subprocess.run(["git", "-C", ROOT, "archive", rev, "src/dynamic_kick"], check=True,
                             stdout=subprocess.PIPE).stdout
    subprocess.run(["tar", "-x", "-C", where], input=archive, check=True)
    name = "dynamic_kick_a"
    os.rename(os.path.join(where, "src", "dynamic_kick"), os.path.join(where, name))
    sys.path.insert(0, where)
    package = importlib.import_module(name)
    # one binding per process (pybind11 registers its types once): the revision's modules use this one's
    sys.modules[name + "._leg_ik"] = importlib.import_module("dynamic_kick._leg_ik")
    return package


class Planner:
    """One setting: the package's controller with the parameters `sets`, its gate, the robot standing."""

    def __init__(self, package, urdf, robot_yaml, sets, gate, extra_passes=()):
        mod = {m: importlib.import_module("%s.%s" % (package.__name__, m)) for m in (
            "search", "controller", "engine", "kinematics", "robot_config", "urdf_text")}
        self.search, self.engine, self.gate = mod["search"], mod["engine"], gate
        self.passes = tuple(self.search.SEARCHES["default"]["passes"]) + tuple(extra_passes)
        robot = mod["robot_config"].load_robot_yaml(robot_yaml)
        kinematics = mod["kinematics"].Kinematics(robot, mod["urdf_text"].read_urdf(urdf))
        values = {k: float(v) for k, v in (i.split("=", 1) for i in sets)}
        params = replace(self.engine.KickParams.from_dict(robot.kick_defaults), **values)
        self.controller = mod["controller"].KickController(robot, kinematics, params)
        self.sensors = mod["controller"].Sensors(t=0.0, joints=dict(robot.standing_joints))

    def plan(self, goal):
        """(status, CPU ms) of one goal (a dict of KickGoal's fields)."""
        g = self.engine.KickGoal(**{k: v for k, v in goal.items() if k in self.engine.KickGoal.__dataclass_fields__})
        self.search.CONTACT_GATE = self.gate
        self.search.SEARCHES["default"]["passes"] = self.passes
        t = time.process_time()
        try:
            self.controller.plan_kick(g, self.sensors)
            status = "planned"
        except self.engine.GoalUnreachable:
            status = "unreachable"
        return status, 1000.0 * (time.process_time() - t)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("reach_json")
    ap.add_argument("--status", default="unreachable,planned", help="the goals of these outcomes in the file")
    ap.add_argument("--every", type=int, default=1, help="every N-th of them")
    ap.add_argument("--slowest", type=int, default=0, help="only the N of them whose answer took the most CPU in the file")
    ap.add_argument("--a", nargs="*", default=[], metavar="KEY=VALUE")
    ap.add_argument("--b", nargs="*", default=[], metavar="KEY=VALUE")
    ap.add_argument("--gate-a", type=int, default=1)
    ap.add_argument("--gate-b", type=int, default=1)
    ap.add_argument("--rev-a", default=None, help="A: the planner of this git revision (default: this tree's)")
    ap.add_argument("--passes-b", default="[]", help="B: passes after the search's own (a JSON list of "
                    "search.PASSES-like dicts, e.g. '[{\"pelvis_turn\": 1, \"run_up_turns\": 5}]')")
    from dynamic_kick.robot_config import DEFAULT_URDF, DEFAULT_YAML
    ap.add_argument("--urdf", default=DEFAULT_URDF)
    ap.add_argument("--robot-yaml", default=DEFAULT_YAML)
    ap.add_argument("--json", help="every goal's outcomes and CPU ms under A and B here, and the goals gained and lost")
    a = ap.parse_args()
    settings = {"A": Planner(package_of(a.rev_a), a.urdf, a.robot_yaml, a.a, a.gate_a == 1),
                "B": Planner(dynamic_kick, a.urdf, a.robot_yaml, a.b, a.gate_b == 1, json.loads(a.passes_b))}
    rows = [r for r in json.load(open(a.reach_json)) if r["status"] in a.status.split(",")]
    if a.slowest:
        rows = sorted(rows, key=lambda r: -r["cpu"])[:a.slowest]
    rows = rows[::a.every]
    results = {"A": [], "B": []}
    for i, r in enumerate(rows):
        for name in ("A", "B") if i % 2 == 0 else ("B", "A"):
            status, ms = settings[name].plan(r["goal"])
            results[name].append((status, ms, r["goal"]))
    for name, rs in results.items():
        for status in ("planned", "unreachable"):
            ts = sorted(x[1] for x in rs if x[0] == status)
            if ts:
                print("%s %-11s %4d  CPU ms median %.1f, p95 %.1f, max %.1f" % (
                    name, status, len(ts), statistics.median(ts), ts[int(0.95 * (len(ts) - 1))], ts[-1]))
    gained = [b[2] for a_, b in zip(results["A"], results["B"]) if b[0] == "planned" and a_[0] != "planned"]
    lost = [b[2] for a_, b in zip(results["A"], results["B"]) if b[0] != "planned" and a_[0] == "planned"]
    print("B plans %d goals A does not, A %d that B does not (of %d)" % (len(gained), len(lost), len(rows)))
    for label, goals in (("gained", gained), ("lost", lost)):
        for g in goals:
            print("  %s: ball (%.3f, %+.3f) m, %+.0f deg, %.1f m/s" % (
                label, g["ball_x"], g["ball_y"], g["kick_yaw"] * 57.29577951308232, g["kick_speed"]))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(dict(gained=gained, lost=lost,
                           goals=[dict(goal=ra[2], a=ra[:2], b=rb[:2]) for ra, rb in zip(results["A"], results["B"])]),
                      f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
