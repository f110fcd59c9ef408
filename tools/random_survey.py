#!/usr/bin/env python3
"""Random humanoids through the path a team follows: per seed, urdf/gen_random_humanoid.py's robot, its
YAML from make_robot_yaml untouched, the quick reach grid planned (reach_benchmark --quick's 84 goals),
then simulated kicks in-process (lockstep, ideal robot: servo lag and leg self-collision on, as every
simulated kick): the demo's four (straight with each foot, +-15 deg, 14/15 of max_kick_speed) and up
to --sample planned goals of the quick grid (seeded). One line a seed, then a Markdown table.

  python3 tools/random_survey.py --seeds 100-119 [--out DIR] [--sample N] [--json FILE]
  python3 tools/random_survey.py --robot URDF YAML [--sample N]     (a robot of its own, the same kicks)
  python3 tools/random_survey.py --seeds 500-511 --plan-only          (the YAML and the quick grid, no kicks)
      (the workspace sourced; DIR holds each seed's URDF, meshes and YAML)

A kick counts as up (the robot did not fall), within 15 deg (up, ball hit, its direction within 15 deg of
the request) and speed (within 15 deg and the ball's speed within 20 % of the request); legs: kicks in
which the legs touched.
"""
import argparse
import importlib.machinery
import importlib.util
import json
import math
import os
import random
import sys

import yaml

from dynamic_kick.controller import KickController, Sensors
from dynamic_kick.engine import KickGoal, KickParams
from dynamic_kick.evaluation import run_tasks, task
from dynamic_kick.goal_places import GoalPlaces
from dynamic_kick.kinematics import Kinematics
from dynamic_kick.reach_region import QUICK, region_goals
from dynamic_kick.robot_config import PACKAGE_ROOT, load_robot_config
from dynamic_kick.robot_yaml import RobotYamlError, make_robot_yaml_file
from dynamic_kick.urdf_text import read_urdf

sys.path.insert(0, os.path.join(PACKAGE_ROOT, "urdf"))
import gen_random_humanoid  # noqa: E402

DEMO = [(1.25, -1.125, 0, 14 / 15), (1.25, 1.125, 0, 14 / 15), (1.25, -1.125, 15, 14 / 15),
        (1.25, 1.125, -15, 14 / 15)]     # kick_demo's first four (goal_places' units)


def load_script(name):
    path = os.path.join(PACKAGE_ROOT, "scripts", name)
    spec = importlib.util.spec_from_loader(name, importlib.machinery.SourceFileLoader(name, path))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def survey(seed, out, sample, workers, plan_only=False):
    d = gen_random_humanoid.Draw(seed)
    row = dict(seed=seed, robot="%.2f m, %.1f kg, hips %.2f L, roll in %.2f rad, %s%s" % (
        d.height, d.mass, 2 * d.hip_y / d.leg, d.limits["roll_in"], d.names,
        ", pitch before roll" if d.hip_pitch_first else ""), notes=[])
    urdf, _ = gen_random_humanoid.build(seed, os.path.join(out, "meshes_%d" % seed))
    path = os.path.join(out, "random_%d.urdf" % seed)
    with open(path, "w") as fh:
        fh.write(urdf.xml("gen_random_humanoid.py, seed %d" % seed, d.describe()))
    try:
        text = make_robot_yaml_file(path)
    except (RobotYamlError, OSError) as e:
        row.update(yaml="error: %s" % e)
        return row
    yaml_path = os.path.join(out, "random_%d.yaml" % seed)
    with open(yaml_path, "w") as fh:
        fh.write(text)
    return kicks(row, path, yaml_path, text, sample, workers, seed, plan_only)


def kicks(row, path, yaml_path, text, sample, workers, seed, plan_only=False):
    """The quick grid planned and the kicks simulated on the robot of URDF `path` and its YAML (plan_only:
    the grid only)."""
    row["yaml"] = "ok"
    row["notes"] = [line[8:] for line in text.splitlines() if line.startswith("# NOTE:")]
    robot = load_robot_config(yaml.safe_load(text))
    kinematics = Kinematics(robot, read_urdf(path))
    params = KickParams.from_dict(robot.kick_defaults)
    places = GoalPlaces.of(robot, params)
    reach = load_script("reach_benchmark")
    goals = region_goals(QUICK, places)
    results = reach.plan_all(KickController(robot, kinematics, params), Sensors(t=0.0, joints=dict(
        robot.standing_joints)), goals)
    counted = [(g, r) for g, r in zip(goals, results) if r[0] != "rejected"]
    planned = [g for g, r in counted if r[0] == "planned"]
    row.update(planned=len(planned), goals=len(counted), max_kick_speed=places.max_kick_speed)
    demo = [] if plan_only else [KickGoal(*places.goal(*k)) for k in DEMO]
    kicks = [] if plan_only else demo + random.Random(seed).sample(planned, min(sample, len(planned)))
    tasks = [task("dynamic", (g.ball_x, g.ball_y, g.kick_yaw, g.kick_speed), seed=seed + i)
             for i, g in enumerate(kicks)]
    out_kicks = run_tasks(tasks, workers=workers, progress=False, worker_args=(yaml_path, path))
    rows = []
    for g, r in zip(kicks, out_kicks):
        kicked = r["status"] == "kicked"
        ratio = r["ball_speed"] / g.kick_speed if kicked and r["ball_hit"] else float("nan")
        rows.append(dict(goal=[g.ball_x, g.ball_y, math.degrees(g.kick_yaw), g.kick_speed], status=r["status"],
                         reason=(r.get("reason") or "")[:160], up=kicked and not r["fell"],
                         in15=kicked and bool(r["success"]), speed_ratio=ratio,
                         speed_ok=kicked and bool(r["success"]) and abs(ratio - 1) <= 0.2,
                         legs=kicked and r["leg_contacts"] > 0, direction_error=r["direction_error"]))
    row["kicks"] = rows
    return row


def summary(row):
    if row["yaml"] != "ok":
        return dict(planned="-", demo="-", sample="-", speeds="-")
    ks = row["kicks"]

    def part(rs):
        kicked = [k for k in rs if k["status"] == "kicked"]
        return "%d/%d kicked: %d up, %d in 15°, %d speed, %d legs" % (
            len(kicked), len(rs), sum(k["up"] for k in kicked), sum(k["in15"] for k in kicked),
            sum(k["speed_ok"] for k in kicked), sum(k["legs"] for k in kicked))
    ratios = [k["speed_ratio"] for k in ks if k["status"] == "kicked" and k["speed_ratio"] == k["speed_ratio"]]
    return dict(planned="%d/%d" % (row["planned"], row["goals"]), demo=part(ks[:len(DEMO)]),
                sample=part(ks[len(DEMO):]),
                speeds="%.2f–%.2f" % (min(ratios), max(ratios)) if ratios else "-")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", default="100-119", help="A-B or a comma list")
    ap.add_argument("--out", default=os.path.join(PACKAGE_ROOT, "build", "random_survey"))
    ap.add_argument("--sample", type=int, default=4, help="planned quick-grid goals kicked a seed")
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--json", help="every seed's rows here")
    ap.add_argument("--plan-only", action="store_true", help="the YAML and the quick grid planned, no kicks")
    ap.add_argument("--robot", nargs=2, metavar=("URDF", "YAML"), help="a robot of its own instead of the seeds "
                    "(its YAML as it is; the sample's seed 1)")
    a = ap.parse_args()
    if a.robot:
        with open(a.robot[1]) as fh:
            text = fh.read()
        row = kicks(dict(seed=1, robot=os.path.basename(a.robot[0]), notes=[]), a.robot[0], a.robot[1], text,
                    a.sample, a.workers, 1, a.plan_only)
        s = summary(row)
        print("%s: planned %s; demo %s; sample %s; v got/asked %s" % (row["robot"], s["planned"], s["demo"],
                                                                    s["sample"], s["speeds"]))
        for k in row["kicks"]:
            print("    ball (%.3f, %+.3f) %+.0f deg %.2f m/s: %s, up %s, v ratio %.2f, dir err %.1f, legs %s" % (
                *k["goal"], k["status"], k["up"], k["speed_ratio"], k["direction_error"], k["legs"]))
        return 0
    seeds = (list(range(int(a.seeds.split("-")[0]), int(a.seeds.split("-")[1]) + 1)) if "-" in a.seeds
             else [int(s) for s in a.seeds.split(",")])
    os.makedirs(a.out, exist_ok=True)
    rows = []
    for seed in seeds:
        row = survey(seed, a.out, a.sample, a.workers, a.plan_only)
        rows.append(row)
        s = summary(row)
        print("seed %d (%s): yaml %s; planned %s; demo %s; sample %s; v got/asked %s%s" % (
            seed, row["robot"], row["yaml"][:200], s["planned"], s["demo"], s["sample"], s["speeds"],
            "".join("\n    NOTE: " + n[:200] for n in row["notes"])), flush=True)
        for k in row.get("kicks", []):
            if k["status"] != "kicked" or not k["speed_ok"] or k["legs"]:
                print("    ball (%.3f, %+.3f) %+.0f deg %.2f m/s: %s%s%s, v ratio %.2f, dir err %.1f%s" % (
                    *k["goal"], k["status"], "" if k["up"] or k["status"] != "kicked" else ", fell",
                    ", legs met" if k["legs"] else "", k["speed_ratio"], k["direction_error"],
                    (": " + k["reason"][:120]) if k["reason"] and k["status"] != "kicked" else ""), flush=True)
        if a.json:
            with open(a.json, "w") as fh:
                json.dump(rows, fh, indent=1, default=float)
    print("\n| seed | robot | YAML | quick grid planned | demo's 4 kicks | %d planned goals kicked | v got/asked |"
          % a.sample)
    print("|---|---|---|---|---|---|---|")
    for row in rows:
        s = summary(row)
        yml = "ok" + ("; NOTE: " + "; ".join(n[:80] for n in row["notes"]) if row["notes"] else "") \
            if row["yaml"] == "ok" else row["yaml"][:120]
        print("| %d | %s | %s | %s | %s | %s | %s |" % (row["seed"], row["robot"], yml, s["planned"], s["demo"],
                                                        s["sample"], s["speeds"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
