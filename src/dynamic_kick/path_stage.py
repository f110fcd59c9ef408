"""Stage 3 of the search (search.py): the lifted foot's way to the kick-ready point and back, against
the ball and through the robot model, without a whole plan. A mixin of search.FootSearch, which provides
the goal, the robot, the parameters, the start, the checks, the balanced trunks and the stance."""
from dataclasses import replace

import numpy as np

from .ball import raised_pose
from .candidates import Candidate, back_paths, windup_waypoints
from .feasibility import Verdict
from .geometry import pose_matrices, pose_matrix
from .keyframes import KickGeometry, foot_distance, rest_time
from .kick_plan import KickSample

PATH_STEPS = np.linspace(0.0, 1.0, 9)   # where along a straight segment the path stage looks for the ball
PATH_SAMPLES = 8                        # poses per segment the path stage checks with the robot model


def quintic_profile(u):
    """Where a rest-to-rest quintic is at the fraction u of its time (0..1 of the way)."""
    u = min(max(float(u), 0.0), 1.0)
    return u * u * u * (10.0 - 15.0 * u + 6.0 * u * u)


class PathStage:
    def path(self, c: Candidate, g: KickGeometry, screen=True):
        """Stage 3: (verdict, candidate with its move_back path) for the lifted foot's way to the
        kick-ready point and back. Between rest keyframes the foot moves straight; over a phase the
        trunk runs one rest-to-rest profile from its pose at the phase's start to its pose at the end,
        so the poses in between follow from the waypoints and the legs' durations (exactly for one
        segment; for more, the durations the distances give, which the servos rarely stretch): the way
        there against the ball, the raise, the windup and the way back through the robot model (IK,
        limits, the legs' collision). A foot already moving when replanned is left to the whole check, and
        so is the robot model of a path that the whole check is to screen (screen=False)."""
        s, p = self.start, self.params
        here = np.asarray(s.foot[-1][1], float)
        moving = len(s.foot[-1]) > 2 and np.any(np.abs(np.asarray(s.foot[-1][2], float)) > 1e-9)
        poses = g.kick_poses(c.windup, p, c.approach)
        points = [here]
        if s.first_phase <= 1:
            points.append(raised_pose(here, c.rise, g.ball, self.robot, p, c.kicking))
        windup = windup_waypoints(c.via, points[-1], poses["ready"], c.rise)
        points += windup
        first = 1 if moving else 0
        if c.approach:
            points.append(poses["contact_in"])    # a turned run-up comes in from the side: on its way too
        feet = [a + (b - a) * x for a, b in zip(points[first:], points[first + 1:]) for x in PATH_STEPS]
        if feet:
            v = self.check.ball_clearance(g.ball, feet, c.kicking, pose_matrices(feet))
            if not v.ok:
                return v, c
        if self.check.servos is None or moving or not screen:
            return Verdict(True), c
        ready_trunk = self.balance(poses["ready"])[0]
        phases = []                                   # (phase, foot waypoints from the start, trunk from, to)
        if s.first_phase <= 1:
            raised = points[1]
            phases.append(("raise_foot", [points[0], raised], self.balance(points[0])[0], self.balance(raised)[0]))
        start = points[-len(windup) - 1]
        phases.append(("windup", [start] + windup, self.balance(start)[0], ready_trunk))
        v = self.phases(phases)
        if not v.ok:
            return v, c
        raised_home = self.home + [0, 0, p.foot_rise, 0, 0, 0]
        back_trunk = self.balance(raised_home)[0]
        for back in back_paths(c):
            way = [poses["end"]] + windup_waypoints(back, poses["end"], raised_home, c.rise)
            v = self.phases([("move_back", way, ready_trunk, back_trunk)])
            if v.ok:
                return v, replace(c, back=back)
        return v, c

    def phases(self, phases) -> Verdict:
        """The robot model (one call) on poses through phases given as (name, the foot's rest waypoints,
        trunk at the start, trunk at the end): the foot's legs timed by their distances at foot_speed."""
        p = self.params
        samples = []
        for name, way, ta, tb in phases:
            legs = [rest_time(foot_distance(a, b), p.foot_speed, p.min_phase_time) for a, b in zip(way, way[1:])]
            ends = np.cumsum(legs) / sum(legs)
            for u in np.linspace(0.0, 1.0, PATH_SAMPLES * len(legs) + 1)[1:]:
                k = min(int(np.searchsorted(ends, u - 1e-12)), len(legs) - 1)
                u0 = ends[k - 1] if k else 0.0
                x = quintic_profile((u - u0) / (ends[k] - u0))
                samples.append(KickSample(t=0.0, phase=name, support=self.support,
                                          trunk=pose_matrix(ta + (tb - ta) * quintic_profile(u)),
                                          flying_foot=pose_matrix(way[k] + (way[k + 1] - way[k]) * x), done=False))
        if not samples:
            return Verdict(True)
        v = self.check.poses(samples)
        v.reason = v.reason.replace(" (t=0.00 s)", "")
        return v
