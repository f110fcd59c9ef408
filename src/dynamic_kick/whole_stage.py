"""Stage 4 of the search (search.py): the whole plan — keyframes.py's splines, every sample through
feasibility.py — slowed where the servos lag, another way back where the legs meet on it; the
configured reachability check has the last word, then the joints' zero errors' margin (a plan that
passes all but that is kept as the fallback). A mixin of search.FootSearch, which provides the goal,
the start, the checks, the balanced trunks, the budgets and the misses."""
from dataclasses import replace

from .candidates import Candidate, back_paths


class WholeStage:
    def whole(self, c: Candidate):
        """Stage 4: (plan, verdict), the plan slowed where the servos lag, another way back when the
        legs meet on it; (None, verdict) with the miss recorded when it fails."""
        backs = back_paths(c)
        for back in backs:
            self.full_checks += 1
            c = replace(c, back=back)
            plan, verdict = self.slowed(c)
            if plan is not None:
                return plan, verdict
            if verdict.phase != "move_back" or back == backs[-1] or (
                    self.mode["full_checks"] is not None and self.full_checks >= self.mode["full_checks"]):
                break
        self.miss(c, verdict, 3)
        return None, verdict

    def slowed(self, c: Candidate):
        slow = {}
        for _ in range(4):
            plan = self.engine.build(self.goal, c, self.start, slow, balance=self.balance)
            plan.search_pass = dict(self.variant)
            samples = plan.samples()
            verdict = self.check.check(plan, samples)
            if verdict.overload:
                for name, (ratio, _joint) in verdict.overload.items():
                    slow[name] = slow.get(name, 1.0) * ratio * 1.05
                continue
            if verdict.ok:
                angles, verdict = verdict.angles, self.check.final_word(samples)
                if verdict.ok:
                    # the legs apart on a robot whose joint zeros are off too: else kept, and the search goes on
                    verdict = self.check.zero_error_verdict(samples, angles, self.check.risky_rows(samples))
                    if verdict.ok:
                        return plan, verdict
                    self.fallback = self.fallback or plan
            break
        return None, verdict
