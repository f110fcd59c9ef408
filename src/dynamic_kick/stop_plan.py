"""The safe end of a running kick: the flying foot down, the trunk back between the feet.

Two ways, one plan shape (lower_foot, then trunk_back; the touchdown logic and the stabilizer run on
it as on any plan):
- a cancel, a replaced goal, a sensor gone quiet: the foot goes back above its place in the stance at
  the foot's speed, down, and the trunk returns between the feet (the robot ends in its stance);
- `hurry` (the balance is lost: capture.py): the foot goes straight down from where it is, flat, at
  once -- no detour to the stance and no slow last centimetres (KickPlan.hurried: touchdown.py does not
  slow it) --, kept a sole's width plus min_leg_distance out from the support foot; the trunk holds
  until it is down, then goes back between the feet where they stand.
"""
import numpy as np

from .keyframes import rest_time
from .kick_plan import KickPlan, dedupe
from .spline import PoseSpline


def stop_plan(engine, plan: KickPlan, t: float, hurry: bool = False) -> KickPlan:
    """A plan that brings a running kick to a safe end from time t (see above)."""
    p = engine.params
    phase = plan.phase_at(t)
    side_sign = 1.0 if plan.kicking_foot == "left" else -1.0
    final_foot = np.array([0.0, side_sign * p.foot_distance, 0.0, 0.0, 0.0, 0.0])
    trunk_now = plan.trunk.sample(t)
    foot_now = plan.foot.sample(t)
    trunk = [(t, trunk_now, plan.trunk.sample(t, 1), plan.trunk.sample(t, 2))]
    foot = [(t, foot_now, plan.foot.sample(t, 1), plan.foot.sample(t, 2))]
    phases = []
    tt = t
    # the CoM bias holds while the foot comes down, then returns to the standing one
    bias = [(t, plan.com_bias_at(t))]
    landing = final_foot
    if phase in ("wait", "trunk_to_support") or foot_now[2] < 1e-3 and phase in ("trunk_back", "done"):
        pass  # the flying foot is still (or again) on the ground: only the trunk moves back
    elif hurry:
        out = engine.robot.sole_width + p.min_leg_distance
        landing = np.array([foot_now[0], side_sign * max(side_sign * foot_now[1], out), 0.0, 0.0, 0.0,
                            foot_now[5]])
        dist = np.linalg.norm(landing[:3] - foot_now[:3]) + 0.1 * (abs(foot_now[3]) + abs(foot_now[4]))
        tt += rest_time(dist, p.foot_speed, p.min_phase_time)
        phases.append(("lower_foot", t, tt))
        foot.append((tt, landing))
        trunk.append((tt, np.array(trunk_now)))
        bias.append((tt, bias[0][1]))
    else:
        raised = final_foot + [0, 0, max(p.foot_rise, foot_now[2]), 0, 0, 0]
        dist = np.linalg.norm(raised[:3] - foot_now[:3]) + 0.1 * abs(foot_now[5])
        tt += rest_time(dist, p.foot_speed, p.min_phase_time)
        phases.append(("move_back", t, tt))
        foot.append((tt, raised))
        t1 = tt
        tt += rest_time(raised[2], p.foot_speed, p.min_phase_time)
        phases.append(("lower_foot", t1, tt))
        foot.append((tt, final_foot))
        trunk.append((tt, np.array(trunk_now)))
        bias.append((tt, bias[0][1]))
    # back to the pose the plan ends in: standing, at the standing height (not the kick's); between the
    # feet where they are (a hurried foot lands where it was, not in the stance)
    final_trunk = np.array(plan.trunk.sample(plan.end_time), float)
    final_trunk[:2] += 0.5 * (landing[:2] - final_foot[:2])
    t1 = tt
    tt += rest_time(np.linalg.norm(final_trunk[:2] - trunk_now[:2]), p.trunk_speed, p.min_phase_time)
    phases.append(("trunk_back", t1, tt))
    trunk.append((tt, final_trunk))
    bias.append((tt, plan.com_bias_frames[-1][1] if plan.com_bias_frames else np.zeros(2)))
    if len(foot) == 1:
        foot.append((tt, foot_now))
    return KickPlan(goal=plan.goal, support=plan.support, kicking_foot=plan.kicking_foot,
                    trunk=PoseSpline(dedupe(trunk)), foot=PoseSpline(dedupe(foot)), phases=phases,
                    t_contact=plan.t_contact, ball=plan.ball, direction=plan.direction,
                    kick_ready_point=plan.kick_ready_point, foot_velocity=plan.foot_velocity,
                    footprint=plan.footprint, com_bias_frames=dedupe(bias), ball_motion=plan.ball_motion,
                    hurried=hurry)
