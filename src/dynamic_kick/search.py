"""The search for one foot's kick: candidates (candidates.py) screened cheapest first, so that few of
them cost a whole trajectory, tried in the order kick_order.py gives.

  1. reach: the kick's poses (kick-ready, through the contact, the follow-through) against the leg's
     span hip-to-ankle (reach.py), no inverse kinematics (default search only); then, once per family
     of kicks (kick_families.py: one face, contact point and tilt, every windup and run-up turn), the
     poses they share from the constant-speed stretch on through the robot model with the trunk most
     favourable to the leg and the legs merely apart, and the kick-ready pose with the trunk model's
     trunk and the legs merely apart (kick_retries.READY_SCREEN): a kick either refuses costs no
     balanced trunk (the first pass's first kick, which mostly passes, goes straight to stage 2);
  2. the kick's poses with the trunk balanced for the kick-ready pose (as the plan holds it through
     the kick) in one call to the robot model: IK, joint limits, the legs' self-collision, room at the
     limits; the CoM's margin inside the support foot's cleats at those poses (com_shift.com_verdict);
     then the servos' speed along the straight stretch through the contact (exact: the plan runs it
     at constant speed with the trunk held) and the leg's torque on the run-up to it (exact too: one
     quintic from rest at the kick-ready pose, the trunk held);
  3. the path: the lifted foot's way there against the ball, the raise, the windup and the way back
     through the robot model (exact for a phase of one straight segment; waypoint legs timed by their
     distances, which the servos rarely stretch);
  4. the whole plan: keyframes.py's splines, every sample through feasibility.py, phases slowed where
     the servos lag, another way back where the legs meet on it; the configured reachability check
     has the last word.
The default search has budgets (kicks and whole plans per foot, the feet taking turns); the exhaustive
search (`search="exhaustive"`) has none, no reach bound, and denser windups, contact points, tilts and
heights: what it plans and the default does not is what the default misses (scripts/reach_benchmark).

Stage 2 and its retries (the run-up turned, lengthened): kick_retries.py; stage 3: path_stage.py;
stage 4: whole_stage.py; a kick whose poses before the contact fail is kept and tried last on a shorter
constant-speed stretch (stretch_retries.py). The screens: kick_families.py (the families' shared
poses), kick_order.py (the order, the reach bound, the contact gate). Both feet and the passes:
feet_search.py. One FootSearch is the data of one planning call for one foot (balanced trunks, the
closest miss); the engine holds only the robot model and the parameters."""
from dataclasses import dataclass, replace
from typing import Optional

import numpy as np

from .candidates import Candidate, paths, shortest_stretch, windup_distances
from .com_shift import shifted_target
from .feasibility import Verdict
from .kick_families import KickFamilies
from .kick_order import KickOrder
from .kick_retries import RunUpRetries
from .path_stage import PathStage
from .pose_screens import PoseScreens
from .stretch_retries import StretchRetries
from .whole_stage import WholeStage
from .wide_run_up import wide_turn

# The default search's passes, each run for both feet only when the ones before found no kick:
# Eq. (2)'s kicks at trunk_height; then, with a smaller budget, the trunk max_trunk_drop lower (the hip
# nearer the ground: the leg reaches further out, its knee bends more) and the run-up turned where the
# kick-ready pose fails (inside the other leg, beyond the reach). Kicks the first pass finds stay as
# they were.
PASSES = ({}, {"run_up_turns": 5, "crouch": True, "pelvis_turn": 1, "kick_checks": 16, "full_checks": 3},
          {"run_up_turns": 5, "crouch": True, "pelvis_turn": -1, "kick_checks": 10, "full_checks": 2})
# In every pass, a kick whose poses before the contact fail (the kick-ready pose, the constant-speed
# stretch's start: inside the support leg, beyond the reach) is kept; when no pass finds a kick, the
# kept ones are tried once more (FootSearch.stretched_steps, pass by pass) with the stretch down to
# this fraction of contact_margin either side of the contact (for faster kicks: in time no shorter than
# the whole stretch at max_kick_speed, candidates.shortest_stretch) and the same run-up, the kick-ready
# point nearer the ball; the exhaustive search has it as a pass
STRETCH_FRACTION = 0.5
# the late passes, run for both feet only when every pass and its shorter-stretch retries found no kick
# (feet_search.plan_feet: every plan the passes find stays as it was): the CoM held toward the ball,
# max_com_shift of the way to the support sole's edge (com_shift.py), at trunk_height and lowered
LATE_PASSES = ({"com_shift": True, "run_up_turns": 5, "kick_checks": 16, "full_checks": 3},
               {"com_shift": True, "run_up_turns": 5, "crouch": True, "kick_checks": 10, "full_checks": 2})
# the reach bound as the search's gate (FootSearch.contact_possible): a pass stops after GATE_AFTER kicks
# when no contact pose of its foot passes the robot model, and after the first pass such a foot is not
# searched again (feet_search.plan_feet)
CONTACT_GATE = True
GATE_AFTER = 3
STRETCH_BUDGET = 0.5    # of the pass's kicks and whole plans, for those retried with the shorter stretch
# the two searches: how dense the candidates, whether the reach bound prunes, how many whole plans
SEARCHES = {
    "default": dict(windups=dict(count=9, longest=3.0), offsets=3, tilts=3, heights=3, approaches=1,
                    run_up_turns=1, reach_prune=True, passes=PASSES, late_passes=LATE_PASSES,
                    kick_checks=48, full_checks=6, turn=12),
    "exhaustive": dict(windups=dict(count=19, longest=5.0), offsets=9, tilts=5, heights=5, approaches=5,
                       run_up_turns=1, reach_prune=False,
                       passes=({}, {"crouch": True}, {"stretch": STRETCH_FRACTION}),
                       late_passes=({"com_shift": True}, {"com_shift": True, "crouch": True}),
                       kick_checks=None, full_checks=None, turn=None),
}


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


def describe(c: Candidate):
    edge = "toe" if c.face == "front" else "side"
    where = "the %s's middle" % edge if abs(c.along) < 1e-9 else "%.0f mm off the %s's middle" % (
        1000 * abs(c.along), edge)
    path = {"direct": "straight", "sideways_first": "sideways first",
            "forward_first": "forward/back first"}[c.via]
    tilt = ", tilted %.2f rad" % c.tilt if c.tilt else ""
    turn = ", run-up turned %.2f rad" % c.approach if c.approach else ""
    stretch = ", constant speed %.3f m either side of the contact" % c.stretch if c.stretch else ""
    stretch += ", swung %.1f rad/s about the contact point" % c.swing if c.swing else ""
    return "windup %.2f m%s, contact %s%s, foot up to %.2f m, %s%s" % (c.windup, turn, where, tilt, c.rise, path,
                                                                        stretch)


class FootSearch(KickOrder, KickFamilies, RunUpRetries, PathStage, StretchRetries, WholeStage):
    def __init__(self, engine, goal, kicking, start: Start, search="default", variant=None, screens=None):
        """variant: one of a search's passes (PASSES): run_up_turns overrides the mode's, crouch plans
        the kick with the trunk max_trunk_drop below trunk_height, stretch runs the foot at constant
        speed that fraction of contact_margin either side of the contact (its candidates carry it).
        screens: the planning call's PoseScreens (shared by its passes and feet; default: its own)."""
        self.engine, self.goal, self.kicking, self.start, self.search = engine, goal, kicking, start, search
        self.robot, self.params = engine.robot, engine.params
        self.variant = dict(variant or {})
        self.mode = dict(SEARCHES[search], **{k: v for k, v in self.variant.items() if k in SEARCHES[search]})
        if self.variant.get("crouch"):
            self.params = replace(engine.params, trunk_height=engine.params.trunk_height
                                  - max(engine.params.max_trunk_drop, 0.0))
        # the pelvis turned over the support foot (its hip yaw) by max_trunk_turn, towards the kick
        # direction (pelvis_turn +1) or away from it (-1); for a straight kick "towards" brings the
        # flying leg's hip forward. The thighs then pass each other instead of crossing, and the
        # flying leg twists less
        towards = np.sign(goal.kick_yaw) if abs(goal.kick_yaw) > 1e-3 else (-1.0 if kicking == "left" else 1.0)
        self.trunk_yaw = max(engine.params.max_trunk_turn, 0.0) * towards * float(self.variant.get("pelvis_turn", 0))
        if self.variant.get("wide_run_up"):
            # the run-up turned past max_run_up_turn (wide_run_up.py): the pass's only turns
            self.params = replace(self.params, max_run_up_turn=wide_turn(self.params))
        self.stretch = 0.0
        if self.variant.get("stretch"):
            self.stretch = shortest_stretch(engine.params, goal.kick_speed, float(self.variant["stretch"]))
            self.params = replace(self.params, contact_margin=self.stretch)
        self.check = engine.feasibility(self.params)
        self.screens = screens if screens is not None else PoseScreens(self.check.servos)
        self.support = "right" if kicking == "left" else "left"
        # where the balanced trunks put the CoM: the stabilizing point, or toward the ball (com_shift.py)
        self.com_target = engine.stabilizing_target(self.support)
        if self.variant.get("com_shift"):
            ball = start.footprint @ np.array([goal.ball_x, goal.ball_y, 0.0, 1.0])
            self.com_target = shifted_target(self.robot.plate(self.support), self.com_target, ball[:2],
                                             self.params.max_com_shift)
        self._balanced = {}
        self._stretched = None
        self.deferred = []          # kicks whose poses before the contact failed (stretched_steps)
        self._trunk_model = None
        self.best = None            # (closeness, candidate, verdict) of the closest miss
        self.fallback = None        # the first plan that passed all but zero_errors' margin (kicked if no other does)
        self.near = None            # (badness, kick) of the kick whose poses nearly passed
        self.full_checks = 0
        self.kick_checks = 0
        self.ready_misses = 0       # kicks whose kick-ready pose failed (their run-ups turned)
        side = 1.0 if kicking == "left" else -1.0
        self.home = np.array([0.0, side * self.params.foot_distance, 0.0, 0.0, 0.0, 0.0])

    def windup_candidates(self):
        """Windup distances to try, in order (candidates.windup_distances from this pass's stretch;
        denser when exhaustive; computed once per pass)."""
        if getattr(self, "_windups", None) is None:
            self._windups = windup_distances(self.params, self.engine.min_run_up, **SEARCHES[self.search]["windups"])
        return self._windups

    def balance(self, foot, lean=None):
        """The balanced trunk (pose, CoM bias) for a flying foot pose, computed once per pose; the
        iteration starts where the trunk model expects the trunk (it then takes one or two steps). The
        trunk leans toward the support foot by the least the support leg needs (trunk_lean.py; zero
        where the upright trunk works), or by `lean` (rad of roll) when given."""
        key = tuple(np.round(np.asarray(foot, float), 7).tolist()) + (() if lean is None else (lean,))
        if key not in self._balanced:
            p = self.params
            bias = self.start.com_bias
            if self._trunk_model is not None:
                base, gain, raised = self._trunk_model
                expected = base[:2] + gain @ (np.asarray(foot[:2]) - raised[:2])
                bias = self.com_target - expected

            def balanced(roll):
                over_support = np.array([0.0, 0.0, p.trunk_height, roll, p.trunk_pitch, self.trunk_yaw])
                return self.engine.balanced_trunk(self.support, over_support, foot, bias, self.com_target)
            if lean is not None or self.engine.lean is None:
                self._balanced[key] = balanced(lean or 0.0)
            else:
                trunk, bias, _roll = self.engine.lean.smallest(self.support, balanced, p.max_trunk_lean,
                                                               p.joint_limit_margin)
                self._balanced[key] = (trunk, bias)
        return self._balanced[key]

    def miss(self, candidate, verdict: Verdict, stage=0):
        """Record a candidate that failed at `stage` (0 reach, 1 the kick's poses, 2 the path, 3 the whole
        plan): the closest miss (latest stage, then latest check, then least short) names the reason;
        the kick whose poses came nearest to passing (legs, joint room, servo speed) is where the search
        looks between the grid's points."""
        closeness = (stage,) + verdict.closeness
        if self.best is None or closeness > self.best[0]:
            self.best = (closeness, candidate, verdict)
        if stage == 1 and verdict.kind in ("collision", "limits", "contact_speed"):
            # how far short, in the units of each check: the legs' distance, the joints' room, the speed
            p = self.params
            scale = {"collision": max(p.min_leg_distance, 0.005), "limits": max(p.joint_limit_margin, 0.01),
                     "contact_speed": 0.1}[verdict.kind]
            if self.near is None or verdict.badness / scale < self.near[0]:
                self.near = (verdict.badness / scale, candidate)

    def reason(self):
        if self.best is None:
            return "no candidate to try"
        _, c, v = self.best
        crouch = ", trunk lowered to %.3f m" % self.params.trunk_height if self.variant.get("crouch") else ""
        crouch += ", pelvis turned %.2f rad" % self.trunk_yaw if self.trunk_yaw else ""
        if self.variant.get("com_shift"):
            crouch += ", CoM toward the ball"
        return "%s (closest: %s%s)" % (v.reason, describe(c), crouch)

    # ---------------------------------------------------------------- the search
    def run(self):
        """(plan, "") for the first candidate that passes (the kicks on the configured stretch, then
        those retried on the shorter one), or (None, the closest miss's reason)."""
        for steps in (self.steps(), self.stretched_steps()):
            while True:
                try:
                    next(steps)
                except StopIteration as done:
                    if done.value is not None:
                        return done.value, ""
                    break
        plan = self.fallback_plan()
        return (plan, "") if plan is not None else (None, self.reason())

    def fallback_plan(self):
        """The first plan this search (or its shorter stretch's) found that passed every check but the
        joints' zero errors' margin (zero_errors.py), or None."""
        return self.fallback or (self._stretched.fallback if self._stretched is not None else None)

    def steps(self):
        """The search as a generator: yields after each kick tried (its poses, paths and whole plans),
        returns the plan or None (then reason() says why). The kicks whose poses before the contact
        failed are kept for stretched_steps (before_contact)."""
        self.deferred = []
        for base in self.ranked_kicks():
            if self.mode["kick_checks"] is not None and self.kick_checks >= self.mode["kick_checks"]:
                break
            if self.kick_checks == GATE_AFTER and CONTACT_GATE and not self.contact_possible():
                break       # the first kicks failed and no contact pose of this foot passes: no kick can
            self.kick_checks += 1
            if not self.first_kick() and not self.family_possible(base):
                # its family's shared poses fail (kick_families.py): no windup or turn of it passes. It
                # counts against the budget as a kick tried (the order and the budgets are as without
                # the screen: the same kicks tried, the same plans), at the cost of a cached look-up
                yield
                continue
            result = yield from self.try_kick(self.searching(base), base, keep=True)
            if result is not None:
                return result or None
        return None

    def first_kick(self):
        """Whether this is the first pass's first kick, the configured order's most comfortable: it mostly
        passes, so the cheaper screens before stage 2 and the path's robot model are left to the checks
        after them."""
        return not self.variant and self.kick_checks == 1

    def try_kick(self, search, base, keep=False):
        """One kick through stage 2 (with `search`'s parameters), then stages 3 and 4: as paths_of
        (the plan, False, or None); keep: a kick whose poses before the contact fail is kept for
        stretched_steps."""
        base, geometry, verdict = search.screen(base)
        if not verdict.ok:
            self.miss(base, verdict, 1)
            if keep and self.before_contact(base, verdict):
                self.deferred.append(base)
            yield
            return None
        return (yield from self.paths_of(search, base, geometry))

    def paths_of(self, search, base, geometry):
        """Stages 3 and 4 for a kick that passed stage 2 (with `search`'s parameters): the plan, False
        when the whole plans' budget is spent, or None to go on with the next kick."""
        for c in paths(base, search.params, self.mode["heights"]):
            # the first pass's first kick and path, the configured order's most comfortable: it mostly
            # passes, so the whole plan's check is its screen too (the path's robot-model poses would
            # be checked twice); the ball along its way is checked as for every path
            verdict, c = search.path(c, geometry, screen=not (self.first_kick() and self.full_checks == 0))
            if not verdict.ok:
                self.miss(c, verdict, 2)
                continue
            search.full_checks = self.full_checks
            plan, verdict = search.whole(c)
            self.full_checks = search.full_checks
            if plan is not None:
                return plan
            if self.mode["full_checks"] is not None and self.full_checks >= self.mode["full_checks"]:
                return False
            if verdict.phase in ("trunk_to_support", "kick"):
                break       # the same for every path of this windup and contact point
        yield
        return None

    def trunk_model(self):
        """(trunk pose at the raised foot, gain, raised foot pose): balancing puts the trunk at
        trunk + gain @ (foot xy - raised xy) for a flying foot elsewhere, nearly (three balanced
        trunks; the CoM follows the leg's mass nearly linearly)."""
        if self._trunk_model is None:
            raised = self.home + [0, 0, self.params.foot_rise, 0, 0, 0]
            base = np.array(self.balance(raised)[0], float)
            gain = np.zeros((2, 2))
            for axis in (0, 1):
                moved = raised.copy()
                moved[axis] += 0.1
                gain[:, axis] = (self.balance(moved, lean=float(base[3]))[0][:2] - base[:2]) / 0.1
            self._trunk_model = (base, gain, raised)
        return self._trunk_model

