"""The servos' part of the feasibility checks (feasibility.Feasibility inherits it): the time a move
needs at the servos' speed limits, overloaded phases, the foot's speed through the contact with the
joints clamped to their speed limits, the run-up (a servo behind that catches up; the leg's torque
against its inertia and gravity, leg_dynamics.py), and Verdict, what every check returns.

Needs `self.params`, `self.robot` and `self.servos` (the in-process robot model, see feasibility.py;
`servos.dynamics`, a LegDynamics, for the torque checks: without it they pass)."""
from dataclasses import dataclass, field
from typing import Dict, Optional, Tuple

import numpy as np

from .geometry import pose_matrices, pose_matrix
from .kick_plan import KickPlan, KickSample, Samples
from .leg_dynamics import torque_pace
from .spline import quintic_coefficients

# how far a candidate got, for naming the one that came closest: a later stage is closer
STAGES = ("reach", "ball", "ground", "ik", "collision", "limits", "balance", "contact_speed", "servo_speed", "final", "")


@dataclass
class Verdict:
    """The outcome of checking one candidate (or some of its poses)."""
    ok: bool
    reason: str = ""
    kind: str = ""         # "" when ok, else one of STAGES
    progress: float = 0.0  # how far along the trajectory it held (0..1), or how nearly it passed
    phase: str = ""        # the phase of the failing sample, when known
    badness: float = 0.0   # how far it missed within its stage (m of leg distance, rad of room, speed)
    angles: Optional[np.ndarray] = None                       # (N, 12) when the IK reached all samples
    overload: Dict[str, Tuple[float, str]] = field(default_factory=dict)   # phase -> (ratio, joint)
    pace: Optional[float] = None   # a run-up the legs' torque cannot drive: the fraction of its pace it can
    slow: bool = False             # a joint's speed limit slows the foot through the contact (contact_swing.py)

    @property
    def closeness(self):
        return (STAGES.index(self.kind), self.progress, -self.badness)


class ServoChecks:
    def contact_verdict(self, fraction, joint, speed) -> Verdict:
        if fraction >= self.params.min_contact_speed_fraction:
            return Verdict(True)
        if joint == "the IK":   # not the servos: a pose of the run-up or the contact stretch is out of the legs' reach
            return Verdict(False, "the legs cannot reach the kick's run-up and contact stretch at %.2f m/s (the IK "
                           "finds no joint angles for a pose of it)" % speed, "contact_speed",
                           badness=self.params.min_contact_speed_fraction - fraction)
        # a fraction at or below zero: the servos would still be bringing the foot back to the run-up
        moved = ("at only %.0f%% of" % (100 * fraction) if fraction > 0 else
                 "not forward at all, against")
        return Verdict(False, "the servos would move the foot %s the %.2f m/s the kick needs through the "
                       "contact (%s is at its speed limit)" % (moved, speed, joint),
                       "contact_speed", badness=self.params.min_contact_speed_fraction - fraction, slow=True)

    def servo_time(self, support, start, end):
        """The shortest rest-to-rest quintic (peak speed 1.875 x mean) in which no leg joint moves
        faster than servo_speed_fraction of its limit, from start to end: (trunk, flying foot)
        6-vector poses in the support sole frame. 0 without servos or when a pose is out of reach
        (the checks then say so)."""
        if self.servos is None:
            return 0.0
        poses = getattr(self.servos, "pose_angles", None)     # the two poses as arrays, no sample objects
        if poses is not None:
            q = poses(support, np.array([pose_matrix(start[0]), pose_matrix(end[0])]),
                      np.array([pose_matrix(start[1]), pose_matrix(end[1])]))
        else:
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
        worst, joint = ratios.max(axis=1), ratios.argmax(axis=1)
        over = {}
        for k in np.flatnonzero(worst > 1.0):
            phase = samples[k + 1].phase
            if phase != "kick" and worst[k] > over.get(phase, (0.0,))[0]:
                over[phase] = (float(worst[k]), self.servos.joint_names[int(joint[k])])
        return over

    def servo_path_verdict(self, samples, angles) -> Verdict:
        """The legs apart on the path the servos take, not only on the one commanded: from the kick
        phase's start through move_back every joint follows the plan clamped to its speed limit (a servo
        that falls behind on the fast kick catches up while the command turns back, and carries the foot
        on past the command: an inward 1.4 m/s kick's foot came 13.5 mm from the support leg as
        commanded and touched it as the servos went). Where a joint is behind, the legs there must keep
        min_leg_distance apart too. Passes without servos or the model's leg distance."""
        distance = getattr(self.servos, "leg_distance", None)
        if distance is None or angles is None:
            return Verdict(True)
        window = [i for i, s in enumerate(samples) if s.phase in ("kick", "move_back")]
        if len(window) < 2:
            return Verdict(True)
        steps = np.asarray(self.servos.speed_limits, float)[None, :] * \
            np.maximum(np.diff([samples[i].t for i in window]), 0.0)[:, None]
        commanded = np.asarray(angles)[window]
        path = servo_path(commanded, steps)
        # where the servos keep up the commanded path's check holds: the legs' distance where they lag
        lagging = [i for i in np.flatnonzero(~(np.abs(path - commanded).max(axis=1) < 1e-3)).tolist() if i > 0]
        if not lagging:
            return Verdict(True)
        many = getattr(self.servos, "leg_distances", None)    # one call of the model for all of them
        found = many(path[lagging]) if many is not None else list(zip(*[distance(path[i]) for i in lagging]))
        for i, d, left, right in zip(lagging, *found):
            if d < self.params.min_leg_distance:
                k = window[i]
                return Verdict(False, "the servos, behind the plan at their speed limits, would bring %s and %s "
                               "within %.3f m of each other in phase %s (t=%.2f s)"
                               % (left, right, d, samples[k].phase, samples[k].t - samples[0].t), "collision",
                               k / max(len(samples), 1), phase=samples[k].phase,
                               badness=self.params.min_leg_distance - float(d))
        return Verdict(True)

    def contact_speed(self, support, trunk, contact_in, contact_out, speed, step=0.004):
        """The smallest fraction of the planned foot speed the servos (each joint clamped to its speed
        limit) give the foot through the contact, and the joint that limits it, for the stretch given
        by its two ends (6-vector poses): the foot runs straight between them at constant speed while the trunk (4x4) holds, as
        the plan has it, so no plan is needed to know it."""
        if self.servos is None:
            return 1.0, ""
        half = self.params.contact_margin / max(speed, 1e-6)
        ts = np.arange(-half, half + step / 2, step)
        u = (ts + half) / (2 * half)
        feet = pose_matrices(np.asarray(contact_in)[None, :] + u[:, None] * (np.asarray(contact_out)
                                                                             - np.asarray(contact_in))[None, :])
        return self._clamped_fraction([KickSample(t=float(t), phase="kick", support=support, trunk=trunk,
                                                  flying_foot=f, done=False) for t, f in zip(ts, feet)], step)

    def run_up_verdict(self, plan: KickPlan, step=0.004) -> Verdict:
        """The servos on the run-up to the ball (kick phase start to the contact stretch's end), from
        the plan: window_verdict."""
        window = self._run_up_window(plan, step)
        if window is None:
            return Verdict(True)
        ts, samples, angles = window
        half = self.params.contact_margin / max(plan.foot_velocity, 1e-6)
        return self.window_verdict(plan.support, plan.kicking_foot, plan.foot_velocity, ts, samples, angles,
                                   plan.t_contact - half, step)

    def kick_verdict(self, support, kicking, trunk, poses, velocity, times, step=0.004, speed=None) -> Verdict:
        """Everything the servos decide about the kick phase, without a plan, as keyframes.py plans it:
        the foot leaves the kick-ready pose at rest, meets contact_in at `velocity` (6-vector) after
        times[0] s on one quintic, runs straight at that speed to contact_out in times[1] s and stops
        at the end pose in times[2] s (poses: KickGeometry.kick_poses), the trunk (4x4) held. One call
        of the robot model for the window from the kick-ready pose to the contact stretch's end: the
        servos' speed through the contact (each joint clamped to its limit), then window_verdict. The
        whole plan's check then leaves these out (Feasibility.check)."""
        if self.servos is None:
            return Verdict(True)
        ts, samples = kick_window(support, trunk, poses, velocity, times, step)
        accelerate = times[0]
        angles = self.servos.trajectory_angles(samples)
        if speed is None:     # the kick's speed (a swung foot's sole moves faster: give it)
            speed = float(np.linalg.norm(np.atleast_2d(velocity)[0, :3]))
        if angles is None:
            return self.contact_verdict(0.0, "the IK", speed)
        first = int(np.searchsorted(ts, accelerate - 1e-12))
        verdict = self.contact_verdict(*self._clamped_fraction(samples[first:], step, angles[first:]), speed)
        if not verdict.ok:
            return verdict
        return self.window_verdict(support, kicking, speed, ts, samples, angles, accelerate, step)

    def window_verdict(self, support, kicking, speed, ts, samples, angles, stretch_start, step) -> Verdict:
        """The servos on the run-up, from the kick phase's samples (times ts, from its start at rest to
        the contact stretch's end, which starts at stretch_start) and their joint angles (None: out of
        reach). Their speed: a joint at its speed limit falls behind the plan and catches up through
        the contact, so the foot meets the ball faster than planned (a heavy leg on slow servos: the
        teen humanoid's hip pitch made a 1.27 m/s kick a 1.91 m/s ball). Refused below
        min_contact_speed_fraction of the planned speed and above 1 + half that slack (the servo's own
        lag makes the real catch-up about twice what the clamped model says). Their torque: a run-up
        that needs more acceleration than a joint's torque gives the leg (leg_dynamics: the URDF's
        effort against the inertia and gravity below the joint) comes late and slow: the stretched
        leg's far kicks met the ball at 0.73-0.82 of the speed planned; refused below min_torque_pace."""
        if angles is None:
            return self.contact_verdict(0.0, "the IK", speed)
        fraction, joint = self._tracked_fraction(support, ts, angles, stretch_start, step)
        low = self.params.min_contact_speed_fraction
        high = 1.0 + (1.0 - low) / 2
        if fraction < low:
            return self.contact_verdict(fraction, joint, speed)
        if fraction > high:
            return Verdict(False, "%s would fall behind on the run-up and catch up through the contact: the foot "
                           "would meet the ball at %.0f%% of the %.2f m/s planned" % (joint, 100 * fraction, speed),
                           "contact_speed", badness=fraction - high)
        return self._torque_verdict(kicking, speed, samples, angles, step)

    def _torque_verdict(self, side, speed, samples, angles, step) -> Verdict:
        dynamics = getattr(self.servos, "dynamics", None)
        if dynamics is None:
            return Verdict(True)
        first = 0 if self.servos.joint_names[:6] == self.robot.legs[side].joints else 6
        pace, j = torque_pace(dynamics, side, angles[:, first:first + 6], [s.trunk for s in samples], step)
        if pace >= self.params.min_torque_pace:
            return Verdict(True)
        name = self.robot.legs[side].joints[j]
        return Verdict(False, "%s's torque (%.1f N m) cannot speed the leg up as the run-up needs (%.1fx the "
                       "acceleration it gives): the foot would meet the ball late and slower than the %.2f m/s "
                       "planned" % (name, dynamics.efforts[side][j], 1.0 / pace ** 2, speed),
                       "contact_speed", badness=self.params.min_torque_pace - pace, pace=pace)

    def _run_up_window(self, plan: KickPlan, step):
        """(times, samples, angles or None) from the kick phase's start to the contact stretch's end;
        None without servos or a kick phase."""
        kick = plan.phase_times("kick")
        if self.servos is None or kick is None:
            return None
        half = self.params.contact_margin / max(plan.foot_velocity, 1e-6)
        ts = np.arange(kick[0], plan.t_contact + half + step / 2, step)
        samples = plan.samples(ts=ts)
        return ts, samples, self.servos.trajectory_angles(samples)

    def tracked_contact_fraction(self, plan: KickPlan, step=0.004):
        """The fraction of the planned foot speed through the contact that the foot gets when every leg
        joint follows the plan from the kick phase's start clamped to its speed limit, and the joint
        furthest behind through the contact: (1.0, "") without servos or a kick phase."""
        window = self._run_up_window(plan, step)
        if window is None:
            return 1.0, ""
        if window[2] is None:
            return 0.0, "the IK"
        half = self.params.contact_margin / max(plan.foot_velocity, 1e-6)
        return self._tracked_fraction(plan.support, window[0], window[2], plan.t_contact - half, step)

    def _tracked_fraction(self, support, ts, angles, stretch_start, step):
        limits = np.asarray(self.servos.speed_limits, float) * step
        over = (np.abs(np.diff(angles, axis=0)) > limits).any(axis=1)
        if not over.any():
            return 1.0, ""            # every joint keeps up: the foot runs as planned
        first = int(np.argmax(over))     # exact up to the first step a joint cannot make
        tracked = np.array(angles, float)
        tracked[first:] = servo_path(angles[first:], limits)
        i = min(int(np.searchsorted(ts, stretch_start)), len(ts) - 2)
        planned = self.servos.flying_in_support(support, angles[-1])[:3, 3] - \
            self.servos.flying_in_support(support, angles[i])[:3, 3]
        got = self.servos.flying_in_support(support, tracked[-1])[:3, 3] - \
            self.servos.flying_in_support(support, tracked[i])[:3, 3]
        lag = np.abs(angles[i:] - tracked[i:]).max(axis=0)
        joint = self.servos.joint_names[int(np.argmax(lag))] if lag.max() > 1e-9 else ""
        return float(np.dot(got, planned) / max(np.dot(planned, planned), 1e-12)), joint

    def _clamped_fraction(self, samples, step, angles=None, worst_steps=2):
        """The fraction of the planned step of the foot that it makes with every joint clamped to its
        speed limit, at the worst_steps steps where a joint exceeds its limit most (forward kinematics
        for those only), and the joint; angles: the samples' joint angles when known."""
        limits = np.asarray(self.servos.speed_limits, float) * step
        if angles is None:
            angles = self.servos.trajectory_angles(samples)
        if angles is None:
            return 0.0, "the IK"
        dq = np.diff(angles, axis=0)
        ratio = np.abs(dq) / limits
        over = ratio.max(axis=1)
        worst, joint = 1.0, ""
        for k in np.argsort(-over)[:worst_steps]:
            if over[k] <= 1.0:
                break
            prev, q = angles[k], angles[k + 1]
            support = samples[k + 1].support
            # the foot's step with every joint clamped to its speed limit, against the planned step
            clamped = prev + np.clip(dq[k], -limits, limits)
            start = self.servos.flying_in_support(support, prev)[:3, 3]
            want = self.servos.flying_in_support(support, q)[:3, 3] - start
            got = self.servos.flying_in_support(support, clamped)[:3, 3] - start
            fraction = float(np.dot(got, want) / max(np.dot(want, want), 1e-12))
            if fraction < worst:
                worst, joint = fraction, self.servos.joint_names[int(np.argmax(ratio[k]))]
        return worst, joint


def servo_path(angles, steps):
    """The joint angles (N, J) the servos reach following the commanded ones, each joint moving at most
    steps (J,) or (N-1, J) rad a step (its speed limit x the step's time), from the first."""
    steps = np.broadcast_to(np.asarray(steps, float), (len(angles) - 1, np.shape(angles)[1]))
    tracked = np.array(angles, float)
    over = (np.abs(np.diff(tracked, axis=0)) > steps).any(axis=1)
    if not over.any():
        return tracked            # every joint keeps up: the commanded path itself
    for k in range(int(np.argmax(over)) + 1, len(tracked)):     # up to the first step too large, exact
        tracked[k] = tracked[k - 1] + np.minimum(np.maximum(tracked[k] - tracked[k - 1], -steps[k - 1]), steps[k - 1])
    return tracked


def kick_window(support, trunk, poses, velocity, times, step=0.004):
    """(times from the kick phase's start, KickSamples) of the kick phase from the kick-ready pose to
    the contact stretch's end, as keyframes.py plans it (see ServoChecks.kick_verdict). velocity: the
    sole's (6-vector) through the stretch, or its two at the stretch's ends (2, 6) for a swung foot
    (contact_swing.py)."""
    accelerate, stretch, stop = times
    ts = np.arange(0.0, accelerate + stretch + step / 2, step)
    moving = np.asarray(velocity, float)
    entering, leaving = (moving, moving) if moving.ndim == 1 else moving
    segments = ((0.0, poses["ready"], 0.0 * entering, poses["contact_in"], entering, accelerate),
                (accelerate, poses["contact_in"], entering, poses["contact_out"], leaving, stretch),
                (accelerate + stretch, poses["contact_out"], leaving, poses["end"], 0.0 * leaving, stop))
    feet = np.zeros((len(ts), 6))
    for t0, a, va, b, vb, T in segments:
        c = np.stack(quintic_coefficients(np.asarray(a, float), va, np.zeros(6), np.asarray(b, float), vb, np.zeros(6),
                                          T), axis=1)     # (6 axes, 6): the axes at once
        on = ts >= t0 - 1e-12
        s = (ts[on] - t0)[:, None]        # the six axes at once, Horner's rule (as numpy.polyval)
        feet[on] = c[:, 0] + s * (c[:, 1] + s * (c[:, 2] + s * (c[:, 3] + s * (c[:, 4] + s * c[:, 5]))))
    feet = pose_matrices(feet)
    return ts, Samples([KickSample(t=float(t), phase="kick", support=support, trunk=trunk, flying_foot=f, done=False)
                        for t, f in zip(ts, feet)], np.repeat(np.asarray(trunk, float)[None], len(ts), axis=0), feet)
