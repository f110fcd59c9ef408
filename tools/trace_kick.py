#!/usr/bin/env python3
"""Trace one simulated kick (in-process, as kick_demo runs it): the flying foot's cells loaded while the
foot is up before the ball moves (the foot stubbing the ground), and at the first touch of the ball the
soles' yaw in the world against the plan (the support foot turning on the ground). The README's traced
figures come from it.

  python3 tools/trace_kick.py X Y DEG SPEED [--seed S] [--set KEY=VALUE ...] [--urdf U --robot-yaml Y]
  (ball at X, Y m in base_footprint, kicked DEG degrees at SPEED m/s; --set: kick parameters, e.g.
  ground_clearance=0 to plan as before it existed; the workspace sourced)
"""
import argparse
import math
import sys

import numpy as np

from dynamic_kick.engine import GoalRejected, GoalUnreachable, KickGoal
from dynamic_kick.evaluation import Worker, task
from dynamic_kick.feasibility import RISKY_PHASES, plate_bottom
from dynamic_kick.robot_config import DEFAULT_URDF, DEFAULT_YAML
from dynamic_kick.sim_kick import UPRIGHT_LIMIT, DynamicKick, sensors_of, stand


def yaw_deg(q):
    x, y, z, w = q
    return math.degrees(math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    for name in ("x", "y", "deg", "speed"):
        ap.add_argument(name, type=float)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--urdf", default=DEFAULT_URDF)
    ap.add_argument("--robot-yaml", default=DEFAULT_YAML)
    ap.add_argument("--set", nargs="*", default=[], metavar="KEY=VALUE", help="kick parameters")
    a = ap.parse_args()
    params = {k: float(v) for k, v in (s.split("=", 1) for s in a.set)}
    w = Worker(robot_yaml=a.robot_yaml, urdf=a.urdf)
    goal = KickGoal(a.x, a.y, math.radians(a.deg), a.speed)
    t = task("dynamic", (goal.ball_x, goal.ball_y, goal.kick_yaw, goal.kick_speed), seed=a.seed, params=params)
    sim, controller = w.sim(t["friction"], t["torso_offset"]), w.controller(t)
    kick = DynamicKick(controller)
    sim.reset(ball_position=(goal.ball_x, goal.ball_y), seed=a.seed)
    stand(sim, 0.5)
    try:
        foot, duration = kick.start(goal, sensors_of(sim))
    except (GoalRejected, GoalUnreachable) as e:
        print("not kicked: %s" % e)
        return 0
    plan = controller.plan
    flying, support = w.robot.legs[foot].sole, w.robot.legs["left" if foot == "right" else "right"].sole
    swinging = np.array([s.flying_foot for s in plan.samples() if s.phase in RISKY_PHASES])
    print("kicking foot %s, plan %.2f s; flying foot's planned yaw at the contact %.1f deg (support sole frame); "
          "its plate's lowest point while it swings %.1f mm above the ground"
          % (foot, duration, math.degrees(plan.foot.sample(plan.t_contact)[5]),
             1000 * plate_bottom(swinging, w.robot, foot).min()))
    sim.step()
    t0, ball0 = sim.time, np.array(sim.ball_state()[0])
    support0 = yaw_deg(sim.link_pose(support)[1])
    touched, stub, fell, peak = None, (0.0, 0.0, ""), False, 0.0
    while sim.time < t0 + duration + 0.5:
        goals = kick.joint_goals(sensors_of(sim))
        if goals is not None:
            sim.set_joint_goals(goals)
        sim.step()
        phase = plan.phase_at(plan.start_time + sim.time - t0)
        speed = math.hypot(*sim.ball_state()[1][:2])
        peak = max(peak, speed)
        if touched is None and phase in ("windup", "kick"):
            load = sum(sim.foot_pressure()[0 if foot == "left" else 1])
            if load > stub[0]:
                stub = (load, sim.time - t0, phase)
        if touched is None and speed > 0.05:
            touched = sim.time
            print("first touch of the ball at %.3f s (%s): flying sole yaw %.1f deg, support sole yaw %.1f deg "
                  "(%.1f at the start), links %s" % (touched - t0, phase, yaw_deg(sim.link_pose(flying)[1]),
                                                     yaw_deg(sim.link_pose(support)[1]), support0,
                                                     sim.ball_contacts()))
        fell = fell or sim.torso_tilt() > UPRIGHT_LIMIT
    print("largest load on the flying foot's cells while up before the ball moved: %.0f N at %.3f s (%s)"
          % stub)
    d = np.array(sim.ball_state()[0]) - ball0
    print("ball: %.1f deg, %.2f m/s at most, rolled %.2f m; robot %s" % (
        math.degrees(math.atan2(d[1], d[0])), peak, math.hypot(*d[:2]), "fell" if fell else "up"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
