"""Can a planned kick be kicked? The checks of one candidate trajectory, in one call: the legs' reach
(IK, joint limits) and self-collision (the URDF's collision geometry, min_leg_distance apart), room at
the joint limits for the stabilizer, the lifted foot keeping off the ball (a sphere) until the kick
and its plate off the ground while it swings,
and the servos' speed limits in the phases around the kick (servo_checks.py; the kick phase's own
servo checks — through the contact, on the run-up, the leg's torque — are the search's stage 2,
ServoChecks.kick_verdict).

`servos` is the in-process robot model (dynamic_kick.kinematics.Kinematics, or a stand-in with the same
members): joint_names, speed_limits, lower_limits, upper_limits (arrays in joint_names order),
validate(samples, min_leg_distance) -> TrajectoryCheck (ok, index, kind, reason, angles),
trajectory_angles(samples) -> (N, 12) or None, flying_in_support(support, angles) -> 4x4. Without it
only the ball clearance and the `reachability` callback apply."""
import re

import numpy as np

from .ball import foot_ball_gap
from .kick_plan import KickPlan, KickSample
from .robot_config import other_side
from .servo_checks import STAGES, ServoChecks, Verdict   # noqa: F401 (STAGES, Verdict: this module's API too)
from .zero_errors import ZeroErrorCheck

# the phases in which the legs come closest to each other, to the ends of their reach and to the ball,
# and in which the lifted foot swings (and tilts) near the ground
RISKY_PHASES = ("windup", "kick", "move_back")


def plate_bottom(feet, robot, side):
    """The lowest point (m above the support sole's plane) of the side's foot plate (its FootPlate's
    bottom) at each flying sole pose (N, 4, 4): its lowest corner."""
    return robot.plate(side).lowest(feet)


class Feasibility(ServoChecks, ZeroErrorCheck):
    def __init__(self, robot, params, servos=None, reachability=None):
        self.robot, self.params, self.servos, self.reachability = robot, params, servos, reachability

    # ---------------------------------------------------------------- one call per candidate
    def check(self, plan: KickPlan, samples) -> Verdict:
        """Every check but the final word of `reachability` when there is an in-process model. The
        servos on the kick phase (through the contact, on the run-up, the leg's torque) are the
        search's stage 2 (ServoChecks.kick_verdict on the same kick phase), so they are not here."""
        v = self.ball_clearance(plan.ball, samples, plan.kicking_foot, until=plan.t_contact - self.params.contact_margin
                                / max(plan.foot_velocity, 1e-6))
        if not v.ok:
            return v
        if self.servos is None:
            if self.reachability is not None:
                ok, reason = self.reachability(samples)
                if not ok:
                    return Verdict(False, reason, "ik")
            return Verdict(True)
        v = self.poses(samples)
        if not v.ok:
            return v
        over = self.servo_overload(samples, v.angles)
        if over:
            return Verdict(False, "the servos cannot follow the plan even slowed down", "servo_speed",
                           angles=v.angles, overload=over)
        behind = self.servo_path_verdict(samples, v.angles)
        if not behind.ok:
            return behind
        return Verdict(True, angles=v.angles)

    @staticmethod
    def risky_rows(samples):
        """The indices of the samples in RISKY_PHASES."""
        return [i for i, s in enumerate(samples) if s.phase in RISKY_PHASES]

    def poses(self, samples) -> Verdict:
        """IK, joint limits and the legs' self-collision (one call to the robot model), then room at the
        joint limits; the angles when they pass. Samples may be a whole trajectory or a few key poses.
        The samples of the phases where the legs come closest (RISKY_PHASES) are checked first, so a
        failing trajectory costs little; the angles come back in the samples' order."""
        risky = [i for i, s in enumerate(samples) if s.phase in RISKY_PHASES]
        order = risky + [i for i, s in enumerate(samples) if s.phase not in RISKY_PHASES]
        parts = (order[:len(risky)], order[len(risky):]) if 0 < len(risky) < len(samples) else (order,)
        v = self.ground_clearance(samples)
        if not v.ok:
            return v
        angles = np.zeros((len(samples), len(self.servos.joint_names)))
        # a plan's samples (kick_plan.Samples) go in as the arrays they already have
        rows = getattr(samples, "trunks", None) is not None and getattr(self.servos, "validate_rows", None)
        for part in parts:
            c = rows(samples, part, self.params.min_leg_distance) if rows else \
                self.servos.validate([samples[i] for i in part], self.params.min_leg_distance)
            if not c.ok:
                i = part[c.index]
                # the reason counts from the part's first sample: from the trajectory's instead
                reason = re.sub(r"\(t=-?[\d.]+ s\)", "(t=%.2f s)" % (samples[i].t - samples[0].t), c.reason)
                reason = re.sub(r"sample \d+", "sample %d" % i, reason)
                collision = c.kind == "collision"
                return Verdict(False, reason, "collision" if collision else "ik", i / max(len(samples), 1),
                               phase=samples[i].phase,
                               badness=self.params.min_leg_distance - c.distance if collision else 0.0)
            angles[part] = c.angles
        ok, reason, i = self.limit_room(samples, angles)
        if not ok:
            m = self.params.joint_limit_margin
            room = np.minimum(angles - np.asarray(self.servos.lower_limits), np.asarray(self.servos.upper_limits) - angles)
            return Verdict(False, reason, "limits", i / max(len(samples), 1), phase=samples[i].phase,
                           badness=float(m - room.min()))
        return Verdict(True, angles=angles)

    def final_word(self, samples) -> Verdict:
        """The configured reachability check (on a robot: the IK node's service) on the plan that passed
        everything else; only when the in-process model screened the candidates."""
        if self.servos is None or self.reachability is None:
            return Verdict(True)
        ok, reason = self.reachability(samples)
        return Verdict(ok, reason, "" if ok else "final")

    # ---------------------------------------------------------------- the ball
    def ball_clearance(self, ball, samples, side, feet=None, until=None) -> Verdict:
        """The lifted flying foot keeps ball_clearance from the ball (a sphere on the ground) until the
        kick phase (with `until`: through the kick's run-up up to that time, where the constant-speed
        stretch to the contact begins); a foot that stands nearer than that when it lifts must not come
        nearer still. side: the flying foot; feet: the samples' flying soles (N, 4, 4) when samples are not KickSamples."""
        if feet is None:
            before = []
            for s in samples:
                if s.phase == "kick" and (until is None or s.t >= until - 1e-9) or s.phase in (
                        "move_back", "lower_foot", "trunk_back", "done"):
                    break
                before.append(s)
            feet = samples.feet[:len(before)] if getattr(samples, "feet", None) is not None else \
                np.array([s.flying_foot for s in before])
        else:
            before = samples
        if len(feet) == 0:
            return Verdict(True)
        gap = foot_ball_gap(feet, ball, self.robot, self.params, side)
        limit = min(self.params.ball_clearance, float(gap[0]) - 0.002)
        hit = (feet[:, 2, 3] > 0.002) & (gap < limit)
        if not hit.any():
            return Verdict(True)
        i = int(np.argmax(hit))
        s = before[i]
        when = "in phase %s (t=%.2f s)" % (s.phase, s.t - before[0].t) if isinstance(s, KickSample) else ""
        return Verdict(False, "the lifted foot would touch the ball before the kick %s (%.3f m from it, %.3f "
                       "m kept)" % (when, max(gap[i], 0.0), self.params.ball_clearance), "ball", i / len(feet),
                       phase=s.phase if isinstance(s, KickSample) else "")

    # ---------------------------------------------------------------- the ground
    def ground_clearance(self, samples) -> Verdict:
        """The swinging flying foot's plate keeps ground_clearance above the ground (the support sole's
        plane) in the phases it swings (RISKY_PHASES): a foot tilted about its face's normal lowers its
        toe or heel by half its length times the tilt, and a leg a little behind its plan in a fast kick
        would stub it on the ground (seen: the teen's 0.27 m foot tilted 0.2 rad, 14 mm planned)."""
        swinging = [i for i, s in enumerate(samples) if s.phase in RISKY_PHASES]
        if not swinging:
            return Verdict(True)
        feet = samples.feet[swinging] if getattr(samples, "feet", None) is not None else \
            np.array([samples[i].flying_foot for i in swinging])
        lowest = plate_bottom(feet, self.robot, other_side(samples[swinging[0]].support))
        low = lowest < self.params.ground_clearance
        if not low.any():
            return Verdict(True)
        k = int(np.argmax(low))
        i = swinging[k]
        return Verdict(False, "the flying foot's plate would come within %.3f m of the ground in phase %s (t=%.2f "
                       "s; %.3f m kept: a tilted foot's toe or heel)" % (max(lowest[k], 0.0), samples[i].phase,
                                                                       samples[i].t - samples[0].t,
                                                                       self.params.ground_clearance),
                       "ground", i / len(samples), phase=samples[i].phase,
                       badness=float(self.params.ground_clearance - lowest[k]))

    # ---------------------------------------------------------------- joints and servos
    def limit_room(self, samples, angles):
        """(ok, reason, first bad sample): every planned joint stays joint_limit_margin inside its limits,
        so the stabilizer can still move the trunk (the IK would otherwise fail mid-kick and freeze the
        leg)."""
        m = self.params.joint_limit_margin
        low = angles < np.asarray(self.servos.lower_limits) + m
        high = angles > np.asarray(self.servos.upper_limits) - m
        bad = low | high
        if not bad.any():
            return True, "", -1
        i, j = np.argwhere(bad)[0]
        return False, ("%s would come within %.2f rad of its limit in phase %s, leaving the stabilizer no "
                       "room" % (self.servos.joint_names[j], m, samples[i].phase)), int(i)
