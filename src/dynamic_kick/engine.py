"""The kick engine: turns a kick goal into quintic-spline poses of the flying (kicking) foot and the
trunk, both relative to the support foot's sole, in the seven phases of the kick.

The engine searches: candidates.py proposes kicks (foot, windup, contact point, path), keyframes.py
turns one into a KickPlan (kick_plan.py), feasibility.py says whether it can be kicked. Plain Python,
no ROS: the action server node, the in-process benchmark and the tests all use it.
"""
import math
from dataclasses import replace
from typing import Callable, Optional, Sequence, Tuple

import numpy as np

from .candidates import MIN_RUN_UP, stretch_params, windup_distances
from .feasibility import Feasibility
from .foot_selection import select_kicking_foot
from .geometry import distance_to_rectangle, footprint_from_soles, inverse, matrix_pose, pose_matrix, wrap_angle
from .ball import ball_reach
from .intercept import intercept, is_rolling, wanted_speed
from .keyframes import KickGeometry, KickKeyframes, balanced_trunk
from .kick_params import KickParams
from .kick_plan import (PHASES, REPLANNABLE_PHASES, GoalRejected, GoalUnreachable, KickGoal, KickPlan,
                        KickSample)
from .reach import LegReach
from .robot_config import RobotConfig, other_side
from .feet_search import plan_feet, replan_foot
from .search import SEARCHES, Start
from .stop_plan import stop_plan
from .trunk_lean import TrunkLean

__all__ = ["KickEngine", "KickParams", "KickGoal", "KickPlan", "KickSample", "GoalRejected",
           "GoalUnreachable", "PHASES", "REPLANNABLE_PHASES", "stop_plan"]


class KickEngine:
    """Plans kicks. `reachability(samples)` -> (ok, reason) checks a planned trajectory with the IK;
    without it only the engine's own checks (kickable area, self-collision) apply.
    `com_model(support, trunk, flying_foot)` -> the CoM (x, y) in the support sole frame for those
    poses (4x4), or None: with it the planned trunk balances the swinging leg at every keyframe, so
    the plan that the reachability check passes is the one the stabilizer then needs to correct least;
    without it the trunk carries a constant CoM bias.
    `servos`: the in-process robot model (see feasibility.py): candidates are screened with it, phases
    slowed down until every joint stays within its speed limit; `reachability` then has the last word
    on the plan that passes.
    `search`: "default" (screened, bounded: milliseconds) or "exhaustive" (every candidate of a denser
    set, for measuring what the default misses; see search.py)."""

    min_run_up = MIN_RUN_UP

    def __init__(self, robot: RobotConfig, params: KickParams = None,
                 reachability: Optional[Callable[[Sequence[KickSample]], Tuple[bool, str]]] = None,
                 com_model: Optional[Callable[[str, np.ndarray, np.ndarray], Optional[np.ndarray]]] = None,
                 servos=None, search: str = "default"):
        self.robot = robot
        self.params = params or KickParams.from_dict(robot.kick_defaults)
        self.reachability = reachability
        self.com_model = com_model
        self.servos = servos
        if search not in SEARCHES:
            raise ValueError("search must be one of %s, not %r" % (", ".join(SEARCHES), search))
        self.search = search
        # the legs' span from the model's forward kinematics (the default search's reach bound)
        self.reach = LegReach.from_kinematics(servos, robot) if servos is not None else None
        # the trunk's lean over the support foot where its leg needs it (trunk_lean.py; max_trunk_lean)
        self.lean = TrunkLean(servos) if servos is not None and com_model is not None else None

    def feasibility(self, params=None) -> Feasibility:
        """The checks with the current parameters (they may change between kicks), or with `params`
        (a search pass's: a shorter constant-speed stretch)."""
        return Feasibility(self.robot, params or self.params, self.servos, self.reachability)

    def stabilizing_target(self, support):
        """The CoM's target (x, y) in the support sole frame: the stabilizing point from the support
        foot plate's centre."""
        p = self.params
        return self.robot.plate(support).centre + np.array([p.stabilizing_point_x, p.stabilizing_point_y])

    def balanced_trunk(self, support, trunk, foot, fallback_bias, target=None):
        """The trunk pose (6-vector) moved horizontally so that the CoM lies over the stabilizing
        target (or `target`, x, y in the support sole frame) with the flying foot at `foot`, and the
        CoM's offset from base_link there."""
        return balanced_trunk(self.com_model, self.stabilizing_target(support) if target is None else target,
                              support, trunk, foot, fallback_bias)

    def ball_reach(self, sole_z):
        """How far from its centre, horizontally, the ball reaches at the height of a foot plate
        whose sole is sole_z above the ground. sole_z may be an array."""
        return ball_reach(sole_z, self.params.ball_radius, self.robot.sole_height)

    # ---------------------------------------------------------------- goal checks
    def validate_goal(self, goal: KickGoal):
        """Raise GoalRejected with a reason a user can act on. A rolling ball's kickable-area check is
        where it will be at the contact (intercept.py), not where it is now."""
        p = self.params
        for name in ("ball_x", "ball_y", "kick_yaw", "kick_speed", "ball_vx", "ball_vy", "kick_distance"):
            if not math.isfinite(getattr(goal, name)):
                raise GoalRejected("%s is %s; every number of the goal must be finite"
                                   % (name, getattr(goal, name)))
        if goal.kick_distance < 0:
            raise GoalRejected("kick_distance %.3f m must not be negative (0: kick_speed says how hard)"
                               % goal.kick_distance)
        speed = wanted_speed(goal, p)
        asked = ("kick_speed %.2f m/s" % speed if goal.kick_distance <= 0 else
                 "kick_distance %.2f m (a ball speed of %.2f m/s at ball_deceleration %.2f m/s^2)"
                 % (goal.kick_distance, speed, p.ball_deceleration))
        if speed <= 0:
            raise GoalRejected("kick_speed %.3f m/s must be positive" % goal.kick_speed)
        if speed > p.max_kick_speed:
            raise GoalRejected("%s is above max_kick_speed %.2f m/s" % (asked, p.max_kick_speed))
        if speed / p.kick_speed_gain > p.max_foot_speed:
            raise GoalRejected("%s needs a foot speed of %.2f m/s, above the servos' "
                               "%.2f m/s" % (asked, speed / p.kick_speed_gain, p.max_foot_speed))
        if is_rolling(goal):
            pass
        elif not (p.kickable_x[0] <= goal.ball_x <= p.kickable_x[1]) or abs(goal.ball_y) > p.kickable_y:
            raise GoalRejected("ball (%.3f, %.3f) m is outside the kickable area x %.2f..%.2f m, "
                               "|y| <= %.2f m of base_footprint"
                               % (goal.ball_x, goal.ball_y, p.kickable_x[0], p.kickable_x[1],
                                  p.kickable_y))
        if abs(wrap_angle(goal.kick_yaw)) > math.pi / 2 + 1e-9:
            raise GoalRejected("kick direction %.0f deg points backwards; the kick covers -90..90 deg"
                               % math.degrees(goal.kick_yaw))

    def _reject_ball_inside_feet(self, goal, footprint_in_base, left_in_base, right_in_base):
        ball = (footprint_in_base @ np.array([goal.ball_x, goal.ball_y, 0.0, 1.0]))[:2]
        for side, sole in (("left", left_in_base), ("right", right_in_base)):
            d = distance_to_rectangle(ball, sole, self.robot.sole_length, self.robot.sole_width,
                                      self.robot.plate(side).centre)
            if d < self.ball_reach(0.0) - 0.002:
                raise GoalRejected("the ball at (%.3f, %.3f) m would overlap the %s foot (its centre %.3f m "
                                   "from the sole's edge): no ball can lie there"
                                   % (goal.ball_x, goal.ball_y, side, d))

    # ---------------------------------------------------------------- planning
    def plan(self, goal: KickGoal, left_in_base: np.ndarray, right_in_base: np.ndarray,
             t0: float = 0.0, com_bias=(0.0, 0.0), foot: Optional[str] = None,
             contact_guess: Optional[float] = None) -> KickPlan:
        """Plan a kick from standing. left/right_in_base: the soles in base_link now (from FK).
        com_bias: where the centre of mass lies relative to base_link (x, y), so the planned trunk
        puts the CoM, not base_link, over the stabilizing point. foot: kick with this foot only
        (default: the preferred foot by Eq. (1), then the other). A rolling ball (intercept.py):
        contact_guess, the contact time to try first (a kick it replaces)."""
        self.validate_goal(goal)
        if foot is not None and foot not in ("left", "right"):
            raise ValueError("foot must be 'left' or 'right', not %r" % (foot,))

        def plan_lying(lying):
            self.validate_goal(lying)
            return self._plan_lying(lying, left_in_base, right_in_base, t0, com_bias, foot)
        if is_rolling(goal):
            return intercept(goal, self.params, self.robot, t0, plan_lying, can_wait=True, first_guess=contact_guess)
        if goal.kick_distance > 0:
            plan = plan_lying(replace(goal, kick_speed=wanted_speed(goal, self.params), kick_distance=0.0))
            plan.goal = goal
            return plan
        return self._plan_lying(goal, left_in_base, right_in_base, t0, com_bias, foot)

    def _plan_lying(self, goal, left_in_base, right_in_base, t0, com_bias, foot):
        starts = self.starts(goal, left_in_base, right_in_base, t0, com_bias, foot)
        # the preferred foot first; the feet take turns, so that one that cannot kick does not spend
        # the time the other needs; the search's passes one after the other (search.PASSES)
        plan, searches = plan_feet(self, goal, starts, self.search)
        if plan is not None:
            return plan
        raise GoalUnreachable("; ".join("%s foot: %s" % (f.kicking, f.reason()) for f in searches))

    def starts(self, goal, left_in_base, right_in_base, t0=0.0, com_bias=(0.0, 0.0), foot=None):
        """{kicking foot: Start} of a kick from standing, the preferred foot (Eq. (1)) first (or only
        `foot`); a ball overlapping a foot is GoalRejected."""
        com_bias = np.asarray(com_bias, float)
        footprint_in_base = footprint_from_soles(left_in_base, right_in_base)
        self._reject_ball_inside_feet(goal, footprint_in_base, left_in_base, right_in_base)
        preferred = select_kicking_foot(goal.ball_x, goal.ball_y, goal.kick_yaw, self.params.corridor_width)
        starts = {}
        for kicking in (preferred, other_side(preferred)) if foot is None else (foot,):
            support = other_side(kicking)
            support_in_base = left_in_base if support == "left" else right_in_base
            flying_in_base = right_in_base if support == "left" else left_in_base
            to_support = inverse(support_in_base)
            start = Start(footprint=to_support @ footprint_in_base, t0=t0,
                          trunk=[(t0, matrix_pose(to_support))],
                          foot=[(t0, matrix_pose(to_support @ flying_in_base))],
                          first_phase=0, com_bias=com_bias, bias_now=None)
            starts[kicking] = start
        return starts

    def replan(self, goal: KickGoal, plan: KickPlan, t: float) -> KickPlan:
        """Re-aim a running kick at a new goal from its state at time t (same support foot). While the
        kick still waits for a rolling ball (standing in double support) the goal is planned as from
        standing (either foot, waiting too); once the trunk moves, a rolling ball is met at the foot's
        own contact time."""
        self.validate_goal(goal)
        phase = plan.phase_at(t)
        if phase == "wait":
            # the robot still stands on both feet, as planned: a kick from standing, either foot
            trunk = plan.trunk.sample(t)
            support_in_base = inverse(pose_matrix(trunk))
            flying_in_base = support_in_base @ pose_matrix(plan.foot.sample(t))
            left, right = ((support_in_base, flying_in_base) if plan.support == "left"
                           else (flying_in_base, support_in_base))
            return self.plan(goal, left, right, t0=t, com_bias=plan.com_bias_frames[-1][1], contact_guess=plan.t_contact)
        if phase not in REPLANNABLE_PHASES:
            raise GoalRejected("the kick is past its windup (phase %s); it finishes first" % phase)
        if phase == "trunk_to_support" and (is_rolling(goal) or plan.ball_motion is not None):
            # a rolling ball's kick: the trunk's shift goes on as planned (re-sent estimates would
            # otherwise start it over each time), the new kick from where the shift ends
            t, phase = plan.phase_times("trunk_to_support")[1], "raise_foot"
        start = Start(footprint=plan.footprint, t0=t,
                       trunk=[(t, plan.trunk.sample(t), plan.trunk.sample(t, 1), plan.trunk.sample(t, 2))],
                       foot=[(t, plan.foot.sample(t), plan.foot.sample(t, 1), plan.foot.sample(t, 2))],
                       first_phase=PHASES.index(phase),
                       com_bias=plan.com_bias_frames[-1][1], bias_now=plan.com_bias_at(t))
        if is_rolling(goal) or goal.kick_distance > 0:
            def plan_lying(lying):
                self.validate_goal(lying)
                ok, result = self._first_feasible(lying, plan.kicking_foot, start, plan.search_pass)
                if not ok:
                    raise GoalUnreachable(result)
                return result
            try:
                if not is_rolling(goal):
                    result = plan_lying(replace(goal, kick_speed=wanted_speed(goal, self.params), kick_distance=0.0))
                    result.goal = goal
                    return result
                return intercept(goal, self.params, self.robot, t, plan_lying, can_wait=False,
                                 first_guess=plan.t_contact)
            except GoalUnreachable as e:
                raise GoalUnreachable("the %s foot, already lifted for the kick, cannot reach it: %s"
                                      % (plan.kicking_foot, e))
        ok, result = self._first_feasible(goal, plan.kicking_foot, start, plan.search_pass)
        if not ok:
            raise GoalUnreachable("the %s foot, already lifted for the kick, cannot reach it: %s"
                                  % (plan.kicking_foot, result))
        return result

    def windup_candidates(self):
        """Windup distances to try, in order (candidates.windup_distances; denser when exhaustive)."""
        return windup_distances(self.params, self.min_run_up, **SEARCHES[self.search]["windups"])

    def build(self, goal, candidate, start: Start, slow=None, balance=None) -> KickPlan:
        """The plan of one candidate from a start state (keyframes.py). balance(foot) -> (trunk, bias):
        the balanced trunk (default: computed here)."""
        support = candidate.support
        params = stretch_params(self.params, candidate)
        geometry = KickGeometry.of(goal, candidate, start.footprint, self.robot, params)
        check = self.feasibility(params)
        if balance is None:
            def balance(foot):
                return self.balanced_trunk(support, _over_support(self.params), foot, start.com_bias)
        keys = KickKeyframes(goal, candidate, geometry, start.footprint, self.robot, params,
                             balance=balance, servo_time=lambda a, b: check.servo_time(support, a, b), slow=slow)
        return keys.build(start.t0, start.trunk, start.foot, start.first_phase, start.com_bias, start.bias_now)

    def _first_feasible(self, goal, kicking, start, search_pass=None):
        """(True, plan) for the kick the search finds from a running kick's state (the pass that planned
        it first, then the others that can continue from there: feet_search.replan_foot), or (False, the
        closest candidate's reason)."""
        plan, reason = replan_foot(self, goal, kicking, start, self.search, search_pass)
        return (True, plan) if plan is not None else (False, reason)


def _over_support(p):
    return np.array([0.0, 0.0, p.trunk_height, 0.0, p.trunk_pitch, 0.0])
