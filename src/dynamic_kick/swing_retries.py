"""The search's last retries: the kicks the servos' speed limits stopped through the contact, with the
flying foot swung about its contact point (contact_swing.py).

Stage 2 (kick_retries.RunUpRetries.screen) keeps, per search, the SWING_KEPT kicks whose servos came
nearest to the speed (keep: a joint at its speed limit would slow the foot below
min_contact_speed_fraction through the constant-speed stretch, Verdict.slow). When no pass, none of
their shorter-stretch retries and no late pass found a kick (feet_search.plan_feet), swung_steps tries
each kept kick again with the swing rate the robot model says its joints need least speed for
(swing_rate), through stages 2 to 4 as any kick, on SWING_FULL_CHECKS whole plans. Every plan the search
finds without a swing stays as it was; the cost falls on the goals it refuses."""
from dataclasses import replace

import numpy as np

from .candidates import Candidate
from .contact_swing import stretch_velocities
from .feasibility import Verdict
from .geometry import pose_matrix
from .keyframes import kick_times
from .servo_checks import kick_window

SWING_KEPT = 3          # kicks each search keeps for the swing: those its servos' speed came nearest to
SWING_RATES = 4         # swing rates tried each side of none, evenly up to the largest max_swing_turn allows
SWING_FULL_CHECKS = 2   # whole plans a search's swing retries may check beyond its pass's budget
STEP = 0.004            # s between the stretch's samples for the joints' speeds


def keep(search, c: Candidate, verdict: Verdict):
    """Keep a kick stage 2 refused because a joint's speed limit slows the foot through the contact
    (the SWING_KEPT of the search nearest to passing; none when max_swing_turn is 0)."""
    if c.swing or not verdict.slow or search.params.max_swing_turn <= 0.0:
        return
    kept = search.__dict__.setdefault("swing_kept", [])
    if any(k is c for _, _, k in kept):
        return
    kept.append((verdict.badness, len(kept), c))
    kept.sort(key=lambda k: k[:2])
    del kept[SWING_KEPT:]


def kept_kicks(search):
    """The kicks kept for the swing by a search and by its shorter stretch's search, nearest first."""
    kept = list(search.__dict__.get("swing_kept", []))
    stretched = getattr(search, "_stretched", None)
    if stretched is not None:
        kept += stretched.__dict__.get("swing_kept", [])
    return [c for _, _, c in sorted(kept, key=lambda k: k[:2])][:SWING_KEPT]


def swing_rate(search, c: Candidate) -> float:
    """The swing rate (rad/s) of SWING_RATES each side of none, up to max_swing_turn of turn at the
    stretch's ends, whose largest joint speed against its URDF limit over the constant-speed stretch
    (the trunk held as the plan holds it) is least; 0.0 when none is less than without a swing or the
    servos are not modelled."""
    servos = search.check.servos
    if servos is None:
        return 0.0
    p = search.params
    g = replace(search.geometry(c), swing=0.0)
    times = kick_times(c.windup, g.foot_velocity, p, c.approach)
    top = p.max_swing_turn / max(times[1] / 2.0, 1e-6)
    trunk = pose_matrix(search.balance(g.kick_poses(c.windup, p, c.approach)["ready"])[0])
    limits = np.asarray(servos.speed_limits, float) * STEP
    best = (np.inf, 0.0)
    for rate in np.linspace(-top, top, 2 * SWING_RATES + 1):
        swung = replace(g, swing=float(rate))
        poses = swung.kick_poses(c.windup, p, c.approach)
        ts, samples = kick_window(search.support, trunk, poses, np.array(stretch_velocities(swung, poses, p)),
                                  times, STEP)
        first = max(int(np.searchsorted(ts, times[0] - 1e-12)) - 1, 0)
        angles = servos.trajectory_angles(samples[first:])
        if angles is None:
            continue
        worst = float((np.abs(np.diff(angles, axis=0)) / limits).max())
        if worst < best[0] - 1e-9 or (abs(worst - best[0]) <= 1e-9 and abs(rate) < abs(best[1])):
            best = (worst, float(rate))
    return best[1]


def swung_steps(search):
    """The kept kicks swung (swing_rate), stages 2 to 4 each, on SWING_FULL_CHECKS whole plans: a
    generator as FootSearch.steps (yields after each kick, returns the plan or None)."""
    if search.mode["full_checks"] is not None:
        search.full_checks = max(0, search.mode["full_checks"] - SWING_FULL_CHECKS)
    for base in kept_kicks(search):
        own = search.searching(base)         # a kick on the shorter stretch: that search's parameters
        rate = swing_rate(own, base)
        if rate == 0.0:
            yield
            continue
        result = yield from search.try_kick(own, replace(base, swing=rate))
        if result is not None:
            return result or None
    return None
