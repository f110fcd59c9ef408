"""Candidate generation: what is tried, in which order."""
import math

from dynamic_kick.candidates import WINDUP_PATHS, candidates, contact_offsets, windup_distances
from dynamic_kick.kick_params import KickParams
from dynamic_kick.kick_plan import KickGoal
from dynamic_kick.robot_config import load_robot_yaml

ROBOT = load_robot_yaml()
PARAMS = KickParams.from_dict(ROBOT.kick_defaults)


def test_configured_windup_first_then_nearest():
    w = windup_distances(PARAMS)
    assert w[0] == PARAMS.windup_distance
    gaps = [abs(x - PARAMS.windup_distance) for x in w[1:]]
    assert gaps == sorted(gaps)
    assert min(w) >= PARAMS.contact_radius + PARAMS.contact_margin


def test_contact_offsets_middle_first_then_away_from_support():
    left = contact_offsets(0.0, "left", ROBOT.sole_length, ROBOT.sole_width)
    assert left[0] == 0.0 and left[1] < 0      # the left foot moves its contact right: foot goes left
    right = contact_offsets(0.0, "right", ROBOT.sole_length, ROBOT.sole_width)
    assert right[1] > 0


def test_one_foot_candidates_cover_all_combinations():
    goal = KickGoal(0.2, 0.05, math.radians(20), 1.0)
    c = candidates(goal, "left", ROBOT, windup_distances(PARAMS))
    assert all(x.kicking == "left" and x.support == "right" for x in c)
    assert len(c) == len(windup_distances(PARAMS)) * 5 * len(WINDUP_PATHS)
    assert len(set(c)) == len(c)
