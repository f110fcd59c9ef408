"""Candidate generation: what is tried, in which order."""
import math

import numpy as np
import pytest

from dynamic_kick.candidates import (WINDUP_PATHS, Candidate, approaches, contact_offsets, kicks, paths, rises,
                                     tilts, windup_distances, windup_waypoints)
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
    # never shorter than the constant-speed stretch before the contact plus a run-up
    assert min(w) >= PARAMS.contact_radius + PARAMS.contact_margin


def test_contact_offsets_middle_first_then_away_from_support_within_the_edge():
    left = contact_offsets("front", "left", ROBOT.sole_length, ROBOT.sole_width)
    right = contact_offsets("front", "right", ROBOT.sole_length, ROBOT.sole_width)
    assert left[0] == 0.0 and left[1] < 0 < right[1]   # the contact moves inward: the foot moves out
    assert max(abs(a) for a in left) < ROBOT.sole_width / 2
    side = contact_offsets("side", "left", ROBOT.sole_length, ROBOT.sole_width)
    assert side[0] == 0.0 and max(abs(a) for a in side) < ROBOT.sole_length / 2


def test_rises_and_tilts_are_bounded_by_their_parameters():
    assert rises(PARAMS)[0] == PARAMS.foot_rise and max(rises(PARAMS)) == PARAMS.max_foot_rise
    t = tilts(PARAMS)
    assert t[0] == 0.0 and max(abs(x) for x in t) == PARAMS.max_foot_tilt and sorted(t) == sorted(-x for x in t)


def test_run_up_turns_are_straight_first_and_bounded():
    a = approaches(PARAMS, 5)
    assert a[0] == 0.0 and max(abs(x) for x in a) == PARAMS.max_run_up_turn and sorted(a) == sorted(-x for x in a)
    assert approaches(PARAMS, 1) == [0.0]
    goal = KickGoal(0.2, 0.05, math.radians(20), 1.0)
    ks = kicks(goal, "left", ROBOT, PARAMS, windup_distances(PARAMS), approach_count=3)
    assert {k.approach for k in ks} == set(approaches(PARAMS, 3)) and ks[0].approach == 0.0


def test_kicks_in_configured_order_and_every_path_per_kick():
    goal = KickGoal(0.2, 0.05, math.radians(20), 1.0)
    ks = kicks(goal, "left", ROBOT, PARAMS, windup_distances(PARAMS))
    assert ks[0] == Candidate("left", PARAMS.windup_distance, 0.0, "direct", PARAMS.foot_rise, 0.0)
    assert len(ks) == len(set(ks)) == len(windup_distances(PARAMS)) * 5 * 3
    ps = paths(ks[0], PARAMS)
    assert ps[0].via == "direct" and ps[0].rise == PARAMS.foot_rise
    assert {(p.via, p.rise) for p in ps} == {(v, h) for v in WINDUP_PATHS for h in rises(PARAMS)}


def test_waypoints_go_sideways_or_forward_first_at_the_rise():
    here = np.array([0.0, 0.16, 0.05, 0, 0, 0])
    ready = np.array([0.10, 0.05, 0.058, 0, 0, 0.3])
    assert len(windup_waypoints("direct", here, ready, 0.08)) == 1
    side = windup_waypoints("sideways_first", here, ready, 0.08)[0]
    fwd = windup_waypoints("forward_first", here, ready, 0.08)[0]
    assert side[0] == here[0] and side[1] == ready[1] and side[2] == 0.08
    assert fwd[0] == ready[0] and fwd[1] == here[1] and fwd[2] == 0.08


def test_a_long_foot_tilts_no_further_than_the_ground_allows():
    """A side kick tilts the foot about its width: the toe or heel goes down by half the sole's length
    times the tilt. A long foot at the kick's height may tilt only as far as keeps its
    plate ground_clearance above the ground; a toe kick (half the width) keeps max_foot_tilt. (The foot:
    long enough that half max_foot_tilt lowers its toe to ground_clearance.)"""
    from dataclasses import replace as with_
    from dynamic_kick.candidates import ground_tilt
    from dynamic_kick.geometry import pose_matrix
    from dynamic_kick.feasibility import plate_bottom
    room = PARAMS.kick_height - PARAMS.ground_clearance
    long_foot = with_(ROBOT, sole_length=2.0 * room / math.sin(PARAMS.max_foot_tilt / 2))
    side = ground_tilt("side", "right", long_foot, PARAMS)
    assert side == pytest.approx(PARAMS.max_foot_tilt / 2)
    tilted = pose_matrix([0.1, 0.1, PARAMS.kick_height, 0.0, side, 0.0])[None]
    assert plate_bottom(tilted, long_foot, "left")[0] == pytest.approx(PARAMS.ground_clearance, abs=1e-9)
    assert ground_tilt("front", "right", long_foot, PARAMS) >= PARAMS.max_foot_tilt
    goal = KickGoal(0.2, 0.0, math.radians(90), 1.0)
    side_kicks = [c for c in kicks(goal, "right", long_foot, PARAMS, [PARAMS.windup_distance]) if c.face == "side"]
    assert side_kicks and max(abs(c.tilt) for c in side_kicks) == pytest.approx(side)
    # the plate reaching 20 mm ahead of its sole frame (a sole frame under the ankle): its toe or heel,
    # tilted either way, still keeps ground_clearance at the tighter limit
    ahead = with_(long_foot, sole_centre_x=0.02)
    limit = ground_tilt("side", "right", ahead, PARAMS)
    assert limit < side
    for sign in (1.0, -1.0):
        tilted = pose_matrix([0.1, 0.1, PARAMS.kick_height, 0.0, sign * limit, 0.0])[None]
        assert plate_bottom(tilted, ahead, "right")[0] >= PARAMS.ground_clearance - 1e-9
