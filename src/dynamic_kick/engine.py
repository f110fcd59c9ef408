"""The kick engine: turns a kick goal into quintic-spline poses of the flying (kicking) foot and the
trunk, both relative to the support foot's sole, in the seven phases of the kick.

Plain Python, no ROS: the action server node, the in-process benchmark and the tests all use it.
"""
import math
from dataclasses import dataclass, field, fields
from typing import Callable, List, Optional, Sequence, Tuple

import numpy as np

from .foot_selection import contact_offsets, contact_point_in_foot, foot_yaw, select_kicking_foot
from .geometry import (footprint_from_soles, inverse, matrix_pose, pose_matrix, rectangle_corners,
                       rectangles_overlap, wrap_angle)
from .robot_config import RobotConfig, other_side
from .spline import PoseSpline

PHASES = ("trunk_to_support", "raise_foot", "windup", "kick", "move_back", "lower_foot", "trunk_back")
# Phases in which a new goal can still re-aim the flying foot (it has not touched the ball yet).
REPLANNABLE_PHASES = PHASES[:3]


@dataclass
class KickParams:
    """Engine parameters (the dynamic_reconfigure `engine` group; defaults from the robot YAML)."""
    foot_rise: float = 0.05
    foot_distance: float = 0.16
    windup_distance: float = 0.13
    follow_through: float = 0.03
    corridor_width: float = 0.20
    trunk_height: float = 0.39
    trunk_pitch: float = 0.0
    trunk_speed: float = 0.2
    foot_speed: float = 0.6
    min_phase_time: float = 0.08
    settle_time: float = 0.2
    kick_speed_gain: float = 1.0
    max_kick_speed: float = 1.5          # the fastest ball the robot's servos manage (simulation)
    max_foot_speed: float = 2.0          # the leg servos' limit at the foot
    stabilizing_point_x: float = 0.0
    stabilizing_point_y: float = 0.0
    kick_height: float = 0.058           # sole height while kicking: the toe's face meets the ball's equator
    ball_radius: float = 0.07
    contact_radius: float = 0.07         # ball centre to the foot's edge at contact, horizontally
    contact_margin: float = 0.04         # the foot runs at constant speed this far either side of contact
    collision_margin: float = 0.001      # clearance kept between the soles (they stand 4 mm apart)
    kickable_x: Tuple[float, float] = (-0.05, 0.40)
    kickable_y: float = 0.30

    @classmethod
    def from_dict(cls, values):
        names = {f.name for f in fields(cls)}
        kwargs = {k: (tuple(v) if isinstance(v, list) else v) for k, v in values.items() if k in names}
        return cls(**kwargs)


@dataclass
class KickGoal:
    """A goal in base_footprint: ball centre (x, y), kick direction yaw (rad), ball speed (m/s)."""
    ball_x: float
    ball_y: float
    kick_yaw: float
    kick_speed: float


class GoalRejected(Exception):
    """The goal itself is bad (not a number, out of the kickable area, too fast)."""


class GoalUnreachable(Exception):
    """The goal is sane but neither foot can kick it."""


@dataclass
class KickSample:
    t: float
    phase: str
    support: str
    trunk: np.ndarray          # base_link in the support sole frame (4x4)
    flying_foot: np.ndarray    # flying sole in the support sole frame (4x4)
    done: bool


@dataclass
class KickPlan:
    goal: KickGoal
    support: str
    kicking_foot: str
    trunk: PoseSpline
    foot: PoseSpline
    phases: List[Tuple[str, float, float]]
    t_contact: float
    ball: np.ndarray                 # ball centre in the support sole frame (x, y)
    direction: np.ndarray            # unit kick direction in the support sole frame
    kick_ready_point: np.ndarray     # Eq. (2), support sole frame
    foot_velocity: float             # flying foot speed through the contact
    footprint: np.ndarray = field(default=None)   # base_footprint in the support sole frame (4x4)
    # where the plan expects the CoM relative to base_link (x, y), as (t, xy) keyframes: the
    # stabilizer drives the measured CoM to trunk(t) + com_bias_at(t)
    com_bias_frames: List[Tuple[float, np.ndarray]] = field(default_factory=list)

    @property
    def start_time(self):
        return self.phases[0][1]

    @property
    def end_time(self):
        return self.phases[-1][2]

    def phase_at(self, t):
        for name, t0, t1 in self.phases:
            if t < t1:
                return name
        return "done"

    def com_bias_at(self, t) -> np.ndarray:
        if not self.com_bias_frames:
            return np.zeros(2)
        ts = [f[0] for f in self.com_bias_frames]
        xy = np.array([f[1] for f in self.com_bias_frames])
        return np.array([np.interp(t, ts, xy[:, 0]), np.interp(t, ts, xy[:, 1])])

    def sample(self, t) -> KickSample:
        return KickSample(t=t, phase=self.phase_at(t), support=self.support,
                          trunk=pose_matrix(self.trunk.sample(t)),
                          flying_foot=pose_matrix(self.foot.sample(t)), done=t >= self.end_time)

    def samples(self, step=0.02):
        ts = np.arange(self.start_time, self.end_time, step).tolist() + [self.end_time]
        return [self.sample(t) for t in ts]


def _rest_time(distance, speed, minimum):
    """Duration of a rest-to-rest quintic whose peak speed (1.875 d / T) is `speed`."""
    return max(minimum, 1.875 * distance / max(speed, 1e-6))


def _unwrap_to(a, reference):
    return reference + wrap_angle(a - reference)


class KickEngine:
    """Plans kicks. `reachability(samples)` -> (ok, reason) checks a planned trajectory with the IK;
    without it only the engine's own checks (kickable area, self-collision) apply.
    `com_model(support, trunk, flying_foot)` -> the CoM (x, y) in the support sole frame for those
    poses (4x4), or None: with it the planned trunk balances the swinging leg at every keyframe, so
    the plan that the reachability check passes is the one the stabilizer then needs to correct least;
    without it the trunk carries a constant CoM bias."""

    def __init__(self, robot: RobotConfig, params: KickParams = None,
                 reachability: Optional[Callable[[Sequence[KickSample]], Tuple[bool, str]]] = None,
                 com_model: Optional[Callable[[str, np.ndarray, np.ndarray], Optional[np.ndarray]]] = None):
        self.robot = robot
        self.params = params or KickParams.from_dict(robot.kick_defaults)
        self.reachability = reachability
        self.com_model = com_model

    def balanced_trunk(self, support, trunk, foot, fallback_bias):
        """The trunk pose (6-vector) moved horizontally so that the CoM lies over the stabilizing
        point with the flying foot at `foot`, and the CoM's offset from base_link there."""
        p = self.params
        target = np.array([p.stabilizing_point_x, p.stabilizing_point_y])
        trunk = np.array(trunk, float)
        bias = np.asarray(fallback_bias, float)
        trunk[:2] = target - bias
        if self.com_model is None:
            return trunk, bias
        foot_m = pose_matrix(foot)
        for _ in range(4):   # the CoM moves nearly rigidly with the trunk: converges in 2-3 steps
            com = self.com_model(support, pose_matrix(trunk), foot_m)
            if com is None:
                break
            bias = np.asarray(com[:2], float) - trunk[:2]
            error = target - np.asarray(com[:2], float)
            trunk[:2] += error
            if np.linalg.norm(error) < 5e-4:
                break
        return trunk, bias

    # ---------------------------------------------------------------- goal checks
    def validate_goal(self, goal: KickGoal):
        """Raise GoalRejected with a reason a user can act on."""
        p = self.params
        for name in ("ball_x", "ball_y", "kick_yaw", "kick_speed"):
            if not math.isfinite(getattr(goal, name)):
                raise GoalRejected("%s is %s; every number of the goal must be finite"
                                   % (name, getattr(goal, name)))
        if goal.kick_speed <= 0:
            raise GoalRejected("kick_speed %.3f m/s must be positive" % goal.kick_speed)
        if goal.kick_speed > p.max_kick_speed:
            raise GoalRejected("kick_speed %.2f m/s is above max_kick_speed %.2f m/s"
                               % (goal.kick_speed, p.max_kick_speed))
        if goal.kick_speed / p.kick_speed_gain > p.max_foot_speed:
            raise GoalRejected("kick_speed %.2f m/s needs a foot speed of %.2f m/s, above the servos' "
                               "%.2f m/s" % (goal.kick_speed, goal.kick_speed / p.kick_speed_gain,
                                             p.max_foot_speed))
        if not (p.kickable_x[0] <= goal.ball_x <= p.kickable_x[1]) or abs(goal.ball_y) > p.kickable_y:
            raise GoalRejected("ball (%.3f, %.3f) m is outside the kickable area x %.2f..%.2f m, "
                               "|y| <= %.2f m of base_footprint"
                               % (goal.ball_x, goal.ball_y, p.kickable_x[0], p.kickable_x[1],
                                  p.kickable_y))
        if abs(wrap_angle(goal.kick_yaw)) > math.pi / 2 + 1e-9:
            raise GoalRejected("kick direction %.0f deg points backwards; the kick covers -90..90 deg"
                               % math.degrees(goal.kick_yaw))

    # ---------------------------------------------------------------- planning
    def plan(self, goal: KickGoal, left_in_base: np.ndarray, right_in_base: np.ndarray,
             t0: float = 0.0, com_bias=(0.0, 0.0)) -> KickPlan:
        """Plan a kick from standing. left/right_in_base: the soles in base_link now (from FK).
        com_bias: where the centre of mass lies relative to base_link (x, y), so the planned trunk
        puts the CoM, not base_link, over the stabilizing point."""
        com_bias = np.asarray(com_bias, float)
        self.validate_goal(goal)
        footprint_in_base = footprint_from_soles(left_in_base, right_in_base)
        preferred = select_kicking_foot(goal.ball_x, goal.ball_y, goal.kick_yaw, self.params.corridor_width)
        reasons = []
        for kicking in (preferred, other_side(preferred)):
            support = other_side(kicking)
            support_in_base = left_in_base if support == "left" else right_in_base
            flying_in_base = right_in_base if support == "left" else left_in_base
            to_support = inverse(support_in_base)
            start_trunk = matrix_pose(to_support)
            start_foot = matrix_pose(to_support @ flying_in_base)
            ok, result = self._first_feasible(goal, kicking, lambda w, s: self._build(
                goal, kicking, to_support @ footprint_in_base, t0, [(t0, start_trunk)], [(t0, start_foot)],
                first_phase=0, windup=w, along=s, com_bias=com_bias))
            if ok:
                return result
            reasons.append("%s foot: %s" % (kicking, result))
        raise GoalUnreachable("; ".join(reasons))

    def windup_candidates(self):
        """The configured windup distance first, then shorter ones down to a minimal run-up: a ball
        close to the support foot can often only be kicked with a short windup."""
        p = self.params
        shortest = p.contact_radius + p.contact_margin + self.min_run_up
        if p.windup_distance <= shortest:
            return [p.windup_distance]
        return list(np.linspace(p.windup_distance, shortest, 4))

    min_run_up = 0.02

    def _first_feasible(self, goal, kicking, build):
        """The first plan that passes the checks, trying the configured windup and the toe's middle
        first; (False, reason of the last failure) when none does."""
        reason = ""
        offsets = contact_offsets(goal.kick_yaw, kicking, self.robot.sole_length, self.robot.sole_width)
        for w in self.windup_candidates():
            for s in offsets:
                plan = build(w, s)
                ok, reason = self.check(plan)
                if ok:
                    return True, plan
        return False, reason

    def replan(self, goal: KickGoal, plan: KickPlan, t: float) -> KickPlan:
        """Re-aim a running kick at a new goal from its state at time t (same support foot)."""
        self.validate_goal(goal)
        phase = plan.phase_at(t)
        if phase not in REPLANNABLE_PHASES:
            raise GoalRejected("the kick is past its windup (phase %s); it finishes first" % phase)
        trunk0 = [(t, plan.trunk.sample(t), plan.trunk.sample(t, 1), plan.trunk.sample(t, 2))]
        foot0 = [(t, plan.foot.sample(t), plan.foot.sample(t, 1), plan.foot.sample(t, 2))]
        ok, result = self._first_feasible(goal, plan.kicking_foot, lambda w, s: self._build(
            goal, plan.kicking_foot, plan.footprint, t, trunk0, foot0, first_phase=PHASES.index(phase),
            windup=w, along=s, com_bias=plan.com_bias_frames[-1][1], bias_now=plan.com_bias_at(t)))
        if not ok:
            raise GoalUnreachable("the %s foot, already lifted for the kick, cannot reach it: %s"
                                  % (plan.kicking_foot, result))
        return result

    def _build(self, goal, kicking, footprint, t0, trunk_frames, foot_frames, first_phase, windup, along,
               com_bias, bias_now=None):
        """Append the keyframes of the phases from `first_phase` on to the given start keyframes.
        com_bias: the CoM's offset from base_link when standing; bias_now: at t0 (default: the same)."""
        p = self.params
        support = other_side(kicking)
        side_sign = 1.0 if kicking == "left" else -1.0   # the flying foot's side of the support foot
        fp_yaw = math.atan2(footprint[1, 0], footprint[0, 0])

        ball = (footprint @ np.array([goal.ball_x, goal.ball_y, 0.0, 1.0]))[:2]
        yaw = fp_yaw + goal.kick_yaw
        d = np.array([math.cos(yaw), math.sin(yaw)])
        sole_yaw = fp_yaw + foot_yaw(goal.kick_yaw)
        k = contact_point_in_foot(goal.kick_yaw, self.robot.sole_length, self.robot.sole_width, along)
        R = np.array([[math.cos(sole_yaw), -math.sin(sole_yaw)], [math.sin(sole_yaw), math.cos(sole_yaw)]])
        contact_offset = R @ np.array(k)

        ready_point = ball - windup * d                                # Eq. (2)
        contact_point = ball - p.contact_radius * d
        v = goal.kick_speed / p.kick_speed_gain

        def foot_at(surface_point, z):
            o = surface_point - contact_offset
            return np.array([o[0], o[1], z, 0.0, 0.0, sole_yaw])

        last_foot = foot_frames[-1][1]
        start_yaw = last_foot[5]
        final_foot = np.array([0.0, side_sign * p.foot_distance, 0.0, 0.0, 0.0, 0.0])
        raised_final = final_foot + [0, 0, p.foot_rise, 0, 0, 0]
        trunk_start = trunk_frames[0][1]
        over_support = np.array([0.0, 0.0, p.trunk_height, 0.0, p.trunk_pitch, 0.0])
        final_trunk = np.array([0.0, side_sign * p.foot_distance / 2, trunk_start[2] if first_phase == 0
                                else p.trunk_height, 0.0, 0.0, 0.0])

        phases = []
        t = t0
        foot = list(foot_frames)
        trunk = list(trunk_frames)
        bias_frames = [(t0, np.asarray(com_bias if bias_now is None else bias_now, float))]

        def balance(foot_pose, *times):
            """Trunk keyframes at `times` that balance the flying foot at foot_pose."""
            pose, bias = self.balanced_trunk(support, over_support, foot_pose, com_bias)
            for tk in times:
                trunk.append((tk, pose))
                bias_frames.append((tk, bias))
            return pose

        def phase(name, duration):
            nonlocal t
            phases.append((name, t, t + duration))
            t += duration
            return t

        # 1. trunk over the support foot (the flying foot stays down), then settle there
        if first_phase <= 0:
            pose, bias = self.balanced_trunk(support, over_support, last_foot, com_bias)
            T = _rest_time(np.linalg.norm(pose[:2] - np.asarray(trunk[-1][1][:2])), p.trunk_speed,
                           p.min_phase_time)
            for tk in (t + T, t + T + p.settle_time):
                trunk.append((tk, pose))
                bias_frames.append((tk, bias))
            phase("trunk_to_support", T + p.settle_time)
            foot.append((t, np.asarray(last_foot)))
        # the trunk holds over the support foot until the flying foot is down again
        # 2. raise the flying foot
        if first_phase <= 1:
            raised = np.array(foot[-1][1], float).copy()
            raised[2] = p.foot_rise
            T = _rest_time(max(p.foot_rise - foot[-1][1][2], 0.0), p.foot_speed, p.min_phase_time)
            foot.append((phase("raise_foot", T), raised))
            balance(raised, t)
        # 3. windup: to the kick-ready point, the foot turned by the 45 degree rule
        ready = foot_at(ready_point, p.kick_height)
        ready[5] = _unwrap_to(ready[5], start_yaw)
        dist = np.linalg.norm(ready[:3] - np.asarray(foot[-1][1][:3])) + 0.1 * abs(ready[5] - foot[-1][1][5])
        T = _rest_time(dist, p.foot_speed, p.min_phase_time)
        foot.append((phase("windup", T), ready))
        t_ready = t
        # 4. kick: accelerate along the kick direction, constant speed through the contact, stop
        t_kick = t
        s_accel = max(windup - p.contact_radius - p.contact_margin, 0.005)
        T_acc = max(2 * s_accel / v, p.min_phase_time / 2)
        T_const = 2 * p.contact_margin / v
        T_stop = max(2 * max(p.follow_through, 0.005) / v, p.min_phase_time / 2)
        vel = np.concatenate([v * d, [0, 0, 0, 0]])
        foot.append((t_kick + T_acc, foot_at(contact_point - p.contact_margin * d, p.kick_height), vel))
        foot.append((t_kick + T_acc + T_const, foot_at(contact_point + p.contact_margin * d, p.kick_height),
                     vel))
        end_kick = foot_at(contact_point + (p.contact_margin + p.follow_through) * d, p.kick_height)
        foot.append((phase("kick", T_acc + T_const + T_stop), end_kick))
        t_contact = t_kick + T_acc + T_const / 2
        # the trunk balances the leg at the kick-ready point and holds through the short kick
        balance(ready, t_ready, t)
        # 5. move back above the foot's place in the default stance, 6. lower it
        dist = np.linalg.norm(raised_final[:3] - end_kick[:3]) + 0.1 * abs(end_kick[5])
        foot.append((phase("move_back", _rest_time(dist, p.foot_speed, p.min_phase_time)), raised_final))
        balance(raised_final, t)
        foot.append((phase("lower_foot", _rest_time(p.foot_rise, p.foot_speed, p.min_phase_time)), final_foot))
        last_trunk = balance(final_foot, t)
        # 7. trunk back between the feet
        dist = np.linalg.norm(final_trunk[:2] - last_trunk[:2])
        trunk.append((phase("trunk_back", _rest_time(dist, p.trunk_speed, p.min_phase_time)), final_trunk))
        bias_frames.append((t, np.asarray(com_bias, float)))
        foot.append((t, final_foot))

        return KickPlan(goal=goal, support=support, kicking_foot=kicking,
                        trunk=PoseSpline(_dedupe(trunk)), foot=PoseSpline(_dedupe(foot)), phases=phases,
                        t_contact=t_contact, ball=ball, direction=d, kick_ready_point=ready_point,
                        foot_velocity=v, footprint=footprint, com_bias_frames=_dedupe(bias_frames))

    # ---------------------------------------------------------------- checks
    def self_collision(self, plan: KickPlan, samples=None):
        """First sample at which the soles (plus a margin) overlap, or None. The feet never cross."""
        r, m = self.robot, self.params.collision_margin
        support_rect = rectangle_corners(np.eye(4), r.sole_length + 2 * m, r.sole_width + 2 * m)
        side_sign = 1.0 if plan.kicking_foot == "left" else -1.0
        for s in samples or plan.samples():
            foot = rectangle_corners(s.flying_foot, r.sole_length, r.sole_width)
            # overlapping soles, or the flying foot's centre on the wrong side of the support foot
            if rectangles_overlap(support_rect, foot) or side_sign * s.flying_foot[1, 3] < 0:
                return s
        return None

    def check(self, plan: KickPlan):
        samples = plan.samples()
        hit = self.self_collision(plan, samples)
        if hit is not None:
            return False, ("the flying foot would hit the support foot in phase %s (t=%.2f s)"
                           % (hit.phase, hit.t - plan.start_time))
        if self.reachability is not None:
            return self.reachability(samples)
        return True, ""


def _dedupe(frames):
    """Drop keyframes that repeat the previous time (phases of zero length)."""
    out = []
    for f in frames:
        if out and f[0] <= out[-1][0] + 1e-9:
            out[-1] = f if len(f) >= len(out[-1]) else out[-1]
            continue
        out.append(f)
    return out


def stop_plan(engine: KickEngine, plan: KickPlan, t: float) -> KickPlan:
    """A plan that brings a running kick to a safe end from time t: the flying foot goes back above its
    place in the stance, down, and the trunk returns between the feet (used on cancel)."""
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
    if phase in ("trunk_to_support",) or foot_now[2] < 1e-3 and phase in ("trunk_back", "done"):
        pass  # the flying foot is still (or again) on the ground: only the trunk moves back
    else:
        raised = final_foot + [0, 0, max(p.foot_rise, foot_now[2]), 0, 0, 0]
        dist = np.linalg.norm(raised[:3] - foot_now[:3]) + 0.1 * abs(foot_now[5])
        tt += _rest_time(dist, p.foot_speed, p.min_phase_time)
        phases.append(("move_back", t, tt))
        foot.append((tt, raised))
        t1 = tt
        tt += _rest_time(raised[2], p.foot_speed, p.min_phase_time)
        phases.append(("lower_foot", t1, tt))
        foot.append((tt, final_foot))
        trunk.append((tt, np.array(trunk_now)))
        bias.append((tt, bias[0][1]))
    final_trunk = np.array([0.0, side_sign * p.foot_distance / 2, trunk_now[2], 0.0, 0.0, 0.0])
    t1 = tt
    tt += _rest_time(np.linalg.norm(final_trunk[:2] - trunk_now[:2]), p.trunk_speed, p.min_phase_time)
    phases.append(("trunk_back", t1, tt))
    trunk.append((tt, final_trunk))
    bias.append((tt, plan.com_bias_frames[-1][1] if plan.com_bias_frames else np.zeros(2)))
    if len(foot) == 1:
        foot.append((tt, foot_now))
    return KickPlan(goal=plan.goal, support=plan.support, kicking_foot=plan.kicking_foot,
                    trunk=PoseSpline(_dedupe(trunk)), foot=PoseSpline(_dedupe(foot)), phases=phases,
                    t_contact=plan.t_contact, ball=plan.ball, direction=plan.direction,
                    kick_ready_point=plan.kick_ready_point, foot_velocity=plan.foot_velocity,
                    footprint=plan.footprint, com_bias_frames=_dedupe(bias))
