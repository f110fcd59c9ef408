"""The YAML's max_kick_speed, checked by the planner: the speed the robot advertises must be one it can
kick straight ahead with either foot. The rule (1.25 x the servos' foot speed at the kick pose) counts
one pose; the kick's run-up, contact and the servo checks along the whole plan may refuse it (the CAD
humanoid's hip pitch: its fast straight kicks UNREACHABLE). The straight kicks in front of each foot
(near, and at kick_demo's 1.25 reach ahead) are planned at the rule's speed and, where one is refused
that plans slowly, the speed is bisected down to the fastest at which they all plan. Plain Python (the
engine and the IK binding)."""
from dataclasses import replace
from typing import Dict, Optional, Tuple

import yaml

SPEED_STEP = 0.02          # m/s: the bisection's resolution
LOWEST_FRACTION = 0.3      # of the rule's speed: the straight kicks are first planned this slow
STRAIGHT_GOALS = ((0.9375, -1.125), (0.9375, 1.125), (1.25, -1.125), (1.25, 1.125))
# (ahead, aside) in goal_places' units: in front of each foot, near (kick_benchmark's nearer row) and at
# kick_demo's distance


def straight_kick_refusals(yaml_text: str, urdf_xml: str, speed: float, goals=STRAIGHT_GOALS,
                           rejected=None) -> Dict[int, str]:
    """{index in goals: the engine's reason} of the straight kicks at `speed` (m/s, also the max_kick_speed
    they plan with) that do not plan, on the robot the YAML text describes; `rejected` (a set): gets the
    indices of the goals refused by the goal check (a ball overlapping a foot), not by the kick."""
    from ..controller import KickController, Sensors
    from ..engine import GoalRejected, GoalUnreachable, KickGoal
    from ..goal_places import GoalPlaces
    from ..kick_params import KickParams
    from ..kinematics import Kinematics
    from ..robot_config import load_robot_config
    robot = load_robot_config(yaml.safe_load(yaml_text))
    # the ordinary passes only: a straight kick in front of a foot must plan with the CoM over the
    # stabilizing point (the late passes' CoM toward the ball, com_shift.py, is for balls beyond it) and
    # the foot square to the kick (the last retries' contact swing, contact_swing.py, is for kicks the
    # servos' speed stops otherwise)
    params = replace(KickParams.from_dict(robot.kick_defaults), max_kick_speed=speed, max_com_shift=0.0,
                     max_swing_turn=0.0)
    places = GoalPlaces.of(robot, params)
    controller = KickController(robot, Kinematics(robot, urdf_xml), params)
    sensors = Sensors(t=0.0, joints=dict(robot.standing_joints))
    out = {}
    for i, (ahead, aside) in enumerate(goals):
        goal = KickGoal(places.x(ahead), places.y(aside), 0.0, speed)
        try:
            controller.plan_kick(goal, sensors)
        except (GoalRejected, GoalUnreachable) as e:
            out[i] = "ball (%.3f, %.3f) m at %.2f m/s: %s" % (goal.ball_x, goal.ball_y, speed, e)
            if rejected is not None and not isinstance(e, GoalUnreachable):
                rejected.add(i)
    return out


def top_straight_speed(yaml_text_at, urdf_xml: str, rule: float) -> Tuple[float, Optional[str]]:
    """(m/s, the first refusal at the rule's speed or None): the fastest speed, up to `rule`, at which every
    straight kick that plans slowly (LOWEST_FRACTION of the rule) plans; a goal refused slowly too is
    refused by where the ball lies, not by the speed, and does not count. `yaml_text_at(speed)`: the YAML's
    text with that max_kick_speed. (rule, the slow refusal) when none plans even slowly: the YAML then says
    so."""
    at_rule = straight_kick_refusals(yaml_text_at(rule), urdf_xml, rule)
    if not at_rule:
        return rule, None
    lo = LOWEST_FRACTION * rule
    rejected = set()
    slow = straight_kick_refusals(yaml_text_at(lo), urdf_xml, lo, rejected=rejected)
    speed_bound = [i for i in at_rule if i not in slow]
    if len(slow) == len(STRAIGHT_GOALS):
        # the NOTE names a kick the planner refused, not a ball the goal check refuses where it lies
        return rule, slow[min((i for i in slow if i not in rejected), default=min(slow))]
    if not speed_bound:
        return rule, None
    goals = [g for i, g in enumerate(STRAIGHT_GOALS) if i not in slow]
    hi = rule
    while hi - lo > SPEED_STEP:
        mid = (lo + hi) / 2
        if straight_kick_refusals(yaml_text_at(mid), urdf_xml, mid, goals):
            hi = mid
        else:
            lo = mid
    return lo, at_rule[speed_bound[0]]
