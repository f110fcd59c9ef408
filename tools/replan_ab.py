#!/usr/bin/env python3
"""A running kick's new goal replanned (feet_search.replan_foot: the kick's own pass first, then the
others) against the old way (only the first pass's FootSearch, as before session 14), in-process.

  python3 tools/replan_ab.py accepted kid_humanoid teen_humanoid ...   # late-pass kicks' replans kept
  python3 tools/replan_ab.py cpu                                       # ordinary kicks' replans, CPU A/B

`accepted`: goals from a geometry rule (1.5-1.75 reaches ahead, 1.25 half stances aside or none, five
directions, 2/3 of max_kick_speed) whose plan holds the CoM toward the ball, each changed five small
ways (1-1.5 cm, 4 deg) in raise_foot and in windup: how many replans each way plans, per robot (urdf/NAME.urdf
and .yaml). `cpu`: the kid's ordinary kicks changed four larger ways in windup, both ways alternating
three rounds: accepted, and the CPU of accepted and refused replans. The workspace sourced."""
import argparse
import math
import time
from dataclasses import replace

import numpy as np

import dynamic_kick.engine as engine_module
from dynamic_kick.controller import KickController, Sensors
from dynamic_kick.engine import GoalUnreachable, KickGoal
from dynamic_kick.goal_places import GoalPlaces
from dynamic_kick.kinematics import Kinematics
from dynamic_kick.robot_config import load_robot_yaml
from dynamic_kick.search import FootSearch
from dynamic_kick.urdf_text import read_urdf

OWN_PASS = engine_module.replan_foot


def first_pass_only(engine, goal, kicking, start, search, own):
    return FootSearch(engine, goal, kicking, start, search).run()


def robot(name):
    r = load_robot_yaml("urdf/%s.yaml" % name)
    c = KickController(r, Kinematics(r, read_urdf("urdf/%s.urdf" % name)))
    return c, GoalPlaces.of(r, c.engine.params), Sensors(t=0.0, joints=dict(r.standing_joints))


def changed(goal, dx, dy, deg):
    return replace(goal, ball_x=goal.ball_x + dx, ball_y=goal.ball_y + dy,
                   kick_yaw=goal.kick_yaw + math.radians(deg))


def accepted(names):
    changes = ((0.015, 0.0, 0.0), (0.0, 0.015, 0.0), (0.0, -0.015, 0.0), (-0.01, 0.01, -4.0), (0.0, 0.0, 4.0))
    for name in names:
        c, places, sensors = robot(name)
        counts = {"own pass first": 0, "first pass only": 0}
        n = 0
        for ahead in (1.5, 1.625, 1.75):
            for aside in (-1.25, 0.0, 1.25):
                for deg in (-30, 0, 15, 30, 45):
                    goal = KickGoal(*places.goal(ahead, aside, deg, 2 / 3))
                    try:
                        plan = c.plan_kick(goal, sensors)
                    except GoalUnreachable:
                        continue
                    if not (plan.search_pass or {}).get("com_shift"):
                        continue
                    for phase in ("raise_foot", "windup"):
                        t0, t1 = plan.phase_times(phase)
                        for change in changes:
                            n += 1
                            for label, f in (("own pass first", OWN_PASS), ("first pass only", first_pass_only)):
                                engine_module.replan_foot = f
                                try:
                                    c.engine.replan(changed(goal, *change), plan, t0 + 0.6 * (t1 - t0))
                                    counts[label] += 1
                                except GoalUnreachable:
                                    pass
        engine_module.replan_foot = OWN_PASS
        print("%s: late-pass replans planned, of %d: %s" % (name, n, counts))


def cpu():
    c, places, sensors = robot("kid_humanoid")
    cases = []
    for ahead in (1.25, 1.5):
        for aside in (-1.0, 1.0):
            for deg in (-30, 0, 30):
                goal = KickGoal(*places.goal(ahead, aside, deg, 2 / 3))
                try:
                    plan = c.plan_kick(goal, sensors)
                except GoalUnreachable:
                    continue
                if plan.search_pass:
                    continue
                t0, t1 = plan.phase_times("windup")
                for change in ((0.05, 0.0, 0), (0.0, 0.04, 30), (0.0, -0.04, -30), (0.01, 0.0, 5)):
                    cases.append((plan, changed(goal, *change), (t0 + t1) / 2))
    ways = (("own pass first", OWN_PASS), ("first pass only", first_pass_only))
    times = {label: [] for label, _ in ways}
    for rep in range(3):
        for label, f in ways if rep % 2 == 0 else ways[::-1]:
            engine_module.replan_foot = f
            for plan, goal, t in cases:
                start = time.process_time()
                try:
                    c.engine.replan(goal, plan, t)
                    good = True
                except GoalUnreachable:
                    good = False
                times[label].append((good, time.process_time() - start))
    engine_module.replan_foot = OWN_PASS
    for label, r in times.items():
        acc = [x for g, x in r if g]
        ref = [x for g, x in r if not g]
        print("%s: %d cases x 3 rounds, accepted %d; CPU ms median accepted %.1f, refused %.1f (n=%d), max %.1f"
              % (label, len(cases), len(acc) // 3, 1e3 * np.median(acc) if acc else float("nan"),
                 1e3 * np.median(ref) if ref else float("nan"), len(ref), 1e3 * max(x for _, x in r)))


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="what", required=True)
    sub.add_parser("accepted").add_argument("robots", nargs="+")
    sub.add_parser("cpu")
    args = ap.parse_args()
    accepted(args.robots) if args.what == "accepted" else cpu()
