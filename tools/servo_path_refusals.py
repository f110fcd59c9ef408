#!/usr/bin/env python3
"""What the check of the legs on the servos' path (ServoChecks.servo_path_verdict) refuses, and whether
those kicks touched: the region (reach_region.REGION) planned with the check and without it, in one
process; each goal only the unchecked plans kicks in the simulation (ideal robot, then randomized
robots of --seeds), with the legs' contacts counted. With --rerun, a reach_benchmark --kick-json run's
falls and kicks with the legs touching are kicked again with the check on and off (is it the check?).

  python3 tools/servo_path_refusals.py [--seeds 2001 2002] [--urdf U --robot-yaml Y]
  python3 tools/servo_path_refusals.py --rerun KICKS.json
(the workspace sourced)
"""
import argparse
import json
import math
import sys

from dynamic_kick.controller import KickController, Sensors
from dynamic_kick.engine import GoalRejected, GoalUnreachable, KickGoal
from dynamic_kick.evaluation import Worker, task
from dynamic_kick.goal_places import GoalPlaces
from dynamic_kick.reach_region import REGION, region_goals
from dynamic_kick.robot_config import DEFAULT_URDF, DEFAULT_YAML
from dynamic_kick.servo_checks import ServoChecks, Verdict
from dynamic_kick.sim import KidSim
from dynamic_kick.sim_kick import run_kick

CHECK = ServoChecks.servo_path_verdict


def checked(on):
    """The servos' path check on (the package's) or off (every path passes)."""
    ServoChecks.servo_path_verdict = CHECK if on else (lambda self, samples, angles: Verdict(True))


def planned(worker, goals):
    sensors = Sensors(t=0.0, joints=dict(worker.robot.standing_joints))
    controller = KickController(worker.robot, worker.kinematics)
    out = []
    for g in goals:
        try:
            controller.plan_kick(g, sensors)
            out.append(True)
        except (GoalRejected, GoalUnreachable):
            out.append(False)
    return out


def kick(worker, sim, goal, seed, stabilizer=None):
    c = worker.controller(task("dynamic", (goal.ball_x, goal.ball_y, goal.kick_yaw, goal.kick_speed), seed=seed,
                               stabilizer=stabilizer))
    return run_kick(sim, c, goal, seed=seed)


def line(label, seed, goal, out):
    return "%-10s seed %5d  ball (%.2f, %+.2f) %+4.0f deg %.1f m/s: %s, legs touched in %d ticks" % (
        label, seed, goal.ball_x, goal.ball_y, math.degrees(goal.kick_yaw), goal.kick_speed,
        "fell" if out.fell else ("ok" if out.success else "missed"), out.leg_contacts)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="*", default=[2001, 2002], help="randomized robots")
    ap.add_argument("--urdf", default=DEFAULT_URDF)
    ap.add_argument("--robot-yaml", default=DEFAULT_YAML)
    ap.add_argument("--rerun", metavar="KICKS.json", help="a reach_benchmark --kick-json run")
    a = ap.parse_args()
    w = Worker(robot_yaml=a.robot_yaml, urdf=a.urdf)
    if a.rerun:
        runs = [k for k in json.load(open(a.rerun)) if k["fell"] or k["leg_contacts"]]
        for on in (True, False):
            checked(on)
            sim = KidSim(a.urdf, robot=w.robot, realism=runs[0]["task"]["realism"] if runs else "ideal")
            for k in runs:
                g, t = k["goal"], k["task"]
                goal = KickGoal(g["ball_x"], g["ball_y"], g["kick_yaw"], g["kick_speed"])
                print(line("check " + ("on" if on else "off"), t["seed"], goal,
                           kick(w, sim, goal, t["seed"], t["stabilizer"])), flush=True)
        return 0
    goals = region_goals(REGION, GoalPlaces.of(w.robot))
    checked(True)
    with_check = planned(w, goals)
    checked(False)
    without = planned(w, goals)
    refused = [g for g, on, off in zip(goals, with_check, without) if off and not on]
    print("region: %d planned with the check, %d without; %d refused by it only, %d planned by it only"
          % (sum(with_check), sum(without), len(refused), sum(on and not off for on, off in zip(with_check, without))))
    touched = kicks = 0
    for realism, seeds in (("ideal", [1]), ("randomized", a.seeds)):
        sim = KidSim(a.urdf, robot=w.robot, realism=realism)
        for goal in refused:
            for seed in seeds:
                out = kick(w, sim, goal, seed)          # planned without the check (it is off)
                kicks += 1
                touched += out.leg_contacts > 0
                print(line(realism, seed, goal, out), flush=True)
    print("kicked without the check: the legs touched in %d of %d kicks" % (touched, kicks))
    return 0


if __name__ == "__main__":
    sys.exit(main())
