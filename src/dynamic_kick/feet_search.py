"""Both feet and the search's passes (search.SEARCHES[...]["passes"]): each pass's FootSearches, one per
foot, take turns (so that a foot that cannot kick does not spend the time the other needs); the first
plan found is the kick; when no pass finds one, each pass's kicks whose poses before the contact failed
are tried on the shorter constant-speed stretch (FootSearch.stretched_steps); then the late passes
(the CoM held toward the ball, search.LATE_PASSES), each with its retries; then the kicks a joint's
speed limit stopped through the contact, with the foot swung about its contact point (swing_retries.py);
then the later and late passes with the run-up turned past max_run_up_turn (wide_run_up.py); when those
find none either, each foot's closest miss (the first pass's, and the later passes' where they came
nearer) names what stopped it. A running kick's new goal (replan_foot): the pass that planned it first, then the
others that can continue from where the kick is."""
from . import search as search_module
from .kick_plan import PHASES
from .pose_screens import PoseScreens
from .search import SEARCHES, FootSearch
from .swing_retries import kept_kicks, swung_steps
from . import wide_run_up
from .wide_run_up import wide_passes, wide_turn


def plan_feet(engine, goal, starts, search="default"):
    """(plan, None) of the first pass (SEARCHES[search]["passes"]) that finds a kick for either foot
    (the feet of `starts`, {foot: Start}, in that order, taking turns), or (None, the searches of the
    pass whose closest miss came nearest, per foot) for naming what stopped each foot."""
    first, later, tried = {}, {}, []
    screens = PoseScreens(engine.servos)    # shared by every pass
    for n, variant in enumerate(SEARCHES[search]["passes"]):
        searches = [FootSearch(engine, goal, foot, start, search, variant, screens) for foot, start in starts.items()]
        # after the first pass, a foot whose every contact pose fails in the robot model is not searched
        # (FootSearch.contact_possible: no windup or run-up reaches a contact the leg cannot be at)
        plan = search_feet(searches if n == 0 else gated(searches), SEARCHES[search]["turn"]) or fallback(searches)
        if plan is not None:
            return plan, None
        tried.append(searches)
    # last, each pass's kicks whose poses before the contact failed, on the shorter stretch (the same
    # contact poses: a pass none of whose contacts the leg can be at has nothing to retry)
    for searches in tried:
        plan = search_feet(gated([f for f in searches if f.deferred]), SEARCHES[search]["turn"],
                           FootSearch.stretched_steps) or fallback(searches)
        if plan is not None:
            return plan, None
    # then the late passes (the CoM held toward the ball: com_shift.py), each with its shorter-stretch
    # retries; every plan found before stays as it was
    for variant in SEARCHES[search]["late_passes"] if engine.params.max_com_shift > 0.0 else ():
        plan, searches = late_pass(engine, goal, starts, search, variant, screens)
        if plan is not None:
            return plan, None
        tried.append(searches)
    # then the kicks a joint's speed limit stopped through the contact, with the foot swung about its
    # contact point (swing_retries.py); every plan found before stays as it was
    for searches in tried:
        plan = search_feet([f for f in searches if kept_kicks(f)], SEARCHES[search]["turn"], swung_steps) or \
            fallback(searches)
        if plan is not None:
            return plan, None
    # last, the run-up turned past max_run_up_turn (wide_run_up.py), each pass with its shorter-stretch
    # retries; what stopped the foot is still named by the passes above (their closest misses)
    plan = wide_run_ups(engine, goal, starts, search, tried[1:], screens)
    if plan is not None:
        return plan, None
    for searches in tried:
        for f in searches:
            if f.kicking not in first:
                first[f.kicking] = f
            elif f.best is not None and (f.kicking not in later or later[f.kicking].best is None
                                         or f.best[0] > later[f.kicking].best[0]):
                later[f.kicking] = f
    return None, [FootMiss(foot, first[foot], later.get(foot)) for foot in starts]


def replan_foot(engine, goal, kicking, start, search="default", own=None):
    """(plan, "") of a running kick's new goal from its state (`start`, the same kicking foot), or (None,
    what stopped it). own: the pass that planned the running kick (KickPlan.search_pass): tried first, so
    that the trunk goes on as it was planned (its height, its turn, where it holds the CoM); then the
    search's other passes (SEARCHES[search]["passes"], the late ones when max_com_shift > 0) whose
    foot can be at the ball (search.CONTACT_GATE), those holding the CoM where the running kick holds it
    first. Once the weight is on the support foot (the trunk's shift over: raise_foot, windup) only
    those: a plan that moves the CoM across the support sole (from toward the ball back over the
    stabilizing point, com_shift.py, or the other way) while the robot stands on it is not the kick the
    robot is in. The trunk's height and turn may change; the CoM is held by the same rule (over the
    stabilizing point, or moved toward the new goal's ball: com_shift.shifted_target)."""
    own = dict(own or {})
    mode = SEARCHES[search]
    on_one_foot = start.first_phase > PHASES.index("trunk_to_support")
    screens = PoseScreens(engine.servos)    # shared by every pass
    first = FootSearch(engine, goal, kicking, start, search, own, screens)
    plan, reason = first.run()
    if plan is not None:
        return plan, ""
    late = mode["late_passes"] if engine.params.max_com_shift > 0.0 else ()
    held = bool(own.get("com_shift"))
    # those that hold the CoM where the running kick holds it first (the CoM need not move across the sole)
    others = sorted((v for v in list(mode["passes"]) + list(late) if dict(v) != own),
                    key=lambda v: bool(v.get("com_shift")) != held)
    nearest = None
    for variant in others:
        if on_one_foot and bool(variant.get("com_shift")) != held:
            continue
        f = FootSearch(engine, goal, kicking, start, search, variant, screens)
        if not gated([f]):
            continue
        plan, _ = f.run()
        if plan is not None:
            return plan, ""
        if f.best is not None and (nearest is None or f.best[0] > nearest.best[0]):
            nearest = f
    return None, FootMiss(kicking, first, nearest).reason()


def wide_run_ups(engine, goal, starts, search="default", tried=None, screens=None):
    """The first plan of the wide passes (wide_run_up.wide_passes of the later passes, the late ones
    when max_com_shift > 0; default search only, none when the run-up may not turn), or None. tried:
    the later and late passes' FootSearches, in that order: a foot's wide pass runs only where its
    pass turned a run-up (a kick-ready pose failed: wide_run_up.READY_GATE)."""
    mode = SEARCHES[search]
    if search != "default" or wide_turn(engine.params) <= abs(engine.params.max_run_up_turn):
        return None
    late = mode["late_passes"] if engine.params.max_com_shift > 0.0 else ()
    for n, variant in enumerate(wide_passes(list(mode["passes"][1:]) + list(late))):
        feet = starts
        if wide_run_up.READY_GATE and tried is not None:
            turned = {f.kicking for f in tried[n] if f.ready_misses or (
                f._stretched is not None and f._stretched.ready_misses)}
            feet = {foot: start for foot, start in starts.items() if foot in turned}
        if feet:
            plan, _searches = late_pass(engine, goal, feet, search, variant, screens)
            if plan is not None:
                return plan
    return None


def late_pass(engine, goal, starts, search, variant, screens=None):
    """(plan or None, the FootSearches) of one pass run after the others, both feet taking turns, then
    its kicks whose poses before the contact failed on the shorter stretch (feet whose foot cannot be
    at the ball left out). screens: the goal's shared pose screens (pose_screens.py), None: its own."""
    searches = [FootSearch(engine, goal, foot, start, search, variant, screens) for foot, start in starts.items()]
    plan = search_feet(gated(searches), SEARCHES[search]["turn"]) or fallback(searches)
    if plan is None:
        plan = search_feet(gated([f for f in searches if f.deferred]), SEARCHES[search]["turn"],
                           FootSearch.stretched_steps) or fallback(searches)
    return plan, searches


def fallback(searches):
    """The first of the searches' plans that passed every check but the joints' zero errors' margin
    (zero_errors.py; FootSearch.fallback_plan): kicked when no plan keeps it, the first found (by the
    preferred foot's search first), or None."""
    for f in searches:
        plan = f.fallback_plan()
        if plan is not None:
            return plan
    return None


def gated(searches):
    """The searches whose foot can be at the ball at the contact in some pose (search.CONTACT_GATE)."""
    if not search_module.CONTACT_GATE:
        return list(searches)
    return [f for f in searches if f.contact_possible()]


class FootMiss:
    """What stopped one foot: the first pass's closest miss (the kick at the configured trunk: a ball
    beyond the leg's span is named so), and, where the later passes (trunk lowered, pelvis turned)
    came nearer, theirs."""

    def __init__(self, kicking, first, later=None):
        self.kicking, self.first, self.later = kicking, first, later

    def reason(self):
        r = self.first.reason()
        f, l = self.first.best, None if self.later is None else self.later.best
        if l is not None and (f is None or l[0] > f[0]):
            r += "; nearest with the later passes: " + self.later.reason()
        return r


def search_feet(searches, turn=None, generator=FootSearch.steps):
    """The first plan of several FootSearches (the preferred foot's first), or None. turn: kicks each
    foot tries before the next one has its turn (so that a foot that cannot kick does not spend the
    time the other needs); None: each foot to its end. generator: the FootSearch generator to run
    (FootSearch.stretched_steps: the retries on the shorter stretch, after steps)."""
    running = [(f, generator(f)) for f in searches]
    while running:
        for f, steps in list(running):
            for _ in range(turn or 10 ** 9):
                try:
                    next(steps)
                except StopIteration as done:
                    if done.value is not None:
                        return done.value
                    running.remove((f, steps))
                    break
    return None
