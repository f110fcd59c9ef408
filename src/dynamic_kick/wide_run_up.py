"""The run-up turned past max_run_up_turn: passes tried only where every other pass (and the late
passes) found no kick, so every plan those find stays as it was.

A turned run-up (candidates.approaches) puts the kick-ready point off the line through the ball, away
from the support leg or nearer the hip, where Eq. (2)'s point lies inside the other leg or beyond the
leg's reach; the foot still meets the ball along the kick direction (the constant-speed stretch of
contact_margin either side of the contact is a straight line at the goal's foot speed: its keyframes
carry that velocity and no acceleration). The run-up is one quintic from rest at the kick-ready point to
the stretch's start: keyframes.kick_times times it so that the foot never moves away from the ball
along the kick direction, and across it the foot moves one way only (the quintic's chord). So the
run-up may turn up to (not including) a right angle: there the kick-ready point lies beside the
stretch's start and the foot no longer runs toward the ball. But turned so, the run-up is fast across
the kick direction (its peak speed about 0.75 tan(turn) times the contact's: 1.9x at 1.2 rad, where the
flying foot whipping across in front of the support foot met it on randomized robots); the wide passes
turn it twice the configured max_run_up_turn (whose turns are then the wide grid's midpoints), but no
wider than the run-up stays no faster than the contact (steady_turn, 0.89 rad). Plain Python."""
import functools
import math

import numpy as np

from .keyframes import RUN_UP_ADVANCE

# how much wider than max_run_up_turn the wide passes turn the run-up at most (then steady_turn bounds
# it): twice, so that the configured turns would be the wide grid's midpoints (candidates.approaches
# with 5 turns: 0, +-wide/2, +-wide)
WIDE_FACTOR = 2.0
# a foot's wide pass runs only where its pass turned a run-up (a kick-ready pose failed: inside the
# other leg, beyond the reach): elsewhere the wider turn is not what stops the kick
READY_GATE = True


def wide_turn(params) -> float:
    """The wide passes' run-up turn (rad): WIDE_FACTOR times max_run_up_turn, but no wider than
    steady_turn (the run-up never faster than the contact), 0 when the run-up may not turn."""
    t = abs(params.max_run_up_turn)
    return min(WIDE_FACTOR * t, steady_turn()) if t > 1e-6 else 0.0


@functools.lru_cache(maxsize=None)
def steady_turn(samples=801) -> float:
    """The widest run-up turn (rad) at which the run-up, timed by keyframes.kick_times (from rest over
    its chord, turned by the turn, to the contact's velocity along the kick direction, no acceleration
    there), is never faster than the contact: the speed along the quintic in units of the contact's,
    whatever the run-up's length and speed (both scale out), bisected (about 0.89 rad)."""
    x = np.linspace(0.0, 1.0, samples)
    chord_rate = 30 * x**2 * (1 - x)**2               # the chord's basis function's slope
    end_rate = x**2 * (-12 + 28 * x - 15 * x**2)      # the end velocity's

    def peak(u):
        time = min(2.0, RUN_UP_ADVANCE * math.cos(u))   # v T / s
        along = math.cos(u) * chord_rate / time + end_rate
        return float(np.max(np.hypot(along, math.sin(u) * chord_rate / time)))
    lo, hi = 0.0, math.pi / 2 - 1e-6
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if peak(mid) <= 1.0 + 1e-9 else (lo, mid)
    return lo


def wide_passes(passes):
    """The wide passes of a search's later passes (feet_search.wide_run_ups: the trunk lowered, the
    pelvis turned, the CoM toward the ball; search.PASSES[1:], LATE_PASSES), with their budgets, the
    run-up turned up to wide_turn: a kick whose kick-ready pose fails is turned
    (kick_retries.turned_run_ups, the turns nearest the hip first)."""
    return tuple(dict(variant, wide_run_up=True) for variant in passes)
