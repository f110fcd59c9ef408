#!/usr/bin/env python3
"""The joint zeros' margin (zero_errors.py) where it acts: the region's goals (reach_region.REGION) whose plan
without it (joint_zero_error 0, the search as before it) misses it, a random sample of them (--goals N,
--seed S) kicked on --robots R randomized robots each (seeds 1000 x S + R i + k, as reach_benchmark
--kick), without the margin and with the YAML's, the same robots: up, within 15 deg, within 20 % of
the speed, kicks with the legs touching, and each kick that touched.

  python3 tools/zero_error_kicks.py [--goals 20] [--robots 3] [--seed 7] [--workers 1]
      [--stabilizer closed_loop] [--urdf U --robot-yaml Y] [--json FILE]
(the workspace sourced)
"""
import argparse
import json
import math
import random
import sys
from dataclasses import replace

from dynamic_kick.controller import KickController, Sensors
from dynamic_kick.engine import GoalRejected, GoalUnreachable, KickParams
from dynamic_kick.evaluation import Worker, run_tasks, task
from dynamic_kick.feasibility import Feasibility
from dynamic_kick.goal_places import GoalPlaces
from dynamic_kick.reach_region import REGION, region_goals
from dynamic_kick.robot_config import DEFAULT_URDF, DEFAULT_YAML


def at_risk(worker):
    """The region's goals whose plan without the margin misses it."""
    robot, kinematics = worker.robot, worker.kinematics
    own = KickParams.from_dict(robot.kick_defaults)
    controller = KickController(robot, kinematics, replace(own, joint_zero_error=0.0))
    check = Feasibility(robot, own, kinematics)
    sensors = Sensors(t=0.0, joints=dict(robot.standing_joints))
    out = []
    for g in region_goals(REGION, GoalPlaces.of(robot, own)):
        try:
            plan = controller.plan_kick(g, sensors)
        except (GoalRejected, GoalUnreachable):
            continue
        samples = plan.samples()
        if not check.zero_error_verdict(samples, kinematics.trajectory_angles(samples), check.risky_rows(samples)).ok:
            out.append(g)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--goals", type=int, default=20)
    ap.add_argument("--robots", type=int, default=3)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--stabilizer", default="closed_loop")
    ap.add_argument("--urdf", default=DEFAULT_URDF)
    ap.add_argument("--robot-yaml", default=DEFAULT_YAML)
    ap.add_argument("--json")
    a = ap.parse_args()
    goals = at_risk(Worker(robot_yaml=a.robot_yaml, urdf=a.urdf))
    sample = random.Random(a.seed).sample(goals, min(a.goals, len(goals)))
    seeds = [1000 * a.seed + i * a.robots + k for i in range(len(sample)) for k in range(a.robots)]
    of = [g for g in sample for _ in range(a.robots)]
    settings = (("without", {"joint_zero_error": 0.0}), ("with", {}))
    tasks = [task("dynamic", (g.ball_x, g.ball_y, g.kick_yaw, g.kick_speed), seed=s, realism="randomized",
                  stabilizer=a.stabilizer, params=params) for _, params in settings for g, s in zip(of, seeds)]
    out = run_tasks(tasks, workers=a.workers, worker_args=(a.robot_yaml, a.urdf))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(out, f, indent=1, default=float)
    n = len(seeds)
    print("%d of the region's goals miss the margin without it; %d kicked on %d randomized robots each (seeds "
          "%d..%d)" % (len(goals), len(sample), a.robots, seeds[0], seeds[-1]))
    print("%-8s %8s %8s %8s %8s %10s" % ("margin", "kicked", "up", "in 15deg", "+speed", "legs met"))
    for j, (name, _) in enumerate(settings):
        rs = out[j * n:(j + 1) * n]
        kicked = [r for r in rs if r["status"] == "kicked"]
        ok = [r for r in kicked if r["success"]]
        speed = [r for r in ok if abs(r["ball_speed"] / r["goal"]["kick_speed"] - 1.0) <= 0.2]
        met = [r for r in kicked if r.get("leg_contacts", 0)]
        print("%-8s %8d %8d %8d %8d %10d" % (name, len(kicked), sum(not r["fell"] for r in kicked), len(ok),
                                             len(speed), len(met)))
        for r in met:
            g = r["goal"]
            print("    %s seed %d: ball (%.3f, %+.3f) dir %+.0f v %.2f: legs met in %d ticks (%s)%s"
                  % (name, r["task"]["seed"], g["ball_x"], g["ball_y"], math.degrees(g["kick_yaw"]), g["kick_speed"],
                     r["leg_contacts"], ", ".join(r["leg_contact_links"]), ", fell" if r["fell"] else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
