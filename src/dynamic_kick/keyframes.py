"""The keyframes of a kick, phase by phase: one table says what each of the seven phases moves where and
what times it; KickKeyframes turns a candidate (candidates.py) into the splines of a KickPlan.

Every pose is a 6-vector (x, y, z, roll, pitch, yaw) in the support sole's frame."""
import math
from dataclasses import dataclass
from typing import Callable, Dict, Optional

import numpy as np

from .ball import raised_pose
from .candidates import Candidate, back_paths, windup_waypoints
from .contact_swing import stretch_velocities, swing_poses
from .foot_selection import contact_point_in_foot, foot_yaw
from .geometry import pose_matrix, rpy_matrix, wrap_angle
from .kick_plan import PHASES, KickPlan, dedupe
from .spline import PoseSpline


@dataclass(frozen=True)
class Phase:
    name: str
    foot: str      # the flying foot's target at the phase's end (FOOT_TARGETS below)
    trunk: str     # "balanced": the CoM over the stabilizing point with the foot at its target;
                   # "hold": where it was; "standing": back between the feet
    timing: str    # "trunk_speed" / "foot_speed": rest to rest over the distance at that peak speed,
                   # no shorter than the servos need; "kick_speed": the goal's foot speed at contact


# the run-up's longest time, in s / v times cos(its turn): the foot never moves away from the ball
RUN_UP_ADVANCE = 2.5
# The seven phases (Sect. 3.1 of the paper), in order. The windup is defined here and by the
# candidate's path (candidates.windup_waypoints); the kick by Eq. (2) and the contact (KickGeometry).
PHASE_TABLE = (
    Phase("trunk_to_support", foot="start", trunk="balanced", timing="trunk_speed"),  # then settle_time
    Phase("raise_foot", foot="raised", trunk="balanced", timing="foot_speed"),
    Phase("windup", foot="kick_ready", trunk="balanced", timing="foot_speed"),     # via the path
    Phase("kick", foot="follow_through", trunk="hold", timing="kick_speed"),       # through the ball
    Phase("move_back", foot="raised_home", trunk="balanced", timing="foot_speed"),
    Phase("lower_foot", foot="home", trunk="balanced", timing="foot_speed"),
    Phase("trunk_back", foot="home", trunk="standing", timing="trunk_speed"),
)
FOOT_TARGETS = {
    "start": "where the flying foot is when the phase starts (on the ground)",
    "raised": "lifted to the candidate's rise (foot_rise..max_foot_rise), moved back along its axis as far "
              "as the way up needs to keep ball_clearance from the ball",
    "kick_ready": "Eq. (2): the contact point windup behind the ball, at kick_height, turned by the 45 "
                  "degree rule; through the candidate path's waypoints",
    "follow_through": "accelerate along the kick direction, constant speed contact_margin either side "
                      "of the contact, stop follow_through beyond it",
    "raised_home": "foot_rise above its place in the stance; by the windup's path backwards or another "
                   "(candidate.back)",
    "home": "its place in the stance (foot_distance beside the support foot)",
}
assert tuple(p.name for p in PHASE_TABLE) == PHASES


def rest_time(distance, speed, minimum):
    """Duration of a rest-to-rest quintic whose peak speed (1.875 d / T) is `speed`."""
    return max(minimum, 1.875 * distance / max(speed, 1e-6))


def foot_distance(a, b):
    """How far the foot travels between two poses (m; a turn of 1 rad counts as 0.1 m)."""
    return float(np.linalg.norm(np.asarray(b[:3]) - np.asarray(a[:3])) + 0.1 * abs(b[5] - a[5]))


def kick_times(windup, v, params, approach=0.0):
    """(accelerate, constant speed, stop) durations of the kick phase at foot speed v: from rest over
    the windup less the constant stretch, contact_margin either side of the contact, follow_through.
    The run-up (one quintic from rest to v along the kick direction, its chord turned by `approach`)
    takes 2 s / v, but no longer than RUN_UP_ADVANCE s cos(approach) / v: longer, the foot would first
    move away from the ball (the quintic's start along the kick direction goes as 30 s cos(approach) -
    12 v T). The bound binds only past acos(2 / RUN_UP_ADVANCE) (0.64 rad: wide_run_up.py's turns)."""
    p = params
    s_accel = max(windup - p.contact_radius - p.contact_margin, 0.005)
    accel = 2 * s_accel / v
    if approach:
        accel = min(accel, RUN_UP_ADVANCE * s_accel * math.cos(approach) / v)
    return (max(accel, p.min_phase_time / 2), 2 * p.contact_margin / v,
            max(2 * max(p.follow_through, 0.005) / v, p.min_phase_time / 2))


@dataclass
class KickGeometry:
    """The goal seen from the support sole for one candidate: ball, direction, the contact."""
    ball: np.ndarray             # ball centre (x, y)
    direction: np.ndarray        # unit kick direction
    sole_yaw: float              # the flying sole's yaw through the kick (45 degree rule)
    roll: float                  # the kicking foot's tilt (candidate.tilt) about its toe's normal ...
    pitch: float                 # ... or about its side's normal
    contact_offset: np.ndarray   # the contact point relative to the sole's origin, rotated (3D)
    ready_point: np.ndarray      # Eq. (2)
    contact_point: np.ndarray    # where the foot's edge meets the ball
    foot_velocity: float
    swing: float = 0.0           # rad/s the foot turns about its contact point through the stretch (contact_swing.py)

    @classmethod
    def of(cls, goal, candidate: Candidate, footprint, robot, params):
        fp_yaw = math.atan2(footprint[1, 0], footprint[0, 0])
        ball = (footprint @ np.array([goal.ball_x, goal.ball_y, 0.0, 1.0]))[:2]
        yaw = fp_yaw + goal.kick_yaw
        d = np.array([math.cos(yaw), math.sin(yaw)])
        sole_yaw = fp_yaw + foot_yaw(goal.kick_yaw, candidate.face)
        k = contact_point_in_foot(goal.kick_yaw, robot.plate(candidate.kicking), candidate.along, candidate.face)
        roll, pitch = (candidate.tilt, 0.0) if candidate.face == "front" else (0.0, candidate.tilt)
        offset = rpy_matrix(roll, pitch, sole_yaw) @ np.array([k[0], k[1], 0.0])
        geometry = cls(ball=ball, direction=d, sole_yaw=sole_yaw, roll=roll, pitch=pitch, contact_offset=offset,
                       ready_point=ball - candidate.windup * d, contact_point=ball - params.contact_radius * d,
                       foot_velocity=goal.kick_speed / params.kick_speed_gain, swing=candidate.swing)
        geometry.ready_point = geometry.ready_surface_point(candidate.windup, params, candidate.approach)
        return geometry

    def run_up(self, approach):
        """The unit direction the foot runs up in: the kick direction turned by `approach` (rad)."""
        return np.array(self._run_up(approach))

    def _run_up(self, approach):
        c, s = math.cos(approach), math.sin(approach)
        d0, d1 = float(self.direction[0]), float(self.direction[1])
        return c * d0 - s * d1, s * d0 + c * d1

    def ready_surface_point(self, windup, params, approach=0.0):
        """Where the contact point is at the kick-ready pose: Eq. (2), windup behind the ball against
        the kick direction, when approach is 0; else the run-up from there to the constant-speed
        stretch (windup less contact_radius and contact_margin long) turned by approach."""
        # in floats (the same arithmetic as on the arrays, element by element): the search asks for
        # tens of thousands of these per refusal
        m, run = params.contact_margin, windup - params.contact_radius - params.contact_margin
        (d0, d1), (u0, u1) = (float(self.direction[0]), float(self.direction[1])), self._run_up(approach)
        return np.array([(float(self.contact_point[0]) - m * d0) - run * u0,
                         (float(self.contact_point[1]) - m * d1) - run * u1])

    def foot_at(self, surface_point, z):
        """The sole's pose that puts the contact point at surface_point, at height z (where an untilted
        sole would be)."""
        o = surface_point - self.contact_offset[:2]
        return np.array([o[0], o[1], z - self.contact_offset[2], self.roll, self.pitch, self.sole_yaw])

    def ready_pose(self, windup, params, approach=0.0):
        """The flying sole's kick-ready pose at kick_height (Eq. (2), its run-up turned by approach)."""
        return self.foot_at(self.ready_surface_point(windup, params, approach), params.kick_height)

    def kick_poses(self, windup, params, approach=0.0):
        """The flying sole's poses of the kick, at kick_height: kick-ready (Eq. (2), its run-up turned
        by approach), entering and leaving the constant-speed stretch around the contact, the end of
        the follow-through; a swung foot turned about its contact point (contact_swing.py)."""
        p, d = params, self.direction
        return swing_poses(self, {"ready": self.ready_pose(windup, p, approach),
                "contact_in": self.foot_at(self.contact_point - p.contact_margin * d, p.kick_height),
                "contact_out": self.foot_at(self.contact_point + p.contact_margin * d, p.kick_height),
                "end": self.foot_at(self.contact_point + (p.contact_margin + p.follow_through) * d,
                                    p.kick_height)}, p, kick_times(windup, self.foot_velocity, p, approach),
                           # a swung foot turns about the contact point of this windup and run-up turn
                           self.ready_surface_point(windup, p, approach) if self.swing else None)


def balanced_trunk(com_model, target, support, trunk, foot, fallback_bias):
    """The trunk pose (6-vector) moved horizontally so that the CoM lies over target (x, y in the support
    sole frame: KickEngine.stabilizing_target) with the flying foot at `foot`, and the CoM's offset from
    base_link there. com_model(support, trunk4x4, foot4x4) -> CoM in the support frame or None; without a
    model the bias stays fallback_bias."""
    target = np.asarray(target, float)
    trunk = np.array(trunk, float)
    bias = np.asarray(fallback_bias, float)
    trunk[:2] = target - bias
    if com_model is None:
        return trunk, bias
    foot_m = pose_matrix(foot)
    for _ in range(4):   # the CoM moves nearly rigidly with the trunk: converges in 2-3 steps
        com = com_model(support, pose_matrix(trunk), foot_m)
        if com is None:
            break
        bias = np.asarray(com[:2], float) - trunk[:2]
        error = target - np.asarray(com[:2], float)
        trunk[:2] += error
        if np.linalg.norm(error) < 5e-4:
            break
    return trunk, bias


class KickKeyframes:
    """Keyframes of one candidate from a start state, phase by phase (PHASE_TABLE).

    balance(foot_pose) -> (trunk pose, CoM bias) with the CoM balanced over the support foot;
    servo_time(start, end) -> the shortest time (s) the servos need between two (trunk, foot) poses;
    slow: {phase: factor} stretches those phases (a plan whose joints outran their servos)."""

    def __init__(self, goal, candidate: Candidate, geometry: KickGeometry, footprint, robot, params,
                 balance: Callable, servo_time: Callable, slow: Optional[Dict[str, float]] = None):
        self.goal, self.candidate, self.g, self.footprint = goal, candidate, geometry, footprint
        self.robot, self.params = robot, params
        self.balance, self.servo_time, self.slow = balance, servo_time, slow or {}
        side_sign = 1.0 if candidate.kicking == "left" else -1.0
        self.kick = geometry.kick_poses(candidate.windup, params, candidate.approach)
        self.home = np.array([0.0, side_sign * params.foot_distance, 0.0, 0.0, 0.0, 0.0])
        self.raised_home = self.home + [0, 0, params.foot_rise, 0, 0, 0]
        self.phases, self.foot, self.trunk, self.bias = [], [], [], []
        self.t = 0.0
        self.t_contact = None

    def build(self, t0, trunk_frames, foot_frames, first_phase, com_bias, bias_now=None) -> KickPlan:
        """The plan from t0: the given start keyframes, then the phases from first_phase on.
        com_bias: the CoM's offset from base_link when standing; bias_now: at t0 (default: the same)."""
        p = self.params
        self.t = t0
        self.foot, self.trunk = list(foot_frames), list(trunk_frames)
        self.bias = [(t0, np.asarray(com_bias if bias_now is None else bias_now, float))]
        self.com_bias = np.asarray(com_bias, float)
        self.start_yaw = foot_frames[-1][1][5]
        self.standing_trunk = np.array([0.0, self.home[1] / 2, trunk_frames[0][1][2] if first_phase == 0
                                        else p.trunk_height, 0.0, 0.0, 0.0])
        steps = {"trunk_to_support": self._trunk_to_support, "raise_foot": self._raise_foot,
                 "windup": self._windup, "kick": self._kick, "move_back": self._move_back,
                 "lower_foot": self._lower_foot, "trunk_back": self._trunk_back}
        for phase in PHASE_TABLE[first_phase:]:
            steps[phase.name](phase)
        g = self.g
        return KickPlan(goal=self.goal, support=self.candidate.support, kicking_foot=self.candidate.kicking,
                        trunk=PoseSpline(dedupe(self.trunk)), foot=PoseSpline(dedupe(self.foot)),
                        phases=self.phases, t_contact=self.t_contact, ball=g.ball, direction=g.direction,
                        kick_ready_point=g.ready_point, foot_velocity=g.foot_velocity,
                        footprint=self.footprint, com_bias_frames=dedupe(self.bias))

    # ---- one method per phase of PHASE_TABLE
    def _trunk_to_support(self, phase):
        foot = np.asarray(self.foot[-1][1])
        pose, bias = self.balance(foot)
        T = self._time(phase, (self.trunk[-1][1], foot), (pose, foot))
        self._trunk_at(pose, bias, self.t + T, self.t + T + self.params.settle_time)
        self._end(phase, T + self.params.settle_time)
        self.foot.append((self.t, foot))

    def _raise_foot(self, phase):
        here = np.asarray(self.foot[-1][1], float)
        self._move_foot(phase, [raised_pose(here, self.candidate.rise, self.g.ball, self.robot, self.params,
                                                 self.candidate.kicking)])

    def _windup(self, phase):
        ready = self.kick["ready"].copy()
        ready[5] = self.start_yaw + wrap_angle(ready[5] - self.start_yaw)
        here = np.asarray(self.foot[-1][1], float)
        self._move_foot(phase, windup_waypoints(self.candidate.via, here, ready, self.candidate.rise))

    def _kick(self, phase):
        p, v = self.params, self.g.foot_velocity
        T_acc, T_const, T_stop = kick_times(self.candidate.windup, v, p, self.candidate.approach)
        entering, leaving = stretch_velocities(self.g, self.kick, p)
        t = self.t
        self.foot.append((t + T_acc, self.kick["contact_in"], entering))
        self.foot.append((t + T_acc + T_const, self.kick["contact_out"], leaving))
        self.t_contact = t + T_acc + T_const / 2
        self._end(phase, T_acc + T_const + T_stop)
        self.foot.append((self.t, self.kick["end"]))
        # the trunk balances the leg at the kick-ready point and holds through the short kick
        pose, bias = self.trunk[-1][1], self.bias[-1][1]
        self._trunk_at(pose, bias, self.t)

    def _move_back(self, phase):
        here = np.asarray(self.foot[-1][1], float)
        self._move_foot(phase, windup_waypoints(back_paths(self.candidate)[0], here, self.raised_home,
                                                self.candidate.rise))

    def _lower_foot(self, phase):
        self._move_foot(phase, [self.home])

    def _trunk_back(self, phase):
        foot = np.asarray(self.foot[-1][1])
        T = self._time(phase, (self.trunk[-1][1], foot), (self.standing_trunk, foot))
        self._end(phase, T)
        self.trunk.append((self.t, self.standing_trunk))
        self.bias.append((self.t, self.com_bias))
        self.foot.append((self.t, foot))

    # ---- shared steps
    def _move_foot(self, phase, waypoints):
        """The foot through the waypoints, the trunk balanced for the last one at the phase's end (it
        keeps its place while the foot passes the others)."""
        pose, bias = self.balance(waypoints[-1])
        trunk_before = self.trunk[-1][1]
        T = 0.0
        for target in waypoints:
            here = np.asarray(self.foot[-1][1], float)
            trunk_after = pose if target is waypoints[-1] else trunk_before
            T += self._time(phase, (trunk_before, here), (trunk_after, target))
            self.foot.append((self.t + T, target))
        self._end(phase, T)
        self._trunk_at(pose, bias, self.t)

    def _time(self, phase, start, end):
        """A rest-to-rest move's duration from the distance and the phase's speed, no shorter than the
        servos need for the joints' way ((trunk, foot) poses), times the phase's `slow` factor."""
        p = self.params
        if phase.timing == "trunk_speed":
            distance, speed = float(np.linalg.norm(np.asarray(end[0][:2]) - np.asarray(start[0][:2]))), p.trunk_speed
        else:
            distance, speed = foot_distance(start[1], end[1]), p.foot_speed
        T = max(rest_time(distance, speed, p.min_phase_time), self.servo_time(start, end))
        return T * self.slow.get(phase.name, 1.0)

    def _trunk_at(self, pose, bias, *times):
        for t in times:
            self.trunk.append((t, pose))
            self.bias.append((t, bias))

    def _end(self, phase, duration):
        self.phases.append((phase.name, self.t, self.t + duration))
        self.t += duration

