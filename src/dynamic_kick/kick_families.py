"""A family of kicks: the kicks of one foot, face, contact point and tilt, which differ only in the windup and
the run-up's turn. Every kick of a family has the same poses from the constant-speed stretch on (the
sole at the ball, entering and leaving the stretch, the follow-through's end: KickGeometry.kick_poses
but the kick-ready pose); only the trunk, which the plan holds balanced for the kick-ready pose through
the kick, differs between them. A mixin of search.FootSearch (the goal, the robot, the parameters, the
checks, the trunk model, the misses).

FootSearch.family_verdict puts those shared poses through the robot model once per family (IK, joint
limits, the legs merely apart: looser than the plan's min_leg_distance) with each trunk the trunk model
puts at the corners of the family's windups and run-up turns (and at the contact), until one passes; a
family that fails at every one cannot be kicked at any windup or turn, so
kick_order.py leaves its kicks out and a foot whose every family fails stops searching. Cached per
family: the shared poses cost one call for all of a family's kicks."""
import itertools
from dataclasses import replace

import numpy as np

from .candidates import Candidate, approaches
from .feasibility import Verdict
from .geometry import pose_matrices, pose_matrix
from .keyframes import KickGeometry

SHARED_POSES = ("contact", "contact_in", "contact_out", "end")
FAMILY_PRUNE = True         # kick_order.py leaves out the kicks of a family whose shared poses fail


def family_key(c: Candidate):
    """What the kicks of one family share (their poses from the constant-speed stretch on)."""
    return (c.face, round(c.along, 9), round(c.tilt, 9))


class KickFamilies:
    def family_verdict(self, c: Candidate) -> Verdict:
        """The robot model on the poses every kick of c's family shares, with the trunks the trunk model
        puts at the corners of the family's windups and run-up turns (the first failure's verdict when
        none passes). Cached per family and pass."""
        cache = self.__dict__.setdefault("_families", {})
        key = family_key(c)
        if key not in cache:
            cache[key] = self._shared_poses_verdict(c)
        return cache[key]

    def family_possible(self, c: Candidate) -> bool:
        """Whether c's family may have a kick (always without a robot model or the reach bound): its
        shared poses pass, on this pass's stretch or on the shorter one where a kick failing before the
        contact is retried on it (FootSearch.may_shorten, stretched_steps). A family that cannot is
        named once among the misses (its first pose that fails)."""
        if not self.pruning():
            return True
        verdict = self.family_verdict(c)
        if verdict.ok:
            return True
        if self.only_shorter(c):
            # its kicks cannot pass stage 2 here and may on the shorter stretch: kept for that
            # (FootSearch.deferred, as a kick whose poses before the contact failed) unscreened
            if len(self.deferred) < self.stretched_budget():
                self.deferred.append(c)
            return False
        missed = self.__dict__.setdefault("_families_missed", set())
        if family_key(c) not in missed:
            missed.add(family_key(c))
            self.miss(c, verdict, 0)
        return False

    def only_shorter(self, c: Candidate) -> bool:
        """Whether c's family's shared poses fail on this pass's stretch but pass on the shorter one (its
        kicks cannot pass stage 2 here; retried there, they may)."""
        if not self.pruning() or self.stretch or not self.may_shorten() or self.family_verdict(c).ok:
            return False
        shorter = self.stretched()
        return shorter.family_verdict(shorter.shortened(c)).ok

    def geometry(self, c: Candidate) -> KickGeometry:
        """KickGeometry.of for c: the family's (the ball, the direction, the contact; computed once per
        family and pass) with c's kick-ready point (its windup and run-up turn)."""
        g = self.family_geometry(c)
        return replace(g, ready_point=g.ready_surface_point(c.windup, self.params, c.approach), swing=c.swing)

    def family_geometry(self, c: Candidate) -> KickGeometry:
        """The KickGeometry c's family shares (its ready_point that of c's family's first kick asked for:
        use ready_surface_point or geometry() for a kick's own)."""
        cache = self.__dict__.setdefault("_geometries", {})
        key = family_key(c)
        if key not in cache:
            # unswung: a family's swung kicks (swing_retries.py) share its poses up to their own swing
            cache[key] = KickGeometry.of(self.goal, replace(c, swing=0.0), self.start.footprint, self.robot,
                                         self.params)
        return cache[key]

    def pruning(self) -> bool:
        return FAMILY_PRUNE and self.screening()

    def screening(self) -> bool:
        """Whether the cheap screens before stage 2 run (families, the kick-ready screen): the default
        search, with a robot model and the reach bound."""
        return self.check.servos is not None and self.engine.reach is not None and self.mode["reach_prune"]

    def _shared_poses_verdict(self, c: Candidate) -> Verdict:
        p, reach = self.params, self.engine.reach
        g = self.family_geometry(c)

        def shared_poses():
            # (the poses, their matrices, the ankles there): the same in every pass of this stretch
            four = g.kick_poses(0.0, p)
            poses = np.array([g.foot_at(g.contact_point, p.kick_height), four["contact_in"], four["contact_out"],
                              four["end"]])
            matrices = pose_matrices(poses)
            return poses, matrices, reach.ankles(self.kicking, matrices)
        shared, feet, ankles = self.screens.kept(
            ("shared poses", self.kicking, family_key(c), p.contact_radius, p.contact_margin, p.kick_height,
             p.follow_through, p.kick_speed_gain), shared_poses)
        base, gain, raised = self.trunk_model()
        # the trunk for the family's kick-ready poses at the corners of its windups and run-up turns
        # (the shortest and the longest windup the pass tries, straight and turned both ways as far as
        # it turns) and for the contact pose itself: the trunk model moves the trunk linearly with the
        # kick-ready point, so these span where the plan may hold it; the one whose hip lies nearest
        # the farthest shared pose's ankle first. The family fails only if every one fails
        windups = self.windup_candidates()
        turns = approaches(p, self.mode.get("run_up_turns", 1))
        corners = sorted({0.0, min(turns), max(turns)})
        readies = np.array([g.ready_surface_point(w, p, u) for w in (min(windups), max(windups)) for u in corners]
                           + [g.contact_point])
        readies = readies - g.contact_offset[None, :2]
        trunks = np.repeat(np.asarray(base, float)[None, :], len(readies), 0)
        trunks[:, :2] += (readies - raised[None, :2]) @ gain.T
        rotation = pose_matrix(base)[:3, :3]
        hips = trunks[:, :3] + (rotation @ reach.hip[self.kicking])[None, :]
        worst = np.max(np.linalg.norm(hips[:, None, :] - ankles[None, :, :], axis=2), axis=1)
        order = np.argsort(worst)
        # after the first, a trunk one of whose poses is beyond any the leg reaches (reach.LegReach.beyond),
        # and every later one (the worst distance sorted), fails as surely: only the first failure is
        # named, so they are not checked. The rest in one call (PoseScreens.first_passing)
        tried = [order[0]] + list(itertools.takewhile(lambda k: not worst[k] > reach.beyond, order[1:]))
        # the trunks differ from the trunk model's base only in x and y: its matrix, moved
        matrices = np.repeat(pose_matrices(np.asarray(base, float)[None, :]), len(tried), 0)
        matrices[:, :2, 3] = trunks[tried, :2]
        passing, failures = self.screens.first_passing(self.support, matrices, feet, "kick", 0.0)
        if passing is not None:
            return Verdict(True)
        v = failures[0]
        name = SHARED_POSES[min(int(v.index), len(SHARED_POSES) - 1)]
        reason = v.reason.replace(" (t=0.00 s)", "").replace("sample %d" % v.index, "the %s pose" % name)
        return Verdict(False, reason + " at every windup and run-up turn", v.kind,
                       0.25 * (1 + SHARED_POSES.index(name)), "kick")
