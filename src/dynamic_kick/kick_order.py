"""The order in which a foot's search tries its kicks (face, windup, contact point, tilt, run-up turn): a mixin of
search.FootSearch, which provides the goal, the robot, the parameters, the robot model's checks, the
balanced trunk and the misses so far.

Exhaustive search: every kick of the dense grid in the configured order. Default: the kicks beyond the
leg's span are left out; the configured order's first comfortable kick first; then the kicks farthest
from all tried (what stops a kick changes little between neighbours), those whose kick-ready pose passes
a probe of the robot model first; after EXPLORE kicks, by turns between the grid's points next to the
kick that nearly passed and on the grid nearest the closest miss."""
import itertools
from dataclasses import replace

import numpy as np

from .candidates import Candidate, approaches
from .candidates import kick_groups
from .candidates import kicks as candidate_kicks
from .feasibility import Verdict
from .geometry import pose_matrices, pose_matrix
from .kick_families import family_key

REACH_TOLERANCE = 0.02    # m beyond the leg's span that the reach bound lets through (the trunk model errs by mm)
PROBE_AFTER = 3   # kicks tried before the next ones are probed first (KickOrder.probe)
PROBES_PER_KICK = 6   # probes at most before each kick while spreading out
EXPLORE = 16      # kicks spread over the candidates before the search stays near the closest miss
COMFORTABLE_STRETCH = 0.9  # of the leg's span: kicks that stretch it less are tried in the configured order


def kick_key(c: Candidate):
    """What makes a kick a kick (its path and rise aside)."""
    return (c.face, c.windup, c.along, c.tilt, c.approach)


class KickOrder:
    def ranked_kicks(self):
        """The kicks (face, windup, contact point, tilt; path and rise still open) in the order to try.
        Exhaustive: every one, in the configured order. Default: those beyond the leg's span (the trunk
        where balancing will put it) are left out; the first is the configured order's first that
        stretches the leg comfortably; every next one is the candidate farthest from all tried so far
        (in face, windup, contact point and tilt), less stretched ones preferred: what stops a kick
        (the legs meeting at the kick-ready point, the servos at the contact) changes little between
        neighbours, so the search spreads out instead of trying one neighbourhood through; after
        EXPLORE kicks it tries those nearest the closest miss so far."""
        p, reach = self.params, self.engine.reach
        groups = kick_groups(self.goal, self.kicking, self.robot, p, self.windup_candidates(),
                             self.mode["offsets"], self.mode["tilts"], self.mode["approaches"])
        if self.stretch:
            groups = ([replace(c, stretch=self.stretch) for c in group] for group in groups)
        head = next(groups, [])                          # candidate_kicks' first run

        def every_kick():                                # candidate_kicks, the first run's objects first
            return head + [c for group in groups for c in group]
        if not self.mode["reach_prune"] or reach is None:
            yield from every_kick()
            return
        # the configured order's first kick, when it stretches the leg comfortably, is the first to try
        # whatever the others' spans: in the first pass (whose first kick mostly passes) it is tried
        # before they are computed (a first kick that passes costs no span but its own and its run's,
        # and no candidate but its run's is made)
        first = self._first_comfortable(head) if not self.variant else None
        if first is not None:
            yield first
        kicks = every_kick()
        spans = self.kick_spans(kicks)                   # (candidates, 4 poses)
        worst = np.argmax(spans, axis=1)
        names = ("ready", "contact in", "contact out", "end")
        kept = []
        for c, span, k in zip(kicks, spans, worst):
            if span[k] > reach.span_max + REACH_TOLERANCE:
                self.miss(c, Verdict(False, "the %s leg would have to reach %.3f m from hip to ankle at the %s "
                                     "pose, it spans %.3f m" % (self.kicking, span[k], names[k], reach.span_max),
                                     "reach", reach.span_max / span[k]))
            else:
                kept.append((c, span[k] / reach.span_max))
        if not kept:
            return
        features = self.features([c for c, _ in kept])
        excess = np.array([self._excess(r) for _, r in kept])
        untried = np.ones(len(kept), bool)
        nearest = np.full(len(kept), np.inf)
        penalty = excess.copy()
        probed = np.zeros(len(kept), bool)
        index = {kick_key(c): k for k, (c, _) in enumerate(kept)}
        i = int(np.argmax(excess == excess.min()))     # the configured order's first, least stretched
        tried_first = [k for k, (c, _) in enumerate(kept) if c is first]
        if tried_first and tried_first[0] != i:
            untried[tried_first[0]] = False               # (the spans disagree in the last bit: both tried)
        for n in range(len(kept)):
            untried[i] = False
            if not (n == 0 and kept[i][0] is first):
                yield kept[i][0]
            if not untried.any():
                break
            nearest = np.minimum(nearest, np.linalg.norm(features - features[i], axis=1))
            if n + 1 >= EXPLORE:
                break
            for _ in range(PROBES_PER_KICK if n + 1 >= PROBE_AFTER else 0):
                # the easy kicks did not pass: the next one's kick-ready pose through the robot model
                # first (the trunk where the trunk model puts it); a kick it fails goes to the back
                i = int(np.argmax(np.where(untried, nearest - 0.5 * penalty, -np.inf)))
                if probed[i]:
                    break
                probed[i] = True
                if not self.probe(kept[i][0])[0]:
                    penalty[i] += 2.0
            i = int(np.argmax(np.where(untried, nearest - 0.5 * penalty, -np.inf)))
        # then near the closest miss so far, by turns between the grid's points (what stops it there is
        # nearly overcome: the legs a few mm too close, a joint a little short of room) and on the grid
        tried = {kick_key(c) for (c, _), t in zip(kept, untried) if not t}
        steps = self.grid_steps([c for c, _ in kept])
        bounds = {face: {axis: (min(getattr(c, axis) for c, _ in kept if c.face == face),
                                max(getattr(c, axis) for c, _ in kept if c.face == face))
                         for axis in ("windup", "along", "tilt", "approach")}
                  for face in {c.face for c, _ in kept}}
        between = True
        while True:
            c = self.refinement(tried, steps, bounds) if between else None
            between = not between
            if c is not None:
                tried.add(kick_key(c))
                if self.kick_spans([c])[0].max() <= reach.span_max + REACH_TOLERANCE:
                    yield c
                continue
            if not untried.any():
                return
            best = index.get(kick_key(self.best[1])) if self.best is not None else None
            score = (-np.linalg.norm(features - features[best], axis=1) if best is not None else nearest) - 0.5 * penalty
            i = int(np.argmax(np.where(untried, score, -np.inf)))
            untried[i] = False
            tried.add(kick_key(kept[i][0]))
            yield kept[i][0]

    def _first_comfortable(self, kicks):
        """The configured order's first kick that stretches the leg comfortably (excess 0), if one of the
        order's first run of kicks (the first face, windup and run-up turn) does (their spans only: the
        first, then the rest of them), else None. It is the order's first kick whatever the others' spans."""
        group = list(itertools.takewhile(lambda c: (c.face, c.windup, c.approach) == (
            kicks[0].face, kicks[0].windup, kicks[0].approach), kicks))
        for part in (group[:1], group[1:]):
            if not part:
                continue
            spans = self.kick_spans(part)
            for c, span in zip(part, spans):
                if self._excess(span[int(np.argmax(span))] / self.engine.reach.span_max) == 0.0:
                    return c
        return None

    @staticmethod
    def _excess(stretch) -> float:
        """How far a kick stretches the leg beyond COMFORTABLE_STRETCH (0: comfortably), from the largest
        of its poses' spans as a fraction of the leg's span."""
        return max(0.0, stretch - COMFORTABLE_STRETCH) / (1.0 - COMFORTABLE_STRETCH)

    def grid_steps(self, kicks):
        """The grid's spacing in windup, contact point and tilt."""
        def step(values):
            v = np.unique(np.round(values, 9))
            return float(np.min(np.diff(v))) if len(v) > 1 else 0.0
        return {"windup": step([c.windup for c in kicks]), "along": step([c.along for c in kicks]),
                "tilt": step([c.tilt for c in kicks]), "approach": step([c.approach for c in kicks])}

    def refinement(self, tried, steps, bounds):
        """The next untried kick between the grid's points next to the kick that nearly passed (a half,
        then a quarter of a step along each axis, within the grid's bounds for its face), or None."""
        if self.near is None or self.near[1].face not in bounds:
            return None
        b = self.near[1]
        bounds = bounds[b.face]
        for fraction in (0.5, 0.25):
            for axis in ("along", "tilt", "windup", "approach"):
                for sign in (1.0, -1.0):
                    value = getattr(b, axis) + sign * fraction * steps[axis]
                    lo, hi = bounds[axis]
                    if steps[axis] <= 0 or not lo - 1e-9 <= value <= hi + 1e-9:
                        continue
                    c = replace(b, via="direct", rise=self.params.foot_rise, back="", **{axis: float(value)})
                    if kick_key(c) not in tried:
                        return c
        return None

    def probe(self, c: Candidate, apart=None):
        """(passes, TrajectoryCheck): whether the kick's kick-ready pose passes the robot model (IK,
        limits, the legs min_leg_distance or `apart` apart) with the trunk the trunk model expects (no
        balancing: a few mm off, so for the order, or with the legs merely apart as a screen:
        kick_retries.READY_SCREEN). One call per kick: the check at min_leg_distance says it for any
        lesser distance (a collision names how near the legs came)."""
        cache = self.__dict__.setdefault("_probes", {})
        key = kick_key(c)
        if key not in cache:
            p = self.params
            base, gain, raised = self.trunk_model()
            ready = self.family_geometry(c).ready_pose(c.windup, p, c.approach)
            trunk = np.array(base, float)
            trunk[:2] += gain @ (ready[:2] - raised[:2])
            cache[key] = self.screens.validate_poses(self.support, pose_matrix(trunk)[None],
                                                     pose_matrix(ready)[None], "windup", p.min_leg_distance)
        check = cache[key]
        if check.ok or apart is None:
            return check.ok, check
        return check.kind == "collision" and check.distance is not None and check.distance >= apart, check

    def contact_possible(self) -> bool:
        """Whether any kick of this pass (face, contact point, tilt of the mode's grid) can have the flying
        sole at the ball at the moment of contact in the robot model (IK, joint limits, the legs merely
        apart: looser than the plan's min_leg_distance), the trunk where the trunk model puts it: the
        reach bound of tools/reach_bound.py as a gate. A pass whose every contact pose fails cannot find
        a kick (no windup, run-up, speed or timing changes that pose), so it is skipped (feet_search.py).
        Cached; without a robot model, or in the exhaustive search, always True."""
        if getattr(self, "_contact_possible", None) is None:
            self._contact_possible = True
            if self.check.servos is not None and self.mode["reach_prune"]:
                p = self.params
                base, gain, raised = self.trunk_model()
                self._contact_possible = False
                seen = set()
                for c in candidate_kicks(self.goal, self.kicking, self.robot, p, [p.windup_distance],
                                         self.mode["offsets"], self.mode["tilts"]):
                    if (c.face, c.along, c.tilt) in seen:
                        continue
                    seen.add((c.face, c.along, c.tilt))
                    g = self.family_geometry(c)
                    contact = g.foot_at(g.contact_point, p.kick_height)
                    trunk = np.array(base, float)
                    trunk[:2] += gain @ (contact[:2] - raised[:2])
                    if self.screens.validate_poses(self.support, pose_matrix(trunk)[None],
                                                   pose_matrix(contact)[None], "kick", 0.0).ok:
                        self._contact_possible = True
                        break
        return self._contact_possible

    def features(self, kicks):
        """Each kick's place in the candidate space, every axis scaled to about 0..1."""
        p = self.params
        w = np.array([c.windup for c in kicks])
        half = max(self.robot.sole_length, self.robot.sole_width) / 2
        return np.column_stack([
            np.array([c.face != kicks[0].face for c in kicks], float),
            (w - w.min()) / max(w.max() - w.min(), 1e-9),
            0.5 * np.array([c.along for c in kicks]) / half,
            0.5 * np.array([c.tilt for c in kicks]) / max(p.max_foot_tilt, 1e-9),
            0.5 * np.array([c.approach for c in kicks]) / max(p.max_run_up_turn, 1e-9)])

    def kick_spans(self, kicks):
        """Hip-to-ankle distances (candidates, 4) of the kick's poses (KickGeometry.kick_poses: ready,
        contact in, contact out, end) with the trunk where the trunk model puts it for the kick-ready
        pose; all candidates at once (numpy). The four poses' ankles are computed once per family and
        pass (kick_families.py: face, contact point, tilt); a kick's windup and run-up turn only move its
        kick-ready pose, and so its ankle, horizontally."""
        p, reach = self.params, self.engine.reach
        if not kicks:
            return np.zeros((0, 4))
        def family_ankles(c):
            # (its kick-ready pose at windup 0, the four poses' ankles): the same in every pass of this
            # stretch (PoseScreens.kept)
            four = self.family_geometry(c).kick_poses(0.0, p)
            four = np.array([four["ready"], four["contact_in"], four["contact_out"], four["end"]])
            return four[0, :2], reach.ankles(self.kicking, pose_matrices(four))
        families, of_kick = {}, []                                # this call's families in order, each kick's
        for c in kicks:
            key = family_key(c)
            if key not in families:
                families[key] = (len(families), self.screens.kept(
                    ("family ankles", self.kicking, key, p.contact_radius, p.contact_margin, p.kick_height,
                     p.follow_through), lambda: family_ankles(c)))
            of_kick.append(families[key][0])
        rows = [row for _, row in families.values()]
        ready = np.array([r for r, _ in rows])[of_kick]
        ankles = np.array([a for _, a in rows])[of_kick]
        direction = self.family_geometry(kicks[0]).direction
        windups = np.array([c.windup for c in kicks])
        # the kick-ready pose lies `windup` behind the ball: Eq. (2), its run-up turned by approach;
        # with the default search's turned run-ups (search.turned_run_ups) the nearest of them counts
        entry = p.contact_radius + p.contact_margin
        base, gain, raised = self.trunk_model()
        trunk = pose_matrix(base)
        hip = trunk[:3, :3] @ reach.hip[self.kicking] + trunk[:3, 3]
        extra = approaches(p, self.mode.get("run_up_turns", 1))
        spans = None
        own = np.array([c.approach for c in kicks])
        for turn in [None] + extra:
            turns = own if turn is None else np.full(len(kicks), float(turn))
            run_up = np.column_stack([np.cos(turns) * direction[0] - np.sin(turns) * direction[1],
                                      np.sin(turns) * direction[0] + np.cos(turns) * direction[1]])
            shift = -(entry * direction[None, :] + (windups - entry)[:, None] * run_up)
            moved = ankles.copy()
            moved[:, 0, :2] += shift
            hips = hip[None, :].repeat(len(kicks), 0)
            hips[:, :2] += (ready + shift - raised[None, :2]) @ gain.T
            if spans is None:
                spans = np.linalg.norm(moved - hips[:, None, :], axis=2)
            else:
                spans[:, 0] = np.minimum(spans[:, 0], np.linalg.norm(moved[:, 0] - hips, axis=1))
        return spans
