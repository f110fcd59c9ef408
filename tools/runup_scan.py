#!/usr/bin/env python3
"""The refused goals of a reach_benchmark --json file planned again with this tree: which plan now, by
which pass, with what run-up turn, and what the kick phase's foot path looks like (the run-up from the
kick-ready point: how far the foot ever moves back from the ball along the kick direction, how far it
swings across the kick line past the constant-speed stretch's line; the contact's heading off the
kick direction), and each goal's planning CPU.

  python3 tools/runup_scan.py REACH.json [--max-dir 45 | --min-dir 60] [--every N] [--json OUT]
      [--urdf U --robot-yaml Y]
(the workspace sourced)
"""
import argparse
import json
import math
import time

import numpy as np



def kick_path(plan, step=0.002):
    """(back, across, heading, turn, peak) of the kick phase up to the contact: the most the flying foot
    moves away from the ball along the kick direction (m), the most it crosses the line of the
    constant-speed stretch to the side away from the kick-ready point (m), the largest angle of its way
    off the kick direction on the stretch (rad), the run-up's turn (kick-ready point to the stretch's
    start against the kick direction, rad), its peak speed (m/s)."""
    t0, _t1 = plan.phase_times("kick")
    ts = np.arange(t0, plan.t_contact + 1e-9, step)
    xy = np.array([plan.foot.sample(t)[:2] for t in ts])
    velocity = np.array([plan.foot.sample(t, 1)[:2] for t in ts])
    d = np.asarray(plan.direction, float)
    n = np.array([-d[1], d[0]])
    along, side = xy @ d, xy @ n
    back = float(np.max(np.maximum.accumulate(along) - along))
    off_stretch = np.nonzero(np.linalg.norm(velocity - plan.foot_velocity * d, axis=1) > 1e-6)[0]
    entry = min(int(off_stretch[-1]) + 1 if len(off_stretch) else 0, len(ts) - 1)
    start = side[0] - side[entry]
    across = float(max(0.0, np.max(-(side[:entry + 1] - side[entry]) * np.sign(start)))) if abs(start) > 1e-6 else 0.0
    way = np.diff(xy[entry:], axis=0)
    heading = max([abs(math.atan2(q @ n, q @ d)) for q in way if np.linalg.norm(q) > 1e-9] or [0.0])
    run = xy[entry] - xy[0]
    turn = math.atan2(run @ n, run @ d)
    peak = float(np.max(np.linalg.norm(velocity, axis=1)))
    return back, across, heading, turn, peak


def arguments(description, max_dir=90.0):
    """The command line both scans take (this one, budget_scan.py): REACH.json, the directions, the sample."""
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("reach")
    ap.add_argument("--max-dir", type=float, default=max_dir)
    ap.add_argument("--min-dir", type=float, default=0.0)
    ap.add_argument("--every", type=int, default=1)
    ap.add_argument("--json")
    ap.add_argument("--urdf")
    ap.add_argument("--robot-yaml")
    return ap.parse_args()


def refused(a):
    """(engine, left sole, right sole, the refused goals' rows of a.reach in a's directions, every a.every-th)."""
    from dynamic_kick.controller import KickController
    from dynamic_kick.engine import KickParams
    from dynamic_kick.kinematics import Kinematics
    from dynamic_kick.robot_config import DEFAULT_URDF, DEFAULT_YAML, load_robot_yaml
    from dynamic_kick.urdf_text import read_urdf
    robot = load_robot_yaml(a.robot_yaml or DEFAULT_YAML)
    kinematics = Kinematics(robot, read_urdf(a.urdf or DEFAULT_URDF))
    engine = KickController(robot, kinematics, KickParams.from_dict(robot.kick_defaults)).engine
    left, right = kinematics.soles_in_base(dict(robot.standing_joints))
    rows = [r for r in json.load(open(a.reach)) if r["status"] == "unreachable"
            and a.min_dir - 1e-6 <= abs(math.degrees(r["goal"]["kick_yaw"])) <= a.max_dir + 1e-6][::a.every]
    return engine, left, right, rows


def main():
    a = arguments(__doc__.splitlines()[0])
    from dynamic_kick.engine import GoalUnreachable, KickGoal
    engine, left, right, rows = refused(a)
    out = []
    for r in rows:
        g = KickGoal(**r["goal"])
        c = time.process_time()
        try:
            plan = engine.plan(g, left, right)
        except GoalUnreachable:
            plan = None
        cpu = time.process_time() - c
        row = dict(goal=r["goal"], cpu=cpu, planned=plan is not None)
        if plan is not None:
            back, across, heading, turn, peak = kick_path(plan)
            row.update(turn=turn, peak=peak, foot=plan.kicking_foot, search_pass=plan.search_pass, back=back, across=across,
                       heading=heading)
        out.append(row)
        print("%.2f %+.2f %+4.0f %.1f  %s %s" % (g.ball_x, g.ball_y, math.degrees(g.kick_yaw), g.kick_speed,
              "PLANNED" if plan is not None else "-      ", "turn %+.2f rad, peak %.2f m/s %s back %.1f mm across %.1f mm heading %.3f rad"
              % (turn, peak, row["search_pass"], 1000 * row["back"], 1000 * row["across"], row["heading"])
              if plan is not None else ""), "%.0f ms" % (1000 * cpu), flush=True)
    cpus = sorted(o["cpu"] for o in out)
    print("planned %d of %d refused; CPU median %.1f ms, max %.1f ms" % (
        sum(o["planned"] for o in out), len(out), 1000 * cpus[len(cpus) // 2], 1000 * cpus[-1]))
    return dump(a.json, out)


def dump(path, rows):
    """rows to the JSON file `path` (none when path is empty); the exit code."""
    if path:
        with open(path, "w") as fh:
            json.dump(rows, fh, indent=0)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
