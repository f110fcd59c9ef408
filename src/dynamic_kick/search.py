"""The search for one foot's kick: candidates (candidates.py) screened cheapest first, so that few of
them cost a whole trajectory.

  1. reach: the kick's poses (kick-ready, through the contact, the follow-through) against the leg's
     span hip-to-ankle (reach.py), no inverse kinematics;
  2. kick poses: the same poses with the trunk balanced for the kick-ready pose (as the plan holds it
     through the kick) in one call to the robot model: IK, joint limits, the legs' self-collision,
     room at the limits; the joints' speed through the contact against the servos;
  3. path: the lifted foot's way to the kick-ready point (straight segments between rest keyframes
     from a standing start) against the ball;
  4. the whole plan: keyframes.py's splines, every sample through feasibility.py, phases slowed where
     the servos lag; the configured reachability check has the last word.
Stages 2 and 3 only check poses the plan passes through: they reject nothing the whole check would
pass. Stage 1 and the limit on whole-plan checks are the default search's; the exhaustive search
(`search="exhaustive"`) drops both and tries denser windups, contact points and heights.

One FootSearch is the data of one planning call for one foot (balanced trunks, the closest miss);
the engine holds only the robot model and the parameters."""
from dataclasses import dataclass
from typing import Optional

import numpy as np

from .candidates import Candidate, paths, windup_waypoints
from .candidates import kicks as candidate_kicks
from .feasibility import Verdict
from .geometry import pose_matrices, pose_matrix
from .keyframes import KickGeometry, raised_pose
from .kick_plan import KickSample

# the two searches: how dense the candidates, whether the reach bound prunes, how many whole plans
SEARCHES = {
    "default": dict(windups=dict(count=9, longest=3.0), offsets=5, tilts=3, heights=3, reach_prune=True,
                    full_checks=8),
    "exhaustive": dict(windups=dict(count=19, longest=5.0), offsets=9, tilts=5, heights=5, reach_prune=False,
                       full_checks=None),
}
REACH_TOLERANCE = 0.005   # m beyond the leg's span that the reach bound still lets through
COMFORTABLE_STRETCH = 0.9  # of the leg's span: kicks that stretch it less are tried in the configured order


@dataclass
class Start:
    """Where a plan starts: the footprint in the support frame, the first keyframes (time, pose[, vel,
    acc]), the first phase, the CoM's offset from base_link standing and now."""
    footprint: np.ndarray
    t0: float
    trunk: list
    foot: list
    first_phase: int
    com_bias: np.ndarray
    bias_now: Optional[np.ndarray] = None


def describe(c: Candidate, front: bool):
    edge = "toe" if front else "side"
    where = "the %s's middle" % edge if abs(c.along) < 1e-9 else "%.0f mm off the %s's middle" % (
        1000 * abs(c.along), edge)
    path = {"direct": "straight", "sideways_first": "sideways first",
            "forward_first": "forward/back first"}[c.via]
    tilt = ", tilted %.2f rad" % c.tilt if c.tilt else ""
    return "windup %.2f m, contact %s%s, foot up to %.2f m, %s" % (c.windup, where, tilt, c.rise, path)


class FootSearch:
    def __init__(self, engine, goal, kicking, start: Start, search="default"):
        self.engine, self.goal, self.kicking, self.start = engine, goal, kicking, start
        self.robot, self.params = engine.robot, engine.params
        self.mode = SEARCHES[search]
        self.check = engine.feasibility()
        self.support = "right" if kicking == "left" else "left"
        self._balanced = {}
        self.best = None            # (closeness, candidate, verdict) of the closest miss
        self.full_checks = 0
        side = 1.0 if kicking == "left" else -1.0
        self.home = np.array([0.0, side * self.params.foot_distance, 0.0, 0.0, 0.0, 0.0])
        self.front = abs(goal.kick_yaw) <= np.pi / 4 + 1e-6

    def balance(self, foot):
        """The balanced trunk (pose, CoM bias) for a flying foot pose, computed once per pose."""
        key = tuple(np.round(np.asarray(foot, float), 7))
        if key not in self._balanced:
            p = self.params
            over_support = np.array([0.0, 0.0, p.trunk_height, 0.0, p.trunk_pitch, 0.0])
            self._balanced[key] = self.engine.balanced_trunk(self.support, over_support, foot,
                                                             self.start.com_bias)
        return self._balanced[key]

    def miss(self, candidate, verdict: Verdict):
        if self.best is None or verdict.closeness > self.best[0]:
            self.best = (verdict.closeness, candidate, verdict)

    def reason(self):
        if self.best is None:
            return "no candidate to try"
        _, c, v = self.best
        return "%s (closest: %s)" % (v.reason, describe(c, self.front))

    # ---------------------------------------------------------------- the search
    def run(self):
        """(plan, "") for the first candidate that passes, or (None, the closest miss's reason)."""
        p, s = self.params, self.start
        for base in self.ranked_kicks():
            geometry = KickGeometry.of(self.goal, base, s.footprint, self.robot, p)
            verdict = self.kick_poses(base, geometry)
            if not verdict.ok:
                self.miss(base, verdict)
                continue
            for c in paths(base, p, self.mode["heights"]):
                verdict = self.path(c, geometry)
                if not verdict.ok:
                    self.miss(c, verdict)
                    continue
                plan, verdict = self.whole(c)
                if plan is not None:
                    return plan, ""
                if self.mode["full_checks"] is not None and self.full_checks >= self.mode["full_checks"]:
                    return None, self.reason()
                if verdict.phase in ("trunk_to_support", "kick"):
                    break       # the same for every path of this windup and contact point
        return None, self.reason()

    def ranked_kicks(self):
        """The kicks (windup, contact point, tilt; path and rise still open) in the order to try.
        Default search: those beyond the leg's span (the trunk where balancing will put it) are left
        out, those that stretch the leg comfortably come first in the configured order (the configured
        windup, the edge's middle, flat), then the others, least stretched first; exhaustive: every
        one, in the configured order."""
        p, reach = self.params, self.engine.reach
        kicks = candidate_kicks(self.goal, self.kicking, self.robot, p, self.engine.windup_candidates(),
                                self.mode["offsets"], self.mode["tilts"])
        if not self.mode["reach_prune"] or reach is None:
            return kicks
        spans = self.kick_spans(kicks)                   # (candidates, 4 poses)
        worst = np.argmax(spans, axis=1)
        names = ("ready", "contact in", "contact out", "end")
        ranked = []
        for order, (c, span, k) in enumerate(zip(kicks, spans, worst)):
            if span[k] > reach.span_max + REACH_TOLERANCE:
                self.miss(c, Verdict(False, "the %s leg would have to reach %.3f m from hip to ankle at the %s "
                                     "pose, it spans %.3f m" % (self.kicking, span[k], names[k], reach.span_max),
                                     "reach", reach.span_max / span[k]))
                continue
            # within COMFORTABLE_STRETCH of the span the configured order holds; beyond, the stretch
            ranked.append((max(span[k] / reach.span_max, COMFORTABLE_STRETCH), order, c))
        return [c for _cost, _order, c in sorted(ranked)]

    def kick_spans(self, kicks):
        """Hip-to-ankle distances (candidates, 4) of the kick's poses (KickGeometry.kick_poses: ready,
        contact in, contact out, end) with the trunk where the trunk model puts it for the kick-ready
        pose; all candidates at once (numpy)."""
        p, reach = self.params, self.engine.reach
        contact = {}                                    # (along, tilt) -> the four poses at windup 0
        rows, windups = [], np.array([c.windup for c in kicks])
        for c in kicks:
            key = (c.along, c.tilt)
            if key not in contact:
                g = KickGeometry.of(self.goal, c, self.start.footprint, self.robot, p)
                four = g.kick_poses(0.0, p)
                contact[key] = (np.array([four["ready"], four["contact_in"], four["contact_out"], four["end"]]),
                                g.direction)
            rows.append(contact[key][0])
        poses = np.array(rows)                                          # (n, 4, 6)
        # the kick-ready pose lies `windup` behind the ball: Eq. (2)
        poses[:, 0, :2] -= windups[:, None] * contact[(kicks[0].along, kicks[0].tilt)][1][None, :]
        feet = pose_matrices(poses.reshape(-1, 6)).reshape(len(kicks), 4, 4, 4)
        ankles = np.einsum("nkij,j->nki", feet[:, :, :3, :3], reach.ankle[self.kicking]) + feet[:, :, :3, 3]
        base, gain, raised = self.trunk_model()
        trunk = pose_matrix(base)
        hips = (trunk[:3, :3] @ reach.hip[self.kicking] + trunk[:3, 3])[None, :].repeat(len(kicks), 0)
        hips[:, :2] += (poses[:, 0, :2] - raised[None, :2]) @ gain.T
        return np.linalg.norm(ankles - hips[:, None, :], axis=2)

    def trunk_model(self):
        """(trunk pose at the raised foot, gain, raised foot pose): balancing puts the trunk at
        trunk + gain @ (foot xy - raised xy) for a flying foot elsewhere, nearly (three balanced
        trunks; the CoM follows the leg's mass nearly linearly)."""
        raised = self.home + [0, 0, self.params.foot_rise, 0, 0, 0]
        base = np.array(self.balance(raised)[0], float)
        gain = np.zeros((2, 2))
        for axis in (0, 1):
            moved = raised.copy()
            moved[axis] += 0.1
            gain[:, axis] = (self.balance(moved)[0][:2] - base[:2]) / 0.1
        return base, gain, raised

    def kick_poses(self, c: Candidate, g: KickGeometry) -> Verdict:
        """Stage 2: the kick's poses with the trunk the plan holds through the kick (IK, limits, the
        legs' collision), and the servos' speed along the straight stretch through the contact."""
        if self.check.servos is None:
            return Verdict(True)
        poses = g.kick_poses(c.windup, self.params)
        trunk = pose_matrix(self.balance(poses["ready"])[0])
        samples = [KickSample(t=0.0, phase="windup" if name == "ready" else "kick", support=self.support,
                              trunk=trunk, flying_foot=pose_matrix(pose), done=False)
                   for name, pose in poses.items()]
        verdict = self.check.poses(samples)
        verdict.reason = verdict.reason.replace(" (t=0.00 s)", "")
        if not verdict.ok:
            return verdict
        fraction, joint = self.check.contact_speed(self.support, trunk, poses["contact_in"], poses["contact_out"],
                                                   g.foot_velocity)
        return self.check.contact_verdict(fraction, joint, g.foot_velocity)

    def path(self, c: Candidate, g: KickGeometry) -> Verdict:
        """Stage 3: the lifted foot's way to the kick-ready point against the ball (the segments between
        rest keyframes are straight; a foot already moving when replanned is left to the whole check)."""
        s, p = self.start, self.params
        here = np.asarray(s.foot[-1][1], float)
        moving = len(s.foot[-1]) > 2 and np.any(np.abs(np.asarray(s.foot[-1][2], float)) > 1e-9)
        ready = g.kick_poses(c.windup, p)["ready"]
        points = [here]
        if s.first_phase <= 1:
            points.append(raised_pose(here, c.rise, g.ball, self.robot, p))
        points += windup_waypoints(c.via, points[-1], ready, c.rise)
        first = 1 if moving else 0
        u = np.linspace(0.0, 1.0, 12)
        feet = [a + (b - a) * x for a, b in zip(points[first:], points[first + 1:]) for x in u]
        if not feet:
            return Verdict(True)
        return self.check.ball_clearance(g.ball, feet, pose_matrices(feet))

    def whole(self, c: Candidate):
        """Stage 4: (plan, verdict), the plan slowed where the servos lag; (None, verdict) with the miss
        recorded when it fails."""
        self.full_checks += 1
        slow = {}
        for _ in range(4):
            plan = self.engine.build(self.goal, c, self.start, slow, balance=self.balance)
            samples = plan.samples()
            verdict = self.check.check(plan, samples, contact_checked=self.check.servos is not None)
            if verdict.overload:
                for name, (ratio, _joint) in verdict.overload.items():
                    slow[name] = slow.get(name, 1.0) * ratio * 1.05
                continue
            if verdict.ok:
                verdict = self.check.final_word(samples)
                if verdict.ok:
                    return plan, verdict
            break
        self.miss(c, verdict)
        return None, verdict
