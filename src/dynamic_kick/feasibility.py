"""Can a planned kick be kicked? The checks of one candidate trajectory: the legs' reach (IK, joint
limits), the feet keeping apart, the lifted foot keeping off the ball, room at the joint limits for the
stabilizer, and the servos' speed limits (in the phases around the kick, and at the contact).

`servos` is the in-process robot model (dynamic_kick.kinematics.Kinematics, or a stand-in with the same
members): joint_names, speed_limits, lower_limits, upper_limits (arrays in joint_names order),
trajectory_angles(samples) -> (N, 12) leg angles or None, check(samples) -> (ok, reason),
flying_in_support(support, angles) -> 4x4. Without it only the geometry and the `reachability`
callback apply."""
from dataclasses import dataclass, field
from typing import Dict, Optional, Tuple

import numpy as np

from .geometry import pose_matrix
from .keyframes import ball_reach
from .kick_plan import KickPlan, KickSample


@dataclass
class Verdict:
    """The outcome of checking one candidate trajectory."""
    ok: bool
    reason: str = ""
    kind: str = ""         # "", "geometry", "ball", "ik", "limits", "contact_speed", "servo_speed"
    angles: Optional[np.ndarray] = None                       # (N, 12) when the IK reached all samples
    overload: Dict[str, Tuple[float, str]] = field(default_factory=dict)   # phase -> (ratio, joint)


class Feasibility:
    def __init__(self, robot, params, servos=None, reachability=None):
        self.robot, self.params, self.servos, self.reachability = robot, params, servos, reachability

    # ---------------------------------------------------------------- one call per candidate
    def check(self, plan: KickPlan, samples) -> Verdict:
        """Every check but the final word of `reachability` when there is an in-process model."""
        v = self.geometry(plan, samples)
        if not v.ok:
            return v
        angles = None
        if self.servos is not None:
            angles = self.servos.trajectory_angles(samples)
            if angles is None:
                ok, reason = self.servos.check(samples)
                return Verdict(False, reason, "ik")
            ok, reason = self.limit_room(samples, angles)
            if not ok:
                return Verdict(False, reason, "limits")
        elif self.reachability is not None:
            ok, reason = self.reachability(samples)
            if not ok:
                return Verdict(False, reason, "ik")
        reached, joint = self.contact_speed_fraction(plan)
        if reached < self.params.min_contact_speed_fraction:
            return Verdict(False, "the servos would move the foot at only %.0f%% of the %.2f m/s the kick "
                           "needs there (%s is at its speed limit)" % (100 * reached, plan.foot_velocity, joint),
                           "contact_speed")
        over = self.servo_overload(samples, angles)
        if over:
            return Verdict(False, "the servos cannot follow the plan even slowed down", "servo_speed",
                           angles=angles, overload=over)
        return Verdict(True, angles=angles)

    def final_word(self, samples) -> Verdict:
        """The configured reachability check (on a robot: the IK node's service) on the plan that passed
        everything else; only when the in-process model screened the candidates."""
        if self.servos is None or self.reachability is None:
            return Verdict(True)
        ok, reason = self.reachability(samples)
        return Verdict(ok, reason, "" if ok else "ik")

    # ---------------------------------------------------------------- geometry
    def geometry(self, plan: KickPlan, samples) -> Verdict:
        """The feet never cross and the lifted foot keeps off the ball."""
        hit = self.self_collision(plan, samples)
        if hit is not None:
            return Verdict(False, "the flying foot would hit the support foot in phase %s (t=%.2f s)"
                           % (hit.phase, hit.t - plan.start_time), "geometry")
        hit = self.ball_collision(plan, samples)
        if hit is not None:
            return Verdict(False, "the flying foot would push the ball before the kick, in phase %s "
                           "(t=%.2f s)" % (hit.phase, hit.t - plan.start_time), "ball")
        return Verdict(True)

    def self_collision(self, plan: KickPlan, samples):
        """First sample at which the soles (plus a margin) overlap, or None. The feet never cross.
        (Separating axes of two rectangles, for all samples at once.)"""
        r, m = self.robot, self.params.collision_margin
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
        hit = (z > 0.002) & (gap < ball_reach(z, self.params.ball_radius, r.sole_height))
        return before[int(np.argmax(hit))] if hit.any() else None

    # ---------------------------------------------------------------- joints and servos
    def limit_room(self, samples, angles):
        """(ok, reason): every planned joint stays joint_limit_margin inside its limits, so the
        stabilizer can still move the trunk (the IK would otherwise fail mid-kick and freeze the leg)."""
        m = self.params.joint_limit_margin
        low = angles < np.asarray(self.servos.lower_limits) + m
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

    def contact_speed_fraction(self, plan: KickPlan, step=0.004):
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
