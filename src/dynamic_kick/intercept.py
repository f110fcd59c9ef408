"""Kicking a rolling ball: where and when the flying foot meets it, and how hard and where it aims so
that the ball leaves in the requested direction at the requested speed.

The ball's path is predicted by ball_motion.py (constant deceleration, `ball_deceleration`). A contact
time tc gives the ball's place b(tc) and velocity u(tc) there; the lying-ball planner (search.py) plans a
kick at b(tc) whose foot arrives when its phases say (its natural contact time tn). From standing the
robot waits in double support for tc - tn (a "wait" phase before the trunk moves over the support
foot), so tc may be any time at or after tn; once the foot has lifted (a re-aim in the windup) there is
no wait: the foot meets the ball at its natural contact time, aimed where the ball will be then.

The impact, relative to the ball: the foot adds kick_speed_gain times its speed relative to the ball
along the kick's line, the ball keeps its velocity across that line:
    V = u + gain (v_foot - u.d) d     (u = 0: V = gain v_foot d, the lying ball's kick)
so for the wanted ball velocity V the foot aims along d = (V - u) / |V - u| at v_foot = |V - u| / gain + u.d.
Plain Python, no ROS."""
import math
from typing import Callable, Optional, Tuple

import numpy as np

from .ball import foot_ball_gap
from .ball_motion import BallMotion, speed_for_distance
from .geometry import wrap_angle
from .keyframes import rest_time
from .kick_plan import GoalRejected, GoalUnreachable, KickGoal, KickPlan, dedupe
from .spline import PoseSpline

MIN_FOOT_SPEED = 0.1      # m/s: a slower foot does not kick (a ball arriving faster would bounce off)
START_LEAD = 0.1          # s: a kick from standing waits at least this long (a first control step that
                          # comes later, the transport's latency, shortens the wait, not the contact)
TIME_STEP = 0.1           # s between the contact times tried when one cannot be kicked
MAX_PLANS = 12            # lying-ball plans per rolling goal
MAX_JUMP = 0.4           # s: a plan whose contact comes later than this after the one tried is not followed
TOLERANCE = 0.004         # s: a natural contact this much after the wanted one is on time
ROLLING = 1e-3            # m/s: a slower ball lies


def is_rolling(goal: KickGoal) -> bool:
    return math.hypot(goal.ball_vx, goal.ball_vy) > ROLLING


def wanted_speed(goal: KickGoal, params) -> float:
    """The ball speed the goal asks for: kick_speed, or the one that rolls kick_distance m."""
    if goal.kick_distance > 0:
        return speed_for_distance(goal.kick_distance, params.ball_deceleration, params.ball_roll_gain,
                                  params.ball_roll_offset)
    return goal.kick_speed


def motion_of(goal: KickGoal, params, t_default: float) -> BallMotion:
    """The ball's predicted motion (base_footprint, from the goal's stamp, or t_default without one)."""
    t0 = goal.stamp if goal.stamp is not None else t_default
    return BallMotion(goal.ball_x, goal.ball_y, goal.ball_vx, goal.ball_vy, t0, params.ball_deceleration)


def impact(ball_velocity, kick_yaw: float, kick_speed: float, gain: float) -> Tuple[float, float]:
    """(aim yaw, foot speed) that send a ball moving at ball_velocity off at kick_speed along kick_yaw."""
    u = np.asarray(ball_velocity, float)
    V = kick_speed * np.array([math.cos(kick_yaw), math.sin(kick_yaw)])
    rel = V - u
    n = float(np.linalg.norm(rel))
    if n < 1e-9:
        return kick_yaw, 0.0
    d = rel / n
    return math.atan2(d[1], d[0]), n / gain + float(u @ d)


def lying_goal_at(goal: KickGoal, motion: BallMotion, tc: float, params) -> KickGoal:
    """The lying-ball goal whose kick meets the rolling ball at time tc: the ball's place then, the aim
    and the ball speed (the lying kick's, kick_speed_gain x foot speed) the impact needs. Raises
    GoalUnreachable when no foot speed the servos manage does it."""
    pos, vel = motion.state_at(tc)
    speed = wanted_speed(goal, params)
    aim, foot = impact(vel, goal.kick_yaw, speed, params.kick_speed_gain)
    toward = -float(vel @ np.array([math.cos(aim), math.sin(aim)]))
    if foot < MIN_FOOT_SPEED:
        raise GoalUnreachable("the ball arrives too fast (%.2f m/s toward the foot at contact): even a foot "
                              "at rest would send it off faster than %.2f m/s" % (toward, speed))
    lying_speed = params.kick_speed_gain * foot
    if lying_speed > params.max_kick_speed or foot > params.max_foot_speed:
        raise GoalUnreachable("the ball %s (%.2f m/s at contact): the kick would need a foot speed of %.2f m/s, "
                              "above what max_kick_speed %.2f m/s allows" % (
                                  "runs away too fast" if toward < 0 else "arrives too fast",
                                  float(np.linalg.norm(vel)), foot, params.max_kick_speed / params.kick_speed_gain))
    if abs(wrap_angle(aim)) > math.pi / 2:
        raise GoalUnreachable("the kick would have to aim %.0f deg (backwards) to send the ball %.0f deg"
                              % (math.degrees(aim), math.degrees(goal.kick_yaw)))
    return KickGoal(float(pos[0]), float(pos[1]), wrap_angle(aim), lying_speed)


def kickable(params, xy) -> bool:
    return params.kickable_x[0] <= xy[0] <= params.kickable_x[1] and abs(xy[1]) <= params.kickable_y


def touches_feet(robot, params, xy) -> bool:
    """The ball at xy (base_footprint) reaches a standing foot (the soles foot_distance apart)."""
    for side, y in (("left", 1.0), ("right", -1.0)):
        plate = robot.plate(side)
        dx = max(abs(xy[0] - plate.x) - plate.half_length, 0.0)
        dy = max(abs(xy[1] - y * params.foot_distance / 2 - plate.y) - plate.half_width, 0.0)
        if math.hypot(dx, dy) < params.ball_radius:
            return True
    return False


def kickable_times(motion: BallMotion, params, robot, t_from: float, horizon: float = 6.0, step: float = 0.01):
    """The times from t_from on (every `step`) at which the predicted ball lies in the kickable area,
    until it runs into a standing foot (it bounces off: nothing after that is predicted); a ball that
    stops inside the area stays there."""
    t_end = min(motion.stop_time, t_from + horizon) if motion.rolling else t_from
    out = []
    for t in np.arange(t_from, t_end + step, step):
        xy = motion.position_at(t)
        if touches_feet(robot, params, xy):
            break
        if kickable(params, xy):
            out.append(float(t))
    return out


def with_wait(plan: KickPlan, t0: float, wait: float) -> KickPlan:
    """The plan moved `wait` s later, the robot standing still in double support from t0 until then (a
    "wait" phase; the splines hold their first keyframes)."""
    if wait <= 1e-9:
        return plan
    plan.shift(wait)
    for spline in (plan.trunk, plan.foot):
        frames = [(t0, spline.sample(t0), np.zeros(6), np.zeros(6))]
        first = spline.splines[0].keyframes[0].t
        frames.append((first, spline.sample(first), spline.sample(first, 1), spline.sample(first, 2)))
        frames += [(k.t, spline.sample(k.t), spline.sample(k.t, 1), spline.sample(k.t, 2))
                   for k in spline.splines[0].keyframes[1:]]
        new = PoseSpline(dedupe(frames))
        if spline is plan.trunk:
            plan.trunk = new
        else:
            plan.foot = new
    plan.phases = [("wait", t0, t0 + wait)] + plan.phases
    if plan.com_bias_frames:
        plan.com_bias_frames = [(t0, plan.com_bias_frames[0][1])] + plan.com_bias_frames
    return plan


def moving_ball_clearance(plan: KickPlan, motion: BallMotion, robot, params) -> Optional[str]:
    """Why the lifted foot would touch the rolling ball before the kick (the ball where it will be at
    each sample's time), or None."""
    kick = plan.phase_times("kick")
    t_end = kick[0] if kick else plan.t_contact
    for s in plan.samples(step=0.02):
        if s.t >= t_end:
            break
        if s.flying_foot[2, 3] <= 0.002:
            continue
        xy = motion.position_at(s.t)
        ball = (plan.footprint @ np.array([xy[0], xy[1], 0.0, 1.0]))[:2]
        gap = float(foot_ball_gap(s.flying_foot[None], ball, robot, params, plan.kicking_foot)[0])
        if gap < params.ball_clearance:
            return ("the rolling ball would touch the lifted foot before the kick (phase %s, %.2f s before the "
                    "contact, %.3f m from it)" % (s.phase, plan.t_contact - s.t, max(gap, 0.0)))
    return None


def _at(motion, t0, tc, why):
    xy = motion.position_at(tc)
    return "contact in %.2f s, ball at (%.2f, %.2f) m: %s" % (tc - t0, xy[0], xy[1], why)


def shortest_contact_time(params, first_phase: int) -> float:
    """A lower bound (s) of the time from a kick's start to its contact: from standing the trunk's
    shift over the support foot, the settle time, the raise, the shortest windup and kick; once the
    foot is up, none (the running kick's contact time is the first guess)."""
    if first_phase > 0:
        return 0.0
    p = params
    return (rest_time(p.foot_distance / 2, p.trunk_speed, p.min_phase_time) + p.settle_time
            + rest_time(p.foot_rise, p.foot_speed, p.min_phase_time) + 1.5 * p.min_phase_time)


def intercept(goal: KickGoal, params, robot, t0: float, plan_lying: Callable[[KickGoal], KickPlan],
              can_wait: bool, first_guess: Optional[float] = None) -> KickPlan:
    """The kick that meets the rolling ball (see the module's docstring). plan_lying(lying goal) -> a
    KickPlan from the start state at t0 (raises GoalUnreachable / GoalRejected); can_wait: the robot
    stands still in double support, so the kick may start later (from standing); first_guess: the
    contact time to try first (a running kick's). Raises GoalUnreachable with the reason when the
    ball's path misses the kickable area or no contact time can be kicked."""
    motion = motion_of(goal, params, t0)
    times = kickable_times(motion, params, robot, t0)
    if not times:
        end = motion.position_at(motion.stop_time if motion.rolling else t0)
        raise GoalUnreachable("the ball's predicted path (from (%.2f, %.2f) m at %.2f m/s, stopping at (%.2f, "
                              "%.2f) m) misses the kickable area x %.2f..%.2f m, |y| <= %.2f m (or runs into a foot first)"
                              % (goal.ball_x, goal.ball_y, motion.speed, end[0], end[1], params.kickable_x[0],
                                 params.kickable_x[1], params.kickable_y))

    shortest = shortest_contact_time(params, 0 if can_wait else 1)
    if first_guess is not None:
        shortest = max(shortest, first_guess - t0 - (START_LEAD if can_wait else 0.0))

    def next_inside(t):
        later = [u for u in times if u >= t - 1e-9]
        if later:
            return later[0] if later[0] > t else t
        if times[-1] >= motion.stop_time - 0.011 and motion.stop_time <= t:
            return t            # it lies still in the area from its stop on
        return None

    tc = next_inside(max(times[0], t0 + (START_LEAD if can_wait else 0.0) + shortest))
    reasons, late = [], []
    for _ in range(MAX_PLANS):
        if tc is None:
            break
        try:
            plan = plan_lying(lying_goal_at(goal, motion, tc, params))
        except (GoalUnreachable, GoalRejected) as e:
            reasons.append(_at(motion, t0, tc, e))
            tc = next_inside(tc + TIME_STEP)
            continue
        tn = plan.t_contact
        lead = START_LEAD if can_wait else 0.0
        if (can_wait and tn + lead > tc + TOLERANCE) or (not can_wait and abs(tn - tc) > TOLERANCE):
            # the foot cannot be there then (from standing: with START_LEAD of waiting to spare): aim
            # where the ball is when it can (a plan much slower than the one tried, its servos
            # slowing it, is not followed that far)
            late.append(tn + lead)
            jump = next_inside(tn + lead + (0.5 * TOLERANCE if can_wait else 0.0)) if tn + lead - tc <= MAX_JUMP \
                else None
            # the ball gone by then (or too far): a step on, where it is nearer and its kick may be quicker
            tc = jump if jump is not None else next_inside(tc + TIME_STEP)
            continue
        if can_wait:
            plan = with_wait(plan, t0, max(tc - tn, 0.0))
        clash = moving_ball_clearance(plan, motion, robot, params)
        if clash:
            reasons.append(_at(motion, t0, tc, clash))
            tc = next_inside(tc + TIME_STEP)
            continue
        plan.goal = goal
        plan.ball_motion = motion
        return plan
    if not reasons:
        earliest = max(late) - t0 if late else shortest + (START_LEAD if can_wait else 0.0)
        raise GoalUnreachable("the ball arrives too fast: it leaves the kickable area or runs into a foot %.2f s "
                              "from now, before a foot can meet it (the earliest contact: in %.2f s)"
                              % (times[-1] - t0, earliest))
    raise GoalUnreachable("no contact time along the rolling ball's path can be kicked (%s)" % "; ".join(reasons[-2:]))
