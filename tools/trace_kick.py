#!/usr/bin/env python3
"""Trace one simulated kick (in-process, as kick_demo runs it): the flying foot's cells loaded while the
foot is up before the ball moves (the foot stubbing the ground), and at the first touch of the ball the
soles' yaw in the world against the plan (the support foot turning on the ground) and the flying sole's speed
just before and at the touch (the impact), the ball's top speed against it. The README's traced
figures come from it.

  python3 tools/trace_kick.py X Y DEG SPEED [--seed S] [--set KEY=VALUE ...] [--urdf U --robot-yaml Y]
      [--realism L [--faults-off K,..] [--faults-only K,..]] [--stabilizer MODE] [--timeline S]
  (ball at X, Y m in base_footprint, kicked DEG degrees at SPEED m/s; --set: kick parameters, e.g.
  ground_clearance=0 to plan as before it existed; --timeline S: every S seconds the phase, the torso's
  roll and pitch in the world, the CoM, the feet's loads, the support foot's CoP and the stabilizer's
  target in the support sole's frame, the sole's estimated tilt, the support foot's flattening
  turn (sole_flattening.py) and the balance watch's capture point past the sole's
  edge; the workspace sourced)
"""
import argparse
import math
import sys

import numpy as np

from dynamic_kick.engine import GoalRejected, GoalUnreachable, KickGoal
from dynamic_kick.evaluation import Worker, task
from dynamic_kick.feasibility import RISKY_PHASES, plate_bottom
from dynamic_kick.realism import LEVELS, FaultSelection
from dynamic_kick.robot_config import DEFAULT_URDF, DEFAULT_YAML
from dynamic_kick.sim_kick import UPRIGHT_LIMIT, DynamicKick, sensors_of, stand


def yaw_deg(q):
    x, y, z, w = q
    return math.degrees(math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)))


def timeline(sim, controller, t0):
    """One line of --timeline: the last command's phase, CoM, CoP and target (support sole frame, mm),
    the torso's roll and pitch in the world, the sole's estimated tilt (deg), the watch's excess (mm)."""
    c, stab = controller.last_command, controller.stabilizer
    _, (x, y, z, w) = sim.robot_state()[0]
    roll = math.degrees(math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y)))
    pitch = math.degrees(math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x)))))
    cop = "%6.1f %6.1f" % tuple(1000 * c.cop) if c.cop is not None else "     -      -"
    watch = stab.watch
    excess = "%+6.1f %s" % (1000 * watch.excess, watch.side) if watch is not None and watch.capture else ""
    loads = [sum(f) for f in sim.foot_pressure()]
    print("%6.3f %-16s roll %+5.1f pitch %+5.1f  load L %3.0f R %3.0f N  com %6.1f %6.1f  cop %s  target %6.1f %6.1f  "
          "sole %+4.1f %+4.1f  turn %+4.1f %+4.1f  %s"
          % (sim.time - t0, c.phase, roll, pitch, loads[0], loads[1], 1000 * c.com[0], 1000 * c.com[1], cop,
             1000 * c.stabilizer_target[0], 1000 * c.stabilizer_target[1],
             math.degrees(stab.sole_tilt[0]), math.degrees(stab.sole_tilt[1]),
             *(math.degrees(v) for v in (controller.flattening.turn if controller.flattening else (0.0, 0.0))), excess))


def arguments(description, realism="ideal"):
    """The parser of a traced kick's arguments (X Y DEG SPEED, the robot, the faults, the stabilizer;
    tools/leg_gap.py's too)."""
    ap = argparse.ArgumentParser(description=description)
    for name in ("x", "y", "deg", "speed"):
        ap.add_argument(name, type=float)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--urdf", default=DEFAULT_URDF)
    ap.add_argument("--robot-yaml", default=DEFAULT_YAML)
    ap.add_argument("--set", nargs="*", default=[], metavar="KEY=VALUE", help="kick parameters")
    ap.add_argument("--realism", default=realism, choices=sorted(LEVELS))
    ap.add_argument("--faults-off", default="", metavar="K,..", help="kinds of fault off (realism.GROUPS)")
    ap.add_argument("--faults-only", default="", metavar="K,..", help="only these kinds of fault on")
    ap.add_argument("--stabilizer", default=None, help="the stabilizer mode (default: the YAML's)")
    return ap


def started(a):
    """The kick of the arguments started after 0.5 s standing: (worker, sim, controller, DynamicKick,
    kicking foot, planned duration), or None when the goal is refused (said)."""
    params = {k: float(v) for k, v in (s.split("=", 1) for s in a.set)}
    w = Worker(robot_yaml=a.robot_yaml, urdf=a.urdf)
    goal = KickGoal(a.x, a.y, math.radians(a.deg), a.speed)
    realism = a.realism
    if a.faults_off or a.faults_only:
        realism = FaultSelection(a.realism, off=tuple(k for k in a.faults_off.split(",") if k),
                                 only=tuple(k for k in a.faults_only.split(",") if k))
    t = task("dynamic", (goal.ball_x, goal.ball_y, goal.kick_yaw, goal.kick_speed), seed=a.seed, params=params,
             stabilizer=a.stabilizer)
    sim, controller = w.sim(t["friction"], t["torso_offset"], realism), w.controller(t)
    kick = DynamicKick(controller)
    sim.reset(ball_position=(goal.ball_x, goal.ball_y), seed=a.seed)
    stand(sim, 0.5)
    try:
        foot, duration = kick.start(goal, sensors_of(sim))
    except (GoalRejected, GoalUnreachable) as e:
        print("not kicked: %s" % e)
        return None
    return w, sim, controller, kick, foot, duration


def main():
    ap = arguments(__doc__.splitlines()[0])
    ap.add_argument("--timeline", type=float, default=0.0, metavar="S", help="a line every S seconds")
    a = ap.parse_args()
    run = started(a)
    if run is None:
        return 0
    w, sim, controller, kick, foot, duration = run
    goal = controller.plan.goal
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
    touched, stub, fell, peak, legs_met = None, (0.0, 0.0, ""), False, 0.0, 0
    sole_at, sole_speed, before = np.array(sim.link_pose(flying)[0]), 0.0, None   # the flying sole's speed
    leg_pairs = {}     # (phase, left link, right link) -> [ticks, first time]
    next_line = t0
    while sim.time < t0 + duration + 0.5:
        if a.timeline and sim.time >= next_line - 1e-9 and controller.last_command is not None:
            next_line += a.timeline
            timeline(sim, controller, t0)
        goals = kick.joint_goals(sensors_of(sim))
        if goals is not None:
            sim.set_joint_goals(goals)
        sim.step()
        phase = plan.phase_at(plan.start_time + sim.time - t0)
        here = np.array(sim.link_pose(flying)[0])
        last_speed, sole_speed, sole_at = sole_speed, float(np.linalg.norm((here - sole_at)[:2])) / sim.time_step, here
        pairs = sim.leg_contacts()
        legs_met += bool(pairs)
        for pair in pairs:
            leg_pairs.setdefault((phase,) + tuple(pair), [0, sim.time - t0])[0] += 1
        speed = math.hypot(*sim.ball_state()[1][:2])
        peak = max(peak, speed)
        if touched is None and phase in ("windup", "kick"):
            load = sum(sim.foot_pressure()[0 if foot == "left" else 1])
            if load > stub[0]:
                stub = (load, sim.time - t0, phase)
        if touched is None and speed > 0.05:
            touched, before = sim.time, last_speed
            print("the flying sole at %.2f m/s the tick before the touch (planned %.2f), %.2f the tick of it (the "
                  "impact), the ball %.2f" % (last_speed, plan.foot_velocity, sole_speed, speed))
            print("first touch of the ball at %.3f s (%s; %+.0f ms after the planned contact): flying sole yaw "
                  "%.1f deg, support sole yaw %.1f deg (%.1f at the start), links %s"
                  % (touched - t0, phase, 1000 * (touched - t0 - (plan.t_contact - plan.start_time)),
                     yaw_deg(sim.link_pose(flying)[1]), yaw_deg(sim.link_pose(support)[1]), support0,
                     sim.ball_contacts()))
        fell = fell or sim.torso_tilt() > UPRIGHT_LIMIT
    print("largest load on the flying foot's cells while up before the ball moved: %.0f N at %.3f s (%s)"
          % stub)
    d = np.array(sim.ball_state()[0]) - ball0
    print("ball: %.1f deg, %.2f m/s at most (%.2f of the asked, %s of the sole's speed before the touch), rolled "
          "%.2f m; robot %s; the legs touched in %d ticks" % (
              math.degrees(math.atan2(d[1], d[0])), peak, peak / goal.kick_speed,
              "%.2f" % (peak / before) if before else "-", math.hypot(*d[:2]), "fell" if fell else "up", legs_met))
    for (phase, a_link, b_link), (ticks, first) in sorted(leg_pairs.items(), key=lambda kv: kv[1][1]):
        print("  legs met: %s - %s in %s, %d ticks from %.3f s" % (a_link, b_link, phase, ticks, first))
    return 0


if __name__ == "__main__":
    sys.exit(main())
