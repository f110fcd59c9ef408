#!/usr/bin/env python3
"""What the servos' checks refuse: for each goal a reach_benchmark --json file refused whose foot's
closest miss (either pass) is the servos' speed or the leg's torque on the kick phase, that kick's joint
speeds against the URDF's limits through the run-up and the constant-speed stretch (which joint, where,
by how much), and how the servos' clamped foot speed through the contact changes with the trunk moved
(lowered, toward the ball) at the same contact: what would let the foot reach the speed.

  python3 tools/servo_gap.py REACH.json [--urdf U --robot-yaml Y] [--every N] [--speed V]
(the workspace sourced)
"""
import argparse
import collections
import json
import math
import sys

import numpy as np

from dynamic_kick.controller import KickController, Sensors
from dynamic_kick.engine import KickGoal
from dynamic_kick.feet_search import plan_feet
from dynamic_kick.geometry import inverse, pose_matrix
from dynamic_kick.keyframes import kick_times
from dynamic_kick.kinematics import Kinematics
from dynamic_kick.robot_config import DEFAULT_URDF, DEFAULT_YAML, load_robot_yaml
from dynamic_kick.servo_checks import kick_window
from dynamic_kick.urdf_text import read_urdf

SERVO_WORDS = ("at its speed limit", "torque", "fall behind", "not forward at all")


def kick_speeds(fs, c, trunk_move=(0.0, 0.0, 0.0), step=0.004):
    """(ts, ratios (N-1, 12) |dq/dt| / limit, stretch start, angles or None, clamped fraction, joint) for
    one kick of a FootSearch with the trunk held moved by trunk_move (x, y, z in the support frame)."""
    g = fs.geometry(c)
    p = fs.params
    poses = g.kick_poses(c.windup, p, c.approach)
    trunk_pose = np.array(fs.balance(poses["ready"])[0], float)
    trunk_pose[:3] += np.asarray(trunk_move, float)
    trunk = pose_matrix(trunk_pose)
    velocity = np.concatenate([g.foot_velocity * g.direction, [0.0, 0.0, 0.0, 0.0]])
    times = kick_times(c.windup, g.foot_velocity, p)
    ts, samples = kick_window(fs.support, trunk, poses, velocity, times, step)
    servos = fs.check.servos
    angles = servos.trajectory_angles(samples)
    if angles is None:
        return ts, None, times[0], None, 0.0, "the IK"
    ratios = np.abs(np.diff(angles, axis=0)) / step / np.asarray(servos.speed_limits, float)[None, :]
    first = int(np.searchsorted(ts, times[0] - 1e-12))
    fraction, joint = fs.check._clamped_fraction(samples[first:], step, angles[first:])
    return ts, ratios, times[0], angles, fraction, joint


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("reach_json")
    ap.add_argument("--urdf", default=DEFAULT_URDF)
    ap.add_argument("--robot-yaml", default=DEFAULT_YAML)
    ap.add_argument("--every", type=int, default=1)
    ap.add_argument("--speed", type=float, default=None, help="only goals of this kick speed")
    ap.add_argument("--max-dir", type=float, default=90.0, help="only |direction| <= this (deg)")
    a = ap.parse_args()
    robot = load_robot_yaml(a.robot_yaml)
    controller = KickController(robot, Kinematics(robot, read_urdf(a.urdf)))
    engine = controller.engine
    sensors = Sensors(t=0.0, joints=dict(robot.standing_joints))
    left, right = controller.kinematics.soles_in_base(sensors.joints)
    bias = controller.kinematics.com_in_support("left", sensors.joints)[:2] - inverse(left)[:2, 3]
    rows = [r for r in json.load(open(a.reach_json)) if r["status"] == "unreachable"
            and any(w in r["reason"] for w in SERVO_WORDS)
            and abs(math.degrees(r["goal"]["kick_yaw"])) <= a.max_dir + 1e-6
            and (a.speed is None or abs(r["goal"]["kick_speed"] - a.speed) < 1e-6)][::max(a.every, 1)]
    counts = collections.Counter()
    for r in rows:
        goal = KickGoal(**{k: v for k, v in r["goal"].items() if k in KickGoal.__dataclass_fields__})
        starts = engine.starts(goal, left, right, com_bias=bias)
        plan, misses = plan_feet(engine, goal, starts)
        head = "(%.2f, %+.2f) %+3.0f deg %.1f m/s" % (goal.ball_x, goal.ball_y, math.degrees(goal.kick_yaw),
                                                      goal.kick_speed)
        if plan is not None:
            print(head, "PLANS now")
            continue
        for m in misses:
            for fs in (m.first, m.later):
                if fs is None or fs.best is None or fs.best[2].kind != "contact_speed":
                    continue
                c, v = fs.best[1], fs.best[2]
                ts, ratios, t_in, angles, fraction, joint = kick_speeds(fs, c)
                if ratios is None:
                    print(head, m.kicking, "IK fails on the window")
                    continue
                names = fs.check.servos.joint_names
                run_up = ratios[ts[1:] <= t_in + 1e-9]
                stretch = ratios[ts[1:] > t_in + 1e-9]
                j = int(np.argmax(stretch.max(axis=0)))
                jr = int(np.argmax(run_up.max(axis=0))) if len(run_up) else j
                # along the stretch: the limiting joint's ratio at its start, middle and end
                mid = len(stretch) // 2
                what = "torque" if v.pace is not None else ("catch-up" if "fall behind" in v.reason else "speed")
                counts[(what, names[j] if what == "speed" else v.reason.split("'")[0].split(" ")[0])] += 1
                levers = []
                for label, move in (("z-1cm", (0, 0, -0.01)), ("z-2cm", (0, 0, -0.02)),
                                    ("ball+1cm", tuple(0.01 * np.r_[fs.geometry(c).direction, 0])),
                                    ("ball+2cm", tuple(0.02 * np.r_[fs.geometry(c).direction, 0]))):
                    f2 = kick_speeds(fs, c, move)[4]
                    levers.append("%s %.2f" % (label, f2))
                print("%s %s [%s] %s: %s %s; stretch %s %.2f/%.2f/%.2f of its limit (start/mid/end), run-up "
                      "peak %s %.2f; clamped %.2f; %s" % (
                          head, m.kicking, fs.variant or "first", what, c.face, "w%.3f t%.2f a%.3f u%.2f" % (
                              c.windup, c.tilt, c.along, c.approach), names[j], stretch[0, j], stretch[mid, j],
                          stretch[-1, j], names[jr], run_up[:, jr].max() if len(run_up) else 0, fraction,
                          ", ".join(levers)))
                sys.stdout.flush()
    for k, n in counts.most_common():
        print("%4d  %s" % (n, k))
    return 0


if __name__ == "__main__":
    sys.exit(main())
