#!/usr/bin/env python3
"""What stops the goals between the planner and the reach bound (tools/reach_bound.py): for each goal a
reach_benchmark --json file refused whose contact pose some foot, face, contact point, tilt, trunk height
and pelvis turn passes in the robot model, every such contact is followed along the kick as the search
does it — the kick's four poses (kick-ready, the constant-speed stretch's ends, the follow-through's
end) with the trunk the plan holds through the kick, the servos on the kick phase, the path to the
kick-ready point and back, the whole plan — over the default search's windups and run-up turns, and the
goal is counted under the furthest stage any of them reached, with the check that stopped it there.

  python3 tools/reach_gap.py REACH.json [--urdf U --robot-yaml Y] [--min-leg-distance D] [--json OUT]
"""
import argparse
import collections
import json
import math
import re
import sys
from dataclasses import replace

from dynamic_kick.candidates import paths
from dynamic_kick.controller import KickController, Sensors
from dynamic_kick.engine import KickGoal
from dynamic_kick.geometry import inverse, pose_matrix
from dynamic_kick.kick_plan import KickSample
from dynamic_kick.kinematics import Kinematics
from dynamic_kick.robot_config import DEFAULT_URDF, DEFAULT_YAML, load_robot_yaml
from dynamic_kick.urdf_text import read_urdf
from reach_bound import contact_verdicts, windup_grid   # tools/, beside this script

POSES = ("ready", "contact_in", "contact_out", "end")


def sample(fs, pose, trunk, phase="kick"):
    return KickSample(t=0.0, phase=phase, support=fs.support, trunk=trunk, flying_foot=pose_matrix(pose), done=False)


def short(reason):
    r = re.sub(r"\(t=[^)]*\)", "", reason)
    r = re.sub(r"sample \d+", "sample #", r)
    r = re.sub(r"-?\d+(\.\d+)?", "#", r)
    return re.sub(r"\s+", " ", r).strip()[:110]


def contacts(engine, goal, kicking, start):
    """[(variant, FootSearch, candidate)] whose contact pose passes the robot model (reach_bound's test)."""
    return [(variant, fs, c) for variant, fs, c, verdict in contact_verdicts(engine, goal, kicking, start, "default")
            if verdict.ok]


def follow(fs, c):
    """(stage, what) for one contact: the furthest stage any windup and run-up turn reaches."""
    best = (0, "no windup")
    singles = {}        # a pose that alone fails at some windup and turn: the first such verdict's kind
    p = fs.params
    for k, g, poses in windup_grid(fs, c, 5):
        trunk = pose_matrix(fs.balance(poses["ready"])[0])
        failed = []
        for name in POSES:
            v = fs.check.poses([sample(fs, poses[name], trunk, "windup" if name == "ready" else "kick")])
            if not v.ok:
                failed.append((name, v))
        if failed:
            names = "+".join(n for n, _ in failed)
            # the contact's own trunk passes (the bound); the held trunk (balanced for the kick-ready pose)
            stage = (1, "pose %s: %s" % (names, v.kind if len(failed) > 1 else failed[0][1].kind))
            if len(failed) == 1:
                singles.setdefault(names, failed[0][1].kind)
                stage = (1 + 0.1 * (4 - len(failed)), "")
            best = max(best, stage)
            continue
        v = fs.kick_poses(k, g)
        if not v.ok:
            best = max(best, (2, "stretch/servos: %s: %s" % (v.kind, short(v.reason))))
            continue
        reached = False
        for pc in paths(k, p, 3):
            v, pc = fs.path(pc, g)
            if not v.ok:
                best = max(best, (3, "path: %s %s: %s" % (v.kind, v.phase, short(v.reason))))
                continue
            fs.full_checks = 0
            plan, v = fs.whole(pc)
            if plan is not None:
                return (5, "PLANS: %s" % describe(pc))
            best = max(best, (4, "whole: %s %s: %s" % (v.kind, v.phase, short(v.reason))))
            reached = True
            break
        if reached:
            continue
    if abs(best[0] - 1.3) < 1e-9:
        # the kicks whose only failing pose is one of the four: which poses (at different windups and
        # turns a different one may fail alone), not the one whose name sorts last
        best = (best[0], "pose %s alone: %s" % ("/".join(sorted(singles)), "/".join(sorted(set(singles.values())))))
    return best


def describe(c):
    return "%s %s windup %.3f along %.3f tilt %.2f turn %.2f via %s rise %.3f" % (
        c.kicking, c.face, c.windup, c.along, c.tilt, c.approach, c.via, c.rise)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("reach_json")
    ap.add_argument("--urdf", default=DEFAULT_URDF)
    ap.add_argument("--robot-yaml", default=DEFAULT_YAML)
    ap.add_argument("--min-leg-distance", type=float, default=None, help="default: the YAML's")
    ap.add_argument("--json", help="every gap goal's stage here")
    ap.add_argument("--limit", type=int, default=None, help="only the first N gap goals (a sample)")
    ap.add_argument("--every", type=int, default=1, help="only every N-th refused goal (a sample over the region)")
    a = ap.parse_args()
    robot = load_robot_yaml(a.robot_yaml)
    controller = KickController(robot, Kinematics(robot, read_urdf(a.urdf)))
    engine = controller.engine
    if a.min_leg_distance is not None:
        engine.params = replace(engine.params, min_leg_distance=a.min_leg_distance)
    sensors = Sensors(t=0.0, joints=dict(robot.standing_joints))
    left, right = controller.kinematics.soles_in_base(sensors.joints)
    bias = controller.kinematics.com_in_support("left", sensors.joints)[:2] - inverse(left)[:2, 3]
    rows = [r for r in json.load(open(a.reach_json)) if r["status"] == "unreachable"][::max(a.every, 1)]
    counts, out, impossible = collections.Counter(), [], 0
    for r in rows:
        goal = KickGoal(**{k: v for k, v in r["goal"].items() if k in KickGoal.__dataclass_fields__})
        starts = engine.starts(goal, left, right, com_bias=bias)
        found = {foot: contacts(engine, goal, foot, start) for foot, start in starts.items()}
        if not any(found.values()):
            impossible += 1
            continue
        best = (0, "")
        per_foot = {}
        for foot, cs in found.items():
            fb = (0, "no contact")
            for variant, fs, c in cs:
                stage = follow(fs, c)
                if stage[0] >= 5:
                    stage = (stage[0], stage[1] + " %s" % (variant or "first pass"))
                fb = max(fb, stage)
                if fb[0] >= 5:
                    break
            per_foot[foot] = fb
            best = max(best, fb)
            if best[0] >= 5:
                break
        d = dict(goal=r["goal"], stage=best[0], what=best[1], feet={f: list(v) for f, v in per_foot.items()},
                 contacts={f: len(cs) for f, cs in found.items()})
        out.append(d)
        counts[best[1].split(":")[0] + ": " + ":".join(best[1].split(":")[1:2])] += 1
        print("(%.3f, %+.3f) %+4.0f deg %.1f m/s  contacts %s  -> %s" % (
            goal.ball_x, goal.ball_y, math.degrees(goal.kick_yaw), goal.kick_speed,
            {f: len(cs) for f, cs in found.items()}, best[1]))
        sys.stdout.flush()
        if a.limit and len(out) >= a.limit:
            break
    print("refused %d, impossible at the contact %d, gap %d" % (len(rows), impossible, len(out)))
    for k, n in counts.most_common():
        print("%4d  %s" % (n, k))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(out, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
