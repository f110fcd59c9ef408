"""Stage 2 of the search (search.py) and its retries: the kick's poses with the trunk the plan holds
through the kick, the servos on the kick phase (kick_poses); the run-up turned where the kick-ready pose
fails, lengthened where the legs' torque cannot drive it. A mixin of search.FootSearch, which provides
the goal, the robot, the parameters, the checks, the balanced trunks, the trunk model and the misses."""
from dataclasses import replace

import numpy as np

from .candidates import Candidate, approaches
from .com_shift import com_verdict
from .contact_swing import stretch_velocities
from .feasibility import Verdict
from .geometry import pose_matrix
from .keyframes import KickGeometry, kick_times
from .kick_plan import KickSample
from .swing_retries import keep as keep_for_swing

TURNS_TRIED = 2                         # turned run-ups tried per kick whose kick-ready pose failed
# a kick whose kick-ready pose fails with the trunk model's trunk and the legs merely apart is refused
# without stage 2's balanced trunk (screened_kick_poses)
READY_SCREEN = True


class RunUpRetries:
    def screen(self, base: Candidate):
        """Stage 2 for one kick, with its retries: (kick, geometry, verdict) — the run-up turned where
        the kick-ready pose fails, lengthened where the legs' torque cannot drive it."""
        geometry = self.geometry(base)
        verdict = self.screened_kick_poses(base, geometry)
        if not verdict.ok and verdict.phase == "windup":
            # the kick-ready pose failed (inside the other leg, beyond the reach): the run-up
            # turned, the turn that brings the kick-ready point nearest the hip first
            self.ready_misses += 1
            for turned in self.turned_run_ups(base, geometry):
                again = self.screened_kick_poses(turned, geometry)
                if again.ok:
                    return turned, geometry, again
                self.miss(turned, again, 1)
        if not verdict.ok and verdict.pace is not None and self.mode["reach_prune"]:
            # the run-up too short for the legs' torque: at the same foot speed its acceleration
            # falls as the run-up grows (v^2 / 2s), its pace as the square root of that
            longer = self.longer_run_up(base, verdict.pace)
            again = self.kick_poses(longer, geometry)
            if again.ok:
                return longer, geometry, again
            self.miss(longer, again, 1)
        if not verdict.ok:
            keep_for_swing(self, base, verdict)     # tried last, swung through the contact (swing_retries.py)
        return base, geometry, verdict

    def screened_kick_poses(self, c: Candidate, g: KickGeometry):
        """kick_poses, unless the kick-ready pose fails the robot model with the trunk model's trunk and
        the legs merely apart (READY_SCREEN: no balanced trunk, no other pose, no servos for a kick whose
        kick-ready pose the leg cannot take or the legs cannot pass)."""
        if READY_SCREEN and self.screening() and not self.first_kick():
            passes, probe = self.probe(c, apart=0.0)
            if not passes:
                return Verdict(False, probe.reason.replace(" (t=0.00 s)", ""), probe.kind, 0.0, "windup",
                               badness=max(0.0, -(probe.distance or 0.0)))
        return self.kick_poses(c, g)

    def longer_run_up(self, c: Candidate, pace):
        """The kick with the run-up (kick-ready point to the constant-speed stretch) long enough for the
        pace the legs' torque allows (default search only: the exhaustive one has the windups in its
        grid)."""
        p = self.params
        stretch = p.contact_radius + p.contact_margin
        run_up = max(c.windup - stretch, 0.005) * (p.min_torque_pace / max(pace, 1e-3)) ** 2 * 1.1
        return replace(c, windup=stretch + run_up)

    def turned_run_ups(self, c: Candidate, g: KickGeometry):
        """The kick with its run-up turned by the default search's turns (candidates.approaches): the
        TURNS_TRIED whose kick-ready points lie nearest the flying leg's hip, nearest first (default
        search only: the exhaustive one has the turns in its grid)."""
        turns = [u for u in approaches(self.params, self.mode["run_up_turns"]) if abs(u - c.approach) > 1e-9]
        if not turns or self.engine.reach is None:
            return []
        base, _gain, _raised = self.trunk_model()
        hip = pose_matrix(base)[:3, :3] @ self.engine.reach.hip[self.kicking] + np.asarray(base[:3])
        ready = [g.ready_surface_point(c.windup, self.params, u) for u in turns]
        order = np.argsort([np.linalg.norm(r - hip[:2]) for r in ready])[:TURNS_TRIED]
        return [replace(c, approach=turns[i]) for i in order]

    def kick_poses(self, c: Candidate, g: KickGeometry) -> Verdict:
        """Stage 2: the kick's poses with the trunk the plan holds through the kick (IK, limits, the
        legs' collision), then the servos on the kick phase (ServoChecks.kick_verdict: their speed
        through the contact, on the run-up, the leg's torque), exact for the plan."""
        if self.check.servos is None:
            return Verdict(True)
        poses = g.kick_poses(c.windup, self.params, c.approach)
        trunk = pose_matrix(self.balance(poses["ready"])[0])
        samples = [KickSample(t=0.0, phase="windup" if name == "ready" else "kick", support=self.support,
                              trunk=trunk, flying_foot=pose_matrix(pose), done=False)
                   for name, pose in poses.items()]
        verdict = self.check.poses(samples)
        verdict.reason = verdict.reason.replace(" (t=0.00 s)", "")
        if not verdict.ok:
            return verdict
        if self.engine.com_model is not None and self.params.com_margin > 0.0:
            verdict = com_verdict(self.engine.com_model, self.robot, self.params, self.support, trunk,
                                  {name: s.flying_foot for name, s in zip(poses, samples)})
            if not verdict.ok:
                return verdict
        # the kick phase as keyframes.py plans it: from rest at the kick-ready pose, the trunk held
        # the sole's velocities entering and leaving the stretch (the same twice unless it is swung)
        velocity = np.array(stretch_velocities(g, poses, self.params))
        return self.check.kick_verdict(self.support, self.kicking, trunk, poses, velocity,
                                       kick_times(c.windup, g.foot_velocity, self.params, c.approach),
                                       speed=g.foot_velocity)
