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
stretch's start and the foot no longer runs toward the ball. The wide passes turn it twice the
configured max_run_up_turn (whose turns are then the wide grid's midpoints), short of a right angle.
The price of a wide turn is speed across the kick direction: timed so, the run-up's peak speed is
about 0.75 tan(turn) times the contact's (1.9x at 1.2 rad; within max_run_up_turn it stays below the
contact's), which the servo checks pass or refuse like any other. Plain Python."""
import math

# how much wider than max_run_up_turn the wide passes turn the run-up: twice, so that the configured
# turns are the wide grid's midpoints (candidates.approaches with 5 turns: 0, +-wide/2, +-wide)
WIDE_FACTOR = 2.0
# a foot's wide pass runs only where its pass turned a run-up (a kick-ready pose failed: inside the
# other leg, beyond the reach): elsewhere the wider turn is not what stops the kick
READY_GATE = True


def wide_turn(params) -> float:
    """The wide passes' run-up turn (rad): WIDE_FACTOR times max_run_up_turn, short of a right angle
    by half the configured turn (candidates.approaches' step), 0 when the run-up may not turn."""
    t = abs(params.max_run_up_turn)
    return min(WIDE_FACTOR * t, math.pi / 2 - t / 2) if t > 1e-6 else 0.0


def wide_passes(passes):
    """The wide passes of a search's later passes (feet_search.wide_run_ups: the trunk lowered, the
    pelvis turned, the CoM toward the ball; search.PASSES[1:], LATE_PASSES), with their budgets, the
    run-up turned up to wide_turn: a kick whose kick-ready pose fails is turned
    (kick_retries.turned_run_ups, the turns nearest the hip first)."""
    return tuple(dict(variant, wide_run_up=True) for variant in passes)
