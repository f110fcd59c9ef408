"""The search's retries on the shorter constant-speed stretch (search.STRETCH_FRACTION of contact_margin
either side of the contact): a kick whose poses before the contact failed (the kick-ready pose, the
stretch's start: inside the support leg, beyond the reach) is kept (FootSearch.deferred) and, when no
pass found a kick, tried again with the same run-up, its kick-ready point nearer the ball, on a budget
(search.STRETCH_BUDGET) of the pass's kicks and whole plans. A mixin of search.FootSearch, which
provides the goal, the parameters, the passes' budgets and misses, try_kick and the screens; the
stretched pass is a FootSearch of its own (stretched()) sharing this one's balanced trunks and misses."""
from dataclasses import replace

from . import search as search_module
from .candidates import Candidate, shortest_stretch
from .feasibility import Verdict
from .kick_order import REACH_TOLERANCE


class StretchRetries:
    def stretched_steps(self):
        """After steps() (for every pass: feet_search.plan_feet, so that a kick on the configured
        stretch, at any pass, stays as it was): the kicks whose poses before the contact failed
        (the kick-ready pose, or the stretch's start: inside the support leg, beyond the reach) where
        the contact's may not, again on the shorter stretch with the same run-up, the kick-ready point
        nearer the ball; STRETCH_BUDGET of the pass's kicks and whole plans. A generator as steps()."""
        share = search_module.STRETCH_BUDGET
        kicks = self.deferred[:self.stretched_budget()]
        if self.mode["full_checks"] is not None:
            self.full_checks = self.mode["full_checks"] - max(1, int(self.mode["full_checks"] * share))
        search = self.stretched() if kicks else None
        if kicks and self.engine.reach is not None:
            # the reach bound on the shortened kicks' own poses, as on every kick: a contact beyond the
            # leg's span is not brought nearer by a shorter stretch
            spans = search.kick_spans([search.shortened(b) for b in kicks])
            kicks = [b for b, span in zip(kicks, spans)
                     if span.max() <= self.engine.reach.span_max + REACH_TOLERANCE
                     and search.family_possible(search.shortened(b))]
        for base in kicks:
            result = yield from self.try_kick(search, search.shortened(base))
            if result is not None:
                return result or None
        return None

    def stretched_budget(self):
        """How many of the kept kicks stretched_steps tries (STRETCH_BUDGET of the pass's kicks)."""
        k = self.mode["kick_checks"]
        return len(self.deferred) + 1 if k is None else int(k * search_module.STRETCH_BUDGET)

    def before_contact(self, c: Candidate, verdict: Verdict):
        """Whether the kick's poses failed before the contact (the kick-ready pose or the constant-speed
        stretch's start: stage 2 checks ready, contact in, contact out, end) in the robot model, so
        that a shorter stretch may pass (default search only: the exhaustive one has it as a pass)."""
        return (not c.stretch and verdict.kind in ("ik", "collision", "limits") and verdict.progress < 0.5
                and self.may_shorten())

    def may_shorten(self):
        """Whether this goal's kicks may be retried on a shorter stretch (default search only)."""
        p, fraction = self.engine.params, search_module.STRETCH_FRACTION
        return self.mode["reach_prune"] and shortest_stretch(p, self.goal.kick_speed, fraction) < p.contact_margin - 0.002

    def stretched(self):
        """This pass with the constant-speed stretch at STRETCH_FRACTION of contact_margin: its own
        parameters and checks, the balanced trunks, the budgets and the misses shared with this one."""
        if self._stretched is None:
            other = type(self)(self.engine, self.goal, self.kicking, self.start, self.search,
                               dict(self.variant, stretch=search_module.STRETCH_FRACTION), self.screens)
            other._balanced, other.miss = self._balanced, self.miss
            self._stretched = other
        return self._stretched

    def searching(self, c: Candidate):
        """The search whose parameters fit the kick's stretch (this one, or stretched())."""
        return self.stretched() if c.stretch and not self.stretch else self

    def shortened(self, c: Candidate):
        """The kick on this search's stretch with the same run-up: its kick-ready point nearer the ball
        by what the stretch lost."""
        lost = self.engine.params.contact_margin - self.stretch
        return replace(c, stretch=self.stretch, windup=c.windup - lost)
