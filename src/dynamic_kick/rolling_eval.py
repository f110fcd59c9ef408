"""The rolling-ball benchmark (kick_benchmark --rolling): the rolling set (rolling_set.py) kicked in
simulation by the dynamic kick and the animation baseline, and which of its balls pass through the
region the kick reaches for a lying ball (the targets count those).

A ball's path passes that region when a lying ball at one of its predicted places, from the earliest
time a kick from standing can meet it on, can be planned with the asked direction and speed (the
lying-ball planner, both feet: the engine itself, without interception)."""
import math
import statistics

import numpy as np

from .ball_motion import speed_for_distance
from .engine import GoalRejected, GoalUnreachable, KickEngine, KickGoal
from .evaluation import task
from .intercept import START_LEAD, shortest_contact_time, touches_feet

KINDS = ("toward", "across", "diagonal", "away")
TARGETS = ("targets (dynamic kick): success >= 90% of the balls whose paths pass the lying-ball reach, median "
           "direction error <= 5 deg, no falls")


def rolling_tasks(cases, kicks, seed0=0, **kw):
    tasks = []
    for kick in kicks:
        for i, c in enumerate(cases):
            tasks.append(task(kick, (c.start[0], c.start[1], c.kick_yaw, c.kick_speed), ball_velocity=tuple(c.velocity),
                              kick_distance=c.kick_distance, seed=seed0 + i, case=c.as_dict(), **kw))
    return tasks


def in_lying_reach(case, robot, kinematics, params, horizon=3.0, step=0.1):
    """Whether the ball's predicted path passes where a lying ball can be kicked as asked."""
    engine = KickEngine(robot, params, com_model=kinematics.com_for_poses, servos=kinematics)
    joints = dict(robot.standing_joints)
    left, right = kinematics.soles_in_base(joints)
    bias = kinematics.com_in_support("left", joints)[:2] - np.linalg.inv(left)[:2, 3]
    motion = case.motion(params.ball_deceleration)
    speed = case.kick_speed or speed_for_distance(case.kick_distance, params.ball_deceleration, params.ball_roll_gain,
                                                  params.ball_roll_offset)
    first = shortest_contact_time(params, 0) + START_LEAD
    end = min(motion.stop_time, horizon) if motion.rolling else first
    for t in np.arange(first, max(end, first) + 1e-9, step):
        xy = motion.position_at(t)
        if touches_feet(robot, params, xy):
            return False
        try:
            engine.plan(KickGoal(float(xy[0]), float(xy[1]), case.kick_yaw, speed), left, right, com_bias=bias)
            return True
        except (GoalRejected, GoalUnreachable):
            continue
    return False


def summarize_rolling(results):
    kicked = [r for r in results if r["status"] == "kicked"]
    errors = [r["direction_error"] for r in kicked if r["ball_hit"]]
    success = [r for r in results if r["success"]]
    reach = [r for r in results if r["in_reach"]]
    distance = [(r["task"]["kick_distance"], r["ball_distance"]) for r in kicked
                if r["ball_hit"] and r["task"].get("kick_distance")]
    return dict(goals=len(results), in_reach=len(reach), kicked=len(kicked),
                unreachable=sum(r["status"] == "unreachable" for r in results), success=len(success),
                success_in_reach=sum(r["success"] for r in reach),
                rate_in_reach=(sum(r["success"] for r in reach) / len(reach)) if reach else float("nan"),
                fell=sum(r["fell"] for r in results), legs=sum(bool(r.get("leg_contacts")) for r in results),
                median_direction_error=statistics.median(errors) if errors else float("nan"),
                distance_ratio=statistics.median(d / a for a, d in distance) if distance else float("nan"),
                distances=len(distance))


def rolling_table(results, kicks):
    head = ("kick", "balls", "goals", "in reach", "kicked", "unreach.", "success", "of in reach", "fell",
            "legs met", "dir err", "rolled/asked")
    lines = ["%-10s %-9s %5s %8s %6s %8s %7s %11s %4s %8s %7s %12s" % head]
    for kick in kicks:
        for kind in KINDS + ("all",):
            rs = [r for r in results if r["task"]["kick"] == kick and (kind == "all" or r["task"]["case"]["kind"] == kind)]
            if not rs:
                continue
            s = summarize_rolling(rs)
            lines.append("%-10s %-9s %5d %8d %6d %8d %7d %10.0f%% %4d %8d %6.1f° %12s" % (
                kick, kind, s["goals"], s["in_reach"], s["kicked"], s["unreachable"], s["success"],
                100 * _num(s["rate_in_reach"]), s["fell"], s["legs"], _num(s["median_direction_error"]),
                "%.2f (%d)" % (s["distance_ratio"], s["distances"]) if s["distances"] else "-"))
    return "\n".join(lines)


ROLL_FIT_SPEEDS = (0.5, 0.8, 1.1, 1.4)   # of max_kick_speed 1.5 on the kid humanoid: fractions below


def roll_fit_tasks(places, max_kick_speed):
    """Lying balls in front of either foot kicked straight at speeds across the robot's range and
    watched until they stop: how fast a kicked ball rolls on (ball_roll_gain, ball_roll_offset)."""
    out = []
    for i, f in enumerate(v / 1.5 for v in ROLL_FIT_SPEEDS):
        for aside in (1.0, -1.0):
            out.append(task("dynamic", (places.x(1.25), places.y(aside), 0.0, f * max_kick_speed), roll_to_stop=True,
                            seed=100 + 2 * i + (aside < 0)))
    return out


def roll_fit(results, deceleration):
    """(gain, offset, table lines): the least-squares line of the speed the ball rolls on (from how far it
    rolled, sqrt(2 a d)) over the kick speed asked."""
    rows = [(r["goal"]["kick_speed"], r["ball_speed"], r["ball_distance"]) for r in results
            if r["status"] == "kicked" and r["ball_hit"]]
    x = np.array([a for a, _, _ in rows])
    y = np.sqrt(2 * deceleration * np.array([d for _, _, d in rows]))
    gain, offset = np.polyfit(x, y, 1) if len(rows) >= 2 else (float("nan"), float("nan"))
    lines = ["v asked  v peak  rolled  v rolling on  fit"]
    for (a, peak, d), yy in zip(rows, y):
        lines.append("%7.2f %7.2f %6.2fm %13.3f %5.3f" % (a, peak, d, yy, min(a, gain * a + offset)))
    return float(gain), float(offset), lines


def _num(x):
    return 0.0 if x != x else x


def speeds_of(cases):
    return sorted({round(math.hypot(*c.velocity), 2) for c in cases})
