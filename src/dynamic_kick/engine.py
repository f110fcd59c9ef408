"""The kick engine: turns a kick goal into quintic-spline poses of the flying (kicking) foot and the
trunk, both relative to the support foot's sole, in the seven phases of the kick.

Plain Python, no ROS: the action server node, the in-process benchmark and the tests all use it.
"""
import math
from dataclasses import dataclass, field, fields
from typing import Callable, List, Optional, Sequence, Tuple

import numpy as np

from .foot_selection import contact_offsets, contact_point_in_foot, foot_yaw, select_kicking_foot
from .geometry import (distance_to_rectangle, footprint_from_soles, inverse, matrix_pose, pose_matrices,
                       pose_matrix, wrap_angle)
from .robot_config import RobotConfig, other_side
from .spline import PoseSpline

PHASES = ("trunk_to_support", "raise_foot", "windup", "kick", "move_back", "lower_foot", "trunk_back")
# How the flying foot gets to the kick-ready point, tried in this order (see KickEngine._build)
WINDUP_PATHS = (None, "sideways_first", "forward_first")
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
    ball_clearance: float = 0.01         # the lifted foot keeps this far from the ball until the kick
    servo_speed_fraction: float = 0.9    # joints may move at most this fraction of their speed limit
    min_contact_speed_fraction: float = 0.8  # reject kicks whose foot the servos slow more at contact
    fall_tilt: float = 0.6               # torso tilt (rad) at which a running kick is given up as fallen
    joint_limit_margin: float = 0.05     # planned joints keep this far from their limits (rad): room
                                         # for the stabilizer's corrections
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

    def shift(self, dt: float):
        """Move the whole plan dt later (a kick planned from a standing robot starts when the control
        loop first runs it, however long the planning took)."""
        self.trunk.shift(dt)
        self.foot.shift(dt)
        self.phases = [(name, t0 + dt, t1 + dt) for name, t0, t1 in self.phases]
        self.t_contact += dt
        self.com_bias_frames = [(t + dt, xy) for t, xy in self.com_bias_frames]

    def com_bias_at(self, t) -> np.ndarray:
        """Linear between the keyframes, held outside them."""
        frames = self.com_bias_frames
        if not frames:
            return np.zeros(2)
        if t <= frames[0][0]:
            return np.asarray(frames[0][1], float)
        for (t0, a), (t1, b) in zip(frames, frames[1:]):
            if t <= t1:
                u = (t - t0) / (t1 - t0)
                return np.asarray(a, float) + u * (np.asarray(b, float) - np.asarray(a, float))
        return np.asarray(frames[-1][1], float)

    def sample(self, t) -> KickSample:
        return KickSample(t=t, phase=self.phase_at(t), support=self.support,
                          trunk=pose_matrix([s.sample(t) for s in self.trunk.splines]),
                          flying_foot=pose_matrix([s.sample(t) for s in self.foot.splines]),
                          done=t >= self.end_time)

    def samples(self, step=0.02, ts=None):
        """Samples every `step` s from start to end (or at the times ts)."""
        if ts is None:
            ts = np.arange(self.start_time, self.end_time, step).tolist() + [self.end_time]
        ts = np.asarray(ts, float)
        trunks = pose_matrices(self.trunk.sample_array(ts))
        feet = pose_matrices(self.foot.sample_array(ts))
        ends = np.array([t1 for _name, _t0, t1 in self.phases])
        names = [name for name, _t0, _t1 in self.phases] + ["done"]
        phase_index = np.searchsorted(ends, ts, side="right")
        return [KickSample(t=float(t), phase=names[i], support=self.support, trunk=trunk, flying_foot=foot,
                           done=t >= self.end_time)
                for t, i, trunk, foot in zip(ts, phase_index, trunks, feet)]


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
                 com_model: Optional[Callable[[str, np.ndarray, np.ndarray], Optional[np.ndarray]]] = None,
                 servos=None):
        self.robot = robot
        self.params = params or KickParams.from_dict(robot.kick_defaults)
        self.reachability = reachability
        self.com_model = com_model
        # servos: joint_names, speed_limits (rad/s), trajectory_angles(samples) -> (N, 12) leg angles
        # or None, flying_in_support(support, angles) (dynamic_kick.kinematics.Kinematics); phases
        # are slowed down until every joint stays within its speed limit
        self.servos = servos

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
        self._reject_ball_inside_feet(goal, footprint_in_base, left_in_base, right_in_base)
        preferred = select_kicking_foot(goal.ball_x, goal.ball_y, goal.kick_yaw, self.params.corridor_width)
        reasons = []
        for kicking in (preferred, other_side(preferred)):
            support = other_side(kicking)
            support_in_base = left_in_base if support == "left" else right_in_base
            flying_in_base = right_in_base if support == "left" else left_in_base
            to_support = inverse(support_in_base)
            start_trunk = matrix_pose(to_support)
            start_foot = matrix_pose(to_support @ flying_in_base)
            ok, result = self._first_feasible(goal, kicking, lambda w, s, slow, via: self._build(
                goal, kicking, to_support @ footprint_in_base, t0, [(t0, start_trunk)], [(t0, start_foot)],
                first_phase=0, windup=w, along=s, com_bias=com_bias, slow=slow, via=via))
            if ok:
                return result
            reasons.append("%s foot: %s" % (kicking, result))
        raise GoalUnreachable("; ".join(reasons))

    def _reject_ball_inside_feet(self, goal, footprint_in_base, left_in_base, right_in_base):
        ball = (footprint_in_base @ np.array([goal.ball_x, goal.ball_y, 0.0, 1.0]))[:2]
        for side, sole in (("left", left_in_base), ("right", right_in_base)):
            d = distance_to_rectangle(ball, sole, self.robot.sole_length, self.robot.sole_width)
            if d < self.ball_reach(0.0) - 0.002:
                raise GoalRejected("the ball at (%.3f, %.3f) m would overlap the %s foot (its centre %.3f m "
                                   "from the sole's edge): no ball can lie there"
                                   % (goal.ball_x, goal.ball_y, side, d))

    def windup_candidates(self):
        """The configured windup distance first, then others from a minimal run-up to 3 times it,
        nearest first: a ball close to the support foot often needs a short windup, a far one a
        long windup (balancing the leg that waits far back, the trunk leans toward the ball)."""
        p = self.params
        shortest = p.contact_radius + p.contact_margin + self.min_run_up
        others = np.linspace(shortest, max(3.0 * p.windup_distance, shortest), 9)
        return [p.windup_distance] + sorted((w for w in others if abs(w - p.windup_distance) > 0.005),
                                            key=lambda w: abs(w - p.windup_distance))

    min_run_up = 0.01

    def _first_feasible(self, goal, kicking, build):
        """The first plan that passes the checks, trying the configured windup and the toe's middle
        first; (False, why that first candidate failed) when none passes. A plan whose joints would outrun
        their servos is slowed down in the phases where they do; in the kick itself the foot speed is
        the goal, so there the candidate fails when the servos cannot give the foot that speed."""
        reasons, final_reasons = [], []
        offsets = contact_offsets(goal.kick_yaw, kicking, self.robot.sole_length, self.robot.sole_width)
        for w, s, via in ((w, s, via) for w in self.windup_candidates() for s in offsets
                          for via in WINDUP_PATHS):
                slow = {}
                for _ in range(4):
                    plan = build(w, s, slow, via)
                    samples = plan.samples()
                    ok, reason = self.geometry_check(plan, samples)
                    if not ok:
                        break
                    # candidates are screened with the in-process solver when there is one (one
                    # call: reachability and the joints for the servo check); the configured
                    # reachability check (on a robot: the IK node's service) has the last word on
                    # the one plan that passes
                    angles = None
                    if self.servos is not None:
                        angles = self.servos.trajectory_angles(samples)
                        if angles is None:
                            ok, reason = self.servos.check(samples)
                            break
                        ok, reason = self.limit_room(samples, angles)
                        if not ok:
                            break
                    elif self.reachability is not None:
                        ok, reason = self.reachability(samples)
                        if not ok:
                            break
                    reached, joint = self.contact_speed_fraction(plan)
                    if reached < self.params.min_contact_speed_fraction:
                        ok, reason = False, (
                            "the servos would move the foot at only %.0f%% of the %.2f m/s the kick needs "
                            "there (%s is at its speed limit)" % (100 * reached, plan.foot_velocity, joint))
                        break
                    over = self.servo_overload(samples, angles)
                    if not over:
                        if self.servos is not None and self.reachability is not None \
                                and self.reachability != self.servos.check:   # bound methods: ==
                            ok, reason = self.reachability(samples)
                        if ok:
                            return True, plan
                        final_reasons.append(reason)   # the most telling: all else was fine
                        break
                    for name, (ratio, _joint) in over.items():
                        slow[name] = slow.get(name, 1.0) * ratio * 1.05
                else:
                    reason = "the servos cannot follow the plan even slowed down"
                reasons.append(reason)
        return False, (final_reasons or reasons)[0]

    def limit_room(self, samples, angles):
        """(ok, reason): every planned joint stays joint_limit_margin inside its limits, so the
        stabilizer can still move the trunk (the IK would otherwise fail mid-kick and freeze the leg)."""
        lower = getattr(self.servos, "lower_limits", None)
        if lower is None:
            return True, ""
        m = self.params.joint_limit_margin
        low = angles < np.asarray(lower) + m
        high = angles > np.asarray(self.servos.upper_limits) - m
        bad = low | high
        if not bad.any():
            return True, ""
        i, j = np.argwhere(bad)[0]
        return False, ("%s would come within %.2f rad of its limit in phase %s, leaving the stabilizer no "
                       "room" % (self.servos.joint_names[j], m, samples[i].phase))

    def servo_time(self, support, start, end):
        """The shortest rest-to-rest quintic (peak speed 1.875 x mean) in which no leg joint moves
        faster than servo_speed_fraction of its limit, from start to end: (trunk, flying foot)
        6-vector poses in the support sole frame. 0 without servos or when a pose is out of reach
        (the checks then say so)."""
        if self.servos is None:
            return 0.0
        q = self.servos.trajectory_angles([
            KickSample(t=0.0, phase="", support=support, trunk=pose_matrix(tr), flying_foot=pose_matrix(ft),
                       done=False) for tr, ft in (start, end)])
        if q is None:
            return 0.0
        limits = np.asarray(self.servos.speed_limits, float) * self.params.servo_speed_fraction
        return float(1.875 * np.max(np.abs(q[1] - q[0]) / limits))

    def servo_overload(self, samples, angles):
        """{phase: (ratio, joint)} for the phases besides the kick in which a joint would move faster
        than servo_speed_fraction of its limit (ratio > 1: how much too fast), from the samples'
        joint angles; {} when none does or there are no servos."""
        if self.servos is None or angles is None:
            return {}
        limits = np.asarray(self.servos.speed_limits, float) * self.params.servo_speed_fraction
        dt = np.maximum(np.diff([s.t for s in samples]), 1e-6)
        ratios = np.abs(np.diff(angles, axis=0)) / dt[:, None] / limits
        over = {}
        for s, r in zip(samples[1:], ratios):
            i = int(np.argmax(r))
            if s.phase != "kick" and r[i] > 1.0 and r[i] > over.get(s.phase, (0.0,))[0]:
                over[s.phase] = (float(r[i]), self.servos.joint_names[i])
        return over

    def contact_speed_fraction(self, plan: "KickPlan", step=0.004):
        """The smallest fraction of the planned foot speed that the servos can give the flying foot
        while it runs through the contact (each joint clamped to its speed limit), and the joint
        that limits it: (1.0, "") when they keep up."""
        if self.servos is None:
            return 1.0, ""
        limits = np.asarray(self.servos.speed_limits, float) * step
        half = self.params.contact_margin / max(plan.foot_velocity, 1e-6)
        worst, joint = 1.0, ""
        samples = plan.samples(ts=np.arange(plan.t_contact - half, plan.t_contact + half + step / 2, step))
        angles = self.servos.trajectory_angles(samples)
        if angles is None:
            return 0.0, "the IK"
        for s, prev, q in zip(samples[1:], angles[:-1], angles[1:]):
            dq = q - prev
            if np.any(np.abs(dq) > limits):
                # the foot's step with every joint clamped to its speed limit, against the planned step
                clamped = prev + np.clip(dq, -limits, limits)
                start = self.servos.flying_in_support(s.support, prev)[:3, 3]
                want = self.servos.flying_in_support(s.support, q)[:3, 3] - start
                got = self.servos.flying_in_support(s.support, clamped)[:3, 3] - start
                fraction = float(np.dot(got, want) / max(np.dot(want, want), 1e-12))
                if fraction < worst:
                    worst = fraction
                    joint = self.servos.joint_names[int(np.argmax(np.abs(dq) / limits))]
        return worst, joint

    def replan(self, goal: KickGoal, plan: KickPlan, t: float) -> KickPlan:
        """Re-aim a running kick at a new goal from its state at time t (same support foot)."""
        self.validate_goal(goal)
        phase = plan.phase_at(t)
        if phase not in REPLANNABLE_PHASES:
            raise GoalRejected("the kick is past its windup (phase %s); it finishes first" % phase)
        trunk0 = [(t, plan.trunk.sample(t), plan.trunk.sample(t, 1), plan.trunk.sample(t, 2))]
        foot0 = [(t, plan.foot.sample(t), plan.foot.sample(t, 1), plan.foot.sample(t, 2))]
        ok, result = self._first_feasible(goal, plan.kicking_foot, lambda w, s, slow, via: self._build(
            goal, plan.kicking_foot, plan.footprint, t, trunk0, foot0, first_phase=PHASES.index(phase),
            windup=w, along=s, com_bias=plan.com_bias_frames[-1][1], bias_now=plan.com_bias_at(t),
            slow=slow, via=via))
        if not ok:
            raise GoalUnreachable("the %s foot, already lifted for the kick, cannot reach it: %s"
                                  % (plan.kicking_foot, result))
        return result

    def _build(self, goal, kicking, footprint, t0, trunk_frames, foot_frames, first_phase, windup, along,
               com_bias, bias_now=None, slow=None, via=None):
        """Append the keyframes of the phases from `first_phase` on to the given start keyframes.
        com_bias: the CoM's offset from base_link when standing; bias_now: at t0 (default: the same).
        slow: {phase: factor} stretches those phases' durations (servo speed limits).
        via: None (straight to the kick-ready point), "sideways_first" or "forward_first"."""
        p = self.params
        slow = slow or {}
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

        def balanced(foot_pose):
            return self.balanced_trunk(support, over_support, foot_pose, com_bias)

        def hold(pose, bias, *times):
            for tk in times:
                trunk.append((tk, pose))
                bias_frames.append((tk, bias))

        def rest_time(name, distance, speed, start=None, end=None):
            """From the distance and the speed limit, and (start, end: (trunk, foot) poses) no
            shorter than the servos need for the joints' way; times `slow` of the phase."""
            T = _rest_time(distance, speed, p.min_phase_time)
            if start is not None:
                T = max(T, self.servo_time(support, start, end))
            return T * slow.get(name, 1.0)

        def phase(name, duration):
            nonlocal t
            phases.append((name, t, t + duration))
            t += duration
            return t

        # 1. trunk over the support foot (the flying foot stays down), then settle there
        if first_phase <= 0:
            pose, bias = balanced(last_foot)
            T = rest_time("trunk_to_support", np.linalg.norm(pose[:2] - np.asarray(trunk[-1][1][:2])),
                          p.trunk_speed, (trunk[-1][1], last_foot), (pose, last_foot))
            hold(pose, bias, t + T, t + T + p.settle_time)
            phase("trunk_to_support", T + p.settle_time)
            foot.append((t, np.asarray(last_foot)))
        # the trunk holds over the support foot until the flying foot is down again
        # 2. raise the flying foot
        if first_phase <= 1:
            here = np.asarray(foot[-1][1], float)
            raised = here.copy()
            raised[2] = p.foot_rise
            raised[:2] = self._clear_of_ball(raised, ball)
            pose, bias = balanced(raised)
            T = rest_time("raise_foot", np.linalg.norm(raised[:3] - here[:3]), p.foot_speed,
                          (trunk[-1][1], here), (pose, raised))
            foot.append((phase("raise_foot", T), raised))
            hold(pose, bias, t)
        # 3. windup: to the kick-ready point, the foot turned by the 45 degree rule
        ready = foot_at(ready_point, p.kick_height)
        ready[5] = _unwrap_to(ready[5], start_yaw)
        ready_trunk, ready_bias = balanced(ready)
        legs = [ready]
        if via is not None:
            # around the ball: sideways first, or forward/back first, then to the kick-ready point
            here = np.asarray(foot[-1][1], float)
            waypoint = ready.copy()
            waypoint[2] = max(p.foot_rise, p.kick_height)
            waypoint[0 if via == "sideways_first" else 1] = here[0 if via == "sideways_first" else 1]
            legs = [waypoint, ready]
        T = 0.0
        trunk_before = trunk[-1][1]
        for target in legs:
            here = np.asarray(foot[-1][1], float)
            dist = np.linalg.norm(target[:3] - here[:3]) + 0.1 * abs(target[5] - here[5])
            trunk_after = ready_trunk if target is ready else trunk_before
            T += rest_time("windup", dist, p.foot_speed, (trunk_before, here), (trunk_after, target))
            foot.append((t + T, target))
        phase("windup", T)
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
        hold(ready_trunk, ready_bias, t_ready, t)
        # 5. move back above the foot's place in the default stance, 6. lower it
        pose, bias = balanced(raised_final)
        dist = np.linalg.norm(raised_final[:3] - end_kick[:3]) + 0.1 * abs(end_kick[5])
        foot.append((phase("move_back", rest_time("move_back", dist, p.foot_speed, (ready_trunk, end_kick),
                                                  (pose, raised_final))), raised_final))
        hold(pose, bias, t)
        last_trunk, bias = balanced(final_foot)
        foot.append((phase("lower_foot", rest_time("lower_foot", p.foot_rise, p.foot_speed,
                                                   (pose, raised_final), (last_trunk, final_foot))),
                     final_foot))
        hold(last_trunk, bias, t)
        # 7. trunk back between the feet
        dist = np.linalg.norm(final_trunk[:2] - last_trunk[:2])
        trunk.append((phase("trunk_back", rest_time("trunk_back", dist, p.trunk_speed,
                                                    (last_trunk, final_foot), (final_trunk, final_foot))),
                       final_trunk))
        bias_frames.append((t, np.asarray(com_bias, float)))
        foot.append((t, final_foot))

        return KickPlan(goal=goal, support=support, kicking_foot=kicking,
                        trunk=PoseSpline(_dedupe(trunk)), foot=PoseSpline(_dedupe(foot)), phases=phases,
                        t_contact=t_contact, ball=ball, direction=d, kick_ready_point=ready_point,
                        foot_velocity=v, footprint=footprint, com_bias_frames=_dedupe(bias_frames))

    # ---------------------------------------------------------------- checks
    def self_collision(self, plan: KickPlan, samples=None):
        """First sample at which the soles (plus a margin) overlap, or None. The feet never cross.
        (Separating axes of two rectangles, for all samples at once.)"""
        r, m = self.robot, self.params.collision_margin
        samples = samples or plan.samples()
        hx, hy = r.sole_length / 2 + m, r.sole_width / 2 + m          # the support sole, at the origin
        support = np.array([[hx, hy], [hx, -hy], [-hx, -hy], [-hx, hy]])
        T = np.array([s.flying_foot for s in samples])
        centre, u, w = T[:, :2, 3], T[:, :2, 0], T[:, :2, 1]          # the flying sole's centre and axes
        hl, hw = r.sole_length / 2, r.sole_width / 2
        corners = centre[:, None, :] + np.array([[a * hl, b * hw] for a, b in
                                                 ((1, 1), (1, -1), (-1, -1), (-1, 1))]) @ np.stack([u, w], 1)
        separated = ((corners[:, :, 0].min(1) > hx) | (corners[:, :, 0].max(1) < -hx)
                     | (corners[:, :, 1].min(1) > hy) | (corners[:, :, 1].max(1) < -hy))
        for axis, half in ((u, hl), (w, hw)):
            proj = support @ axis.T                                    # (4, N)
            c = np.einsum("ij,ij->i", centre, axis)
            separated |= (proj.max(0) < c - half) | (proj.min(0) > c + half)
        side_sign = 1.0 if plan.kicking_foot == "left" else -1.0
        bad = ~separated | (side_sign * centre[:, 1] < 0)
        return samples[int(np.argmax(bad))] if bad.any() else None

    def _clear_of_ball(self, foot_pose, ball):
        """The foot's (x, y) moved back along its own axis until its sole keeps ball_clearance from
        the ball (a ball just in front of the toe would be pushed by the rising foot)."""
        r, p = self.robot, self.params
        xy = np.array(foot_pose[:2], float)
        back = -np.array([math.cos(foot_pose[5]), math.sin(foot_pose[5])])
        for _ in range(20):
            T = pose_matrix(np.concatenate([xy, foot_pose[2:]]))
            gap = distance_to_rectangle(ball, T, r.sole_length, r.sole_width) - p.contact_radius
            if gap >= p.ball_clearance:
                break
            xy = xy + back * (p.ball_clearance - gap + 1e-3)
        return xy

    def ball_reach(self, sole_z):
        """How far from its centre, horizontally, the ball reaches at the height of a foot plate
        whose sole is sole_z above the ground (the ball is round: less far near the ground).
        sole_z may be an array."""
        R = self.params.ball_radius
        h = np.minimum(np.asarray(sole_z) + self.robot.sole_height, R)
        return np.sqrt(np.maximum(R * R - (R - h) ** 2, 0.0))

    def ball_collision(self, plan: KickPlan, samples):
        """First sample before the kick at which the lifted flying foot touches the ball, or None
        (the foot on the ground where the robot stands does not count). All samples at once."""
        r = self.robot
        before = []
        for s in samples:
            if s.phase == "kick":
                break
            before.append(s)
        if not before:
            return None
        T = np.array([s.flying_foot for s in before])
        offset = np.asarray(plan.ball, float)[None, :] - T[:, :2, 3]
        local_x = np.einsum("ij,ij->i", offset, T[:, :2, 0])      # the ball in the sole's axes
        local_y = np.einsum("ij,ij->i", offset, T[:, :2, 1])
        gap = np.hypot(np.maximum(np.abs(local_x) - r.sole_length / 2, 0.0),
                       np.maximum(np.abs(local_y) - r.sole_width / 2, 0.0))
        z = T[:, 2, 3]
        hit = (z > 0.002) & (gap < self.ball_reach(z))
        return before[int(np.argmax(hit))] if hit.any() else None

    def check(self, plan: KickPlan):
        """(ok, reason): the feet never cross, the lifted foot keeps off the ball, and the
        reachability check passes."""
        samples = plan.samples()
        ok, reason = self.geometry_check(plan, samples)
        if ok and self.reachability is not None:
            return self.reachability(samples)
        return ok, reason

    def geometry_check(self, plan: KickPlan, samples):
        """(ok, reason): the feet never cross and the lifted foot keeps off the ball."""
        hit = self.self_collision(plan, samples)
        if hit is not None:
            return False, ("the flying foot would hit the support foot in phase %s (t=%.2f s)"
                           % (hit.phase, hit.t - plan.start_time))
        hit = self.ball_collision(plan, samples)
        if hit is not None:
            return False, ("the flying foot would push the ball before the kick, in phase %s (t=%.2f s)"
                           % (hit.phase, hit.t - plan.start_time))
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
    # back to the pose the plan ends in: standing, at the standing height (not the kick's)
    final_trunk = np.array(plan.trunk.sample(plan.end_time), float)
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
