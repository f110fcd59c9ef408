"""The phase table and the keyframes it gives: the windup is defined in one place, every phase has its
rule, the foot reaches the targets the table names."""
import math

import numpy as np
import pytest

from dynamic_kick.candidates import Candidate
from dynamic_kick.ball import ball_reach
from dynamic_kick.keyframes import FOOT_TARGETS, PHASE_TABLE, KickGeometry, KickKeyframes, rest_time
from dynamic_kick.kick_params import KickParams
from dynamic_kick.kick_plan import PHASES, KickGoal
from dynamic_kick.robot_config import load_robot_yaml

ROBOT = load_robot_yaml()
PARAMS = KickParams.from_dict(ROBOT.kick_defaults)
HALF = ROBOT.foot_distance / 2
FOOTPRINT = np.eye(4)
FOOTPRINT[1, 3] = HALF      # base_footprint HALF to the left of the (right) support sole


def keyframes(goal, candidate, **params):
    p = KickParams.from_dict({**ROBOT.kick_defaults, **params})
    geometry = KickGeometry.of(goal, candidate, FOOTPRINT, ROBOT, p)
    keys = KickKeyframes(goal, candidate, geometry, FOOTPRINT, ROBOT, p,
                         balance=lambda foot: (np.array([0, 0, p.trunk_height, 0, 0, 0.0]), np.zeros(2)),
                         servo_time=lambda a, b: 0.0)
    start_foot = np.array([0, ROBOT.foot_distance, 0, 0, 0, 0.0])
    start_trunk = np.array([0, HALF, 0.42, 0, 0, 0.0])
    return keys.build(0.0, [(0.0, start_trunk)], [(0.0, start_foot)], 0, np.zeros(2)), geometry, p


def test_table_is_the_seven_phases_each_with_a_known_rule():
    assert tuple(p.name for p in PHASE_TABLE) == PHASES
    for p in PHASE_TABLE:
        assert p.foot in FOOT_TARGETS
        assert p.trunk in ("balanced", "hold", "standing")
        assert p.timing in ("trunk_speed", "foot_speed", "kick_speed")
    windup = [p for p in PHASE_TABLE if p.foot == "kick_ready"]
    assert [p.name for p in windup] == ["windup"]


def test_windup_ends_at_the_kick_ready_point_at_kick_height():
    goal = KickGoal(0.2, 0.0, math.radians(20), 1.0)       # left foot kicks, right foot supports
    plan, g, p = keyframes(goal, Candidate("left", 0.15, 0.0))
    t0, t1 = plan.phase_times("windup")
    foot = plan.foot.sample(t1)
    # the toe's middle at Eq. (2): ball - windup * direction
    toe = foot[:2] + np.array([math.cos(foot[5]), math.sin(foot[5])]) * ROBOT.sole_length / 2
    assert np.allclose(toe, g.ball - 0.15 * g.direction, atol=1e-9)
    assert foot[2] == pytest.approx(p.kick_height)
    assert foot[5] == pytest.approx(math.radians(20))


def test_phase_durations_follow_their_rules():
    goal = KickGoal(0.2, 0.0, 0.0, 1.2)
    plan, g, p = keyframes(goal, Candidate("left", 0.15, 0.0))
    d = {n: t1 - t0 for n, t0, t1 in plan.phases}
    # raise: straight up foot_rise at foot_speed (rest to rest)
    assert d["raise_foot"] == pytest.approx(rest_time(p.foot_rise, p.foot_speed, p.min_phase_time))
    # the trunk moved HALF sideways at trunk_speed, then settles
    assert d["trunk_to_support"] == pytest.approx(rest_time(HALF, p.trunk_speed, p.min_phase_time)
                                                  + p.settle_time)
    # the kick runs at the goal's foot speed through the contact
    v = plan.foot.sample(plan.t_contact, 1)[:2]
    assert np.linalg.norm(v) == pytest.approx(1.2 / p.kick_speed_gain, rel=1e-6)


def test_slow_stretches_only_the_named_phase():
    goal = KickGoal(0.2, 0.0, 0.0, 1.0)
    cand = Candidate("left", 0.15, 0.0)
    p = PARAMS
    geometry = KickGeometry.of(goal, cand, FOOTPRINT, ROBOT, p)
    def build(slow):
        k = KickKeyframes(goal, cand, geometry, FOOTPRINT, ROBOT, p,
                          balance=lambda foot: (np.array([0, 0, p.trunk_height, 0, 0, 0.0]), np.zeros(2)),
                          servo_time=lambda a, b: 0.0, slow=slow)
        plan = k.build(0.0, [(0.0, np.array([0, HALF, 0.42, 0, 0, 0.0]))],
                       [(0.0, np.array([0, ROBOT.foot_distance, 0, 0, 0, 0.0]))], 0, np.zeros(2))
        return {n: t1 - t0 for n, t0, t1 in plan.phases}
    a, b = build({}), build({"windup": 2.0})
    assert b["windup"] == pytest.approx(2 * a["windup"])
    assert all(a[n] == pytest.approx(b[n]) for n in a if n != "windup")


def test_ball_reach_is_a_sphere_cut():
    R = 0.07
    assert ball_reach(0.0, R, 0.0) == pytest.approx(0.0)
    assert ball_reach(R - 0.0, R, 0.0) == pytest.approx(R)       # at the equator: the radius
    assert ball_reach(0.02, R, 0.0) == pytest.approx(math.sqrt(R * R - (R - 0.02) ** 2))


def test_a_turned_run_up_meets_the_ball_along_the_kick_direction():
    goal = KickGoal(0.2, 0.0, math.radians(20), 1.0)
    straight, g0, p = keyframes(goal, Candidate("left", 0.2, 0.0))
    turned, g1, _ = keyframes(goal, Candidate("left", 0.2, 0.0, approach=0.5))
    # the kick-ready point is off Eq. (2)'s line, the run-up as long, turned by the approach
    entry = g1.contact_point - p.contact_margin * g1.direction
    run_up = entry - g1.ready_point
    assert np.linalg.norm(run_up) == pytest.approx(0.2 - p.contact_radius - p.contact_margin)
    assert math.atan2(run_up[1], run_up[0]) == pytest.approx(math.radians(20) + 0.5)
    assert np.allclose(g0.ready_point, g0.ball - 0.2 * g0.direction)
    # through the contact the foot moves along the kick direction at the goal's speed either way
    for plan in (straight, turned):
        v = plan.foot.sample(plan.t_contact, 1)[:2]
        assert v == pytest.approx(g1.foot_velocity * g1.direction, abs=1e-6)
