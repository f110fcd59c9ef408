"""Kick engine: the paper's equations on hand-worked cases, splines, phases, the feet never crossing."""
import math
import os
import re

import numpy as np
import pytest

from dynamic_kick.engine import (PHASES, GoalRejected, GoalUnreachable, KickEngine, KickGoal,
                                 stop_plan)
from dynamic_kick.foot_selection import (contact_point_in_foot, eq1_foot, foot_yaw,
                                         select_kicking_foot)
from dynamic_kick.geometry import pose_matrix
from dynamic_kick.ball import foot_ball_gap
from dynamic_kick.robot_config import load_robot_yaml
from dynamic_kick.spline import Keyframe, QuinticSpline
import robot_checks

ROBOT = load_robot_yaml()
HALF = ROBOT.foot_distance / 2
LEFT = pose_matrix([0, HALF, -0.42, 0, 0, 0])      # soles in base_link, standing
RIGHT = pose_matrix([0, -HALF, -0.42, 0, 0, 0])


def engine(**params):
    e = KickEngine(ROBOT)
    for k, v in params.items():
        setattr(e.params, k, v)
    return e


# ---- Eq. (1) and the corridor
def test_eq1_hand_cases():
    # ball ahead-right, kicked straight: beta - alpha > 0 -> right foot
    assert eq1_foot(math.atan2(-0.05, 0.2), 0.0) == "right"
    # ball ahead-right kicked further right: beta - alpha < 0 -> left foot (Fig. 1)
    assert eq1_foot(math.atan2(-0.05, 0.2), math.radians(-45)) == "left"
    assert eq1_foot(math.atan2(0.05, 0.2), math.radians(45)) == "right"


def test_corridor_overrides_eq1_outside():
    # outside the corridor the ball's side decides, whatever the direction
    assert select_kicking_foot(0.2, -0.148, math.radians(-40), corridor_width=0.2) == "right"
    assert select_kicking_foot(0.2, 0.15, math.radians(60), corridor_width=0.2) == "left"
    # inside it, Eq. (1)
    assert select_kicking_foot(0.2, -0.05, math.radians(-45), corridor_width=0.2) == "left"


# ---- 45 degree rule and Eq. (2)
def test_foot_yaw_45_degree_rule():
    assert foot_yaw(math.radians(30)) == pytest.approx(math.radians(30))
    assert foot_yaw(math.radians(-45)) == pytest.approx(math.radians(-45))
    assert foot_yaw(math.radians(60)) == pytest.approx(math.radians(-30))   # side of the foot
    assert foot_yaw(math.radians(-90)) == pytest.approx(0.0)
    for deg in range(-90, 91, 5):
        assert abs(foot_yaw(math.radians(deg))) <= math.pi / 4 + 1e-9


def test_contact_point_front_or_side():
    from dynamic_kick.foot_plate import FootPlate
    centred = FootPlate(0.0, 0.0, 0.09, 0.05, 0.02)
    assert contact_point_in_foot(0.2, centred) == (0.09, 0.0)
    assert contact_point_in_foot(math.radians(80), centred) == (0.0, 0.05)
    assert contact_point_in_foot(math.radians(-80), centred) == (0.0, -0.05)
    ahead = FootPlate(0.02, -0.01, 0.09, 0.05, 0.02)     # the plate's centre off the sole frame
    assert contact_point_in_foot(0.2, ahead, 0.01) == pytest.approx((0.11, 0.0))
    assert contact_point_in_foot(math.radians(80), ahead) == pytest.approx((0.02, 0.04))
    assert contact_point_in_foot(math.radians(-80), ahead) == pytest.approx((0.02, -0.06))


def test_kick_ready_point_is_eq2():
    e = engine(windup_distance=0.16)
    goal = KickGoal(0.2, -0.09, math.radians(20), 1.0)
    plan = e.plan(goal, LEFT, RIGHT)
    d = np.array([math.cos(goal.kick_yaw), math.sin(goal.kick_yaw)])
    assert np.allclose(plan.kick_ready_point, plan.ball - 0.16 * d)
    # the ball in the support (left) sole frame: footprint is HALF to the right of the left sole
    assert plan.support == "left"
    assert np.allclose(plan.ball, [0.2, -0.09 - HALF])


# ---- splines
def test_quintic_meets_boundary_conditions():
    s = QuinticSpline([Keyframe(0, 0, 0, 0), Keyframe(1.0, 1.0, 2.0, -1.0), Keyframe(1.5, 0.5)])
    assert s.sample(0) == pytest.approx(0)
    assert s.sample(1.0) == pytest.approx(1.0)
    assert s.sample(1.0, 1) == pytest.approx(2.0)
    assert s.sample(1.0, 2) == pytest.approx(-1.0)
    assert s.sample(1.5) == pytest.approx(0.5)
    assert s.sample(1.5, 1) == pytest.approx(0.0, abs=1e-9)


def test_spline_c2_continuous_at_keyframes():
    s = QuinticSpline([Keyframe(0, 0), Keyframe(0.4, 0.3, 1.0, 2.0), Keyframe(1.0, -0.2)])
    eps = 1e-6
    for d in (0, 1, 2):
        assert s.sample(0.4 - eps, d) == pytest.approx(s.sample(0.4 + eps, d), abs=1e-3)


def test_plan_splines_are_continuous():
    plan = engine().plan(KickGoal(0.2, -0.09, 0.0, 1.5), LEFT, RIGHT)
    ts = np.linspace(plan.start_time, plan.end_time, 3000)
    pos = np.array([plan.foot.sample(t) for t in ts])
    step = np.abs(np.diff(pos, axis=0)).max()
    assert step < 0.005   # no jumps: under 5 mm per 1.4 ms sample


# ---- phases and timing
def test_phases_in_order_and_timed_from_distance():
    e = engine()
    near = e.plan(KickGoal(0.25, -0.09, 0.0, 1.0), LEFT, RIGHT)   # kick-ready point beside the foot
    far = e.plan(KickGoal(0.40, -0.09, 0.0, 1.0), LEFT, RIGHT)    # ... 15 cm ahead of it
    assert [p[0] for p in near.phases] == list(PHASES)
    for (_, a0, a1), (_, b0, _b1) in zip(near.phases, near.phases[1:]):
        assert a1 > a0 and b0 == pytest.approx(a1)
    windup = {p[0]: p[2] - p[1] for p in far.phases}["windup"]
    windup_near = {p[0]: p[2] - p[1] for p in near.phases}["windup"]
    assert windup > windup_near        # a farther ball takes a longer windup
    assert near.phase_at(near.t_contact) == "kick"


def test_kick_reaches_foot_speed_for_requested_ball_speed():
    e = engine()
    plan = e.plan(KickGoal(0.2, -0.09, 0.3, 1.5), LEFT, RIGHT)
    v = plan.foot.sample(plan.t_contact, 1)[:2]
    assert np.linalg.norm(v) == pytest.approx(1.5 / e.params.kick_speed_gain, rel=1e-3)
    assert np.dot(v / np.linalg.norm(v), plan.direction) == pytest.approx(1.0, abs=1e-6)


def test_ends_standing_in_default_pose():
    plan = engine().plan(KickGoal(0.2, 0.09, -0.3, 1.0), LEFT, RIGHT)
    assert plan.kicking_foot == "left"
    end = plan.sample(plan.end_time)
    assert end.done
    assert np.allclose(end.flying_foot[:3, 3], [0, ROBOT.foot_distance, 0], atol=1e-9)
    assert np.allclose(end.trunk[:2, 3], [0, HALF], atol=1e-9)


# ---- reach: plans for goals the flat-rectangle check and the 2D paths refused, checked in 3D
def in_process(kin):
    return robot_checks.in_process(ROBOT, kin)


def assert_kickable(e, kin, plan, goal):
    """What a user checks: the foot kicks the ball in the asked direction at the asked speed, the legs
    keep min_leg_distance apart and reach every pose (dense samples), the lifted foot keeps off the
    ball (a sphere) until the kick."""
    v = plan.foot.sample(plan.t_contact, 1)[:2]
    assert np.linalg.norm(v) == pytest.approx(goal.kick_speed / e.params.kick_speed_gain, rel=1e-3)
    assert np.dot(v / np.linalg.norm(v), plan.direction) == pytest.approx(1.0, abs=1e-6)
    samples = plan.samples(0.005)
    check = kin.validate(samples, e.params.min_leg_distance)
    assert check.ok, check.reason
    before = [s for s in samples if s.t < plan.phase_times("kick")[0]]
    gap = foot_ball_gap(np.array([s.flying_foot for s in before]), plan.ball, ROBOT, e.params,
                        plan.kicking_foot)
    lifted = np.array([s.flying_foot[2, 3] > 0.002 for s in before])
    assert gap[lifted].min() > 0.0


@pytest.mark.parametrize("bx,by,deg,foot", [
    (0.15, 0.0, 0, "left"), (0.15, 0.0, 0, "right"),        # between the feet, straight, either foot
    (0.20, -0.08, 30, "right"),                              # ahead of the right foot, 30 deg inward
    (0.20, 0.05, 60, "right"), (0.20, -0.05, -60, "left"),   # side kicks with the inner side
    (0.17, 0.10, 90, "right"), (0.17, -0.10, -90, "left"),
])
def test_plans_for_goals_refused_before(kinematics, bx, by, deg, foot):
    e, left, right, bias = in_process(kinematics)
    goal = KickGoal(bx, by, math.radians(deg), 1.0)
    plan = e.plan(goal, left, right, com_bias=bias, foot=foot)
    assert plan.kicking_foot == foot
    assert_kickable(e, kinematics, plan, goal)


def test_side_kick_pushes_with_the_side_of_the_foot(kinematics):
    e, left, right, bias = in_process(kinematics)
    plan = e.plan(KickGoal(0.17, 0.10, math.radians(90), 1.0), left, right, com_bias=bias)
    foot = plan.sample(plan.t_contact).flying_foot
    # the 45 degree rule: a 90 deg kick turns the foot by 0; its side (y axis) faces the kick direction
    assert abs(math.atan2(foot[1, 0], foot[0, 0])) < 1e-4
    assert np.dot(foot[:2, 1], plan.direction) == pytest.approx(1.0, abs=1e-4)


def test_ball_beyond_reach_is_unreachable_with_the_limit_named(kinematics):
    e, left, right, bias = in_process(kinematics)
    with pytest.raises(GoalUnreachable) as info:
        # far to the left, kicked to the right: the foot would have to get 0.2 m beyond its stance
        e.plan(KickGoal(0.26, 0.15, math.radians(-90), 1.0), left, right, com_bias=bias)
    reason = str(info.value)
    assert "left foot:" in reason and "right foot:" in reason
    # each foot names what stopped its closest candidate: the leg's span, a joint, or two links
    for part in reason.split("; "):
        assert re.search(r"hip to ankle|out of reach|[LR](Hip|Knee|Ankle)\w+|_leg and|ball", part), part
        assert "closest:" in part


def test_ball_past_the_legs_span_is_named_so_before_the_later_passes(kinematics):
    """A ball far past the toes: each foot's reason starts with the plain kick's limit, the leg's span
    (what a behaviour can act on: walk closer), not with what the trunk-lowered passes ran into."""
    e, left, right, bias = in_process(kinematics)
    with pytest.raises(GoalUnreachable) as info:
        e.plan(KickGoal(0.38, -0.05, 0.0, 1.0), left, right, com_bias=bias)
    reason = str(info.value)
    for foot in ("left", "right"):
        part = reason.split("%s foot: " % foot)[1]
        assert part.startswith("the %s leg would have to reach" % foot), reason
        assert "hip to ankle" in part.split(";")[0], reason
    assert not re.search(r"-\d+%", reason), reason      # no negative share of a speed


# ---- foot selection falls back when the preferred foot cannot reach
def test_other_foot_when_preferred_cannot_reach():
    def only_right_support(samples):
        ok = samples[0].support == "right"
        return ok, "" if ok else "left support leg out of reach"
    e = KickEngine(ROBOT, reachability=only_right_support)
    # Eq. (1) prefers the right foot (ball dead ahead, kicked straight: beta - alpha = 0) ...
    goal = KickGoal(0.25, 0.0, 0.0, 1.0)
    assert select_kicking_foot(goal.ball_x, goal.ball_y, goal.kick_yaw, e.params.corridor_width) == "right"
    assert KickEngine(ROBOT).plan(goal, LEFT, RIGHT).kicking_foot == "right"
    # ... but with the left leg unable to stand on, the left foot kicks
    assert e.plan(goal, LEFT, RIGHT).kicking_foot == "left"


def test_unreachable_names_both_feet():
    e = KickEngine(ROBOT, reachability=lambda s: (False, "out of reach"))
    with pytest.raises(GoalUnreachable, match="left foot.*right foot|right foot.*left foot"):
        e.plan(KickGoal(0.2, 0.0, 0.0, 1.0), LEFT, RIGHT)


@pytest.mark.parametrize("goal,match", [
    (KickGoal(float("nan"), 0, 0, 1), "finite"),
    (KickGoal(0.2, 0, float("inf"), 1), "finite"),
    (KickGoal(0.2, 0, 0, -1), "positive"),
    (KickGoal(0.2, 0, 0, 0), "positive"),
    (KickGoal(0.2, 0, 0, 50), "max_kick_speed"),
    (KickGoal(1.5, 0, 0, 1), "kickable area"),
    (KickGoal(0.2, 0, math.pi, 1), "backwards"),
])
def test_bad_goals_rejected_with_reason(goal, match):
    with pytest.raises(GoalRejected, match=match):
        engine().plan(goal, LEFT, RIGHT)


# ---- replanning and stopping
def test_replan_during_windup_moves_to_new_ball():
    e = engine()
    plan = e.plan(KickGoal(0.2, -0.09, 0.0, 1.0), LEFT, RIGHT)
    t = {p[0]: p for p in plan.phases}["windup"][1] + 0.02
    before = plan.sample(t)
    new = e.replan(KickGoal(0.24, -0.11, 0.2, 1.0), plan, t)
    assert new.support == plan.support
    assert np.allclose(new.sample(t).flying_foot, before.flying_foot, atol=1e-9)   # continuous
    assert np.allclose(new.foot.sample(t, 1), plan.foot.sample(t, 1), atol=1e-9)
    assert np.allclose(new.ball, [0.24, -0.11 - HALF])


def test_replan_after_contact_is_refused():
    e = engine()
    plan = e.plan(KickGoal(0.2, -0.09, 0.0, 1.0), LEFT, RIGHT)
    with pytest.raises(GoalRejected, match="past its windup"):
        e.replan(KickGoal(0.2, -0.09, 0.0, 1.0), plan, plan.t_contact + 0.01)


def test_stop_brings_foot_down_and_trunk_back():
    e = engine()
    plan = e.plan(KickGoal(0.2, -0.09, 0.0, 1.0), LEFT, RIGHT)
    t = {p[0]: p for p in plan.phases}["windup"][1] + 0.05
    stop = stop_plan(e, plan, t)
    assert np.allclose(stop.sample(t).flying_foot, plan.sample(t).flying_foot, atol=1e-9)
    end = stop.sample(stop.end_time)
    assert end.flying_foot[2, 3] == pytest.approx(0.0, abs=1e-9)
    assert np.allclose(end.trunk[:2, 3], [0, -HALF], atol=1e-9)
    # standing height again, not the crouch of the kick
    assert end.trunk[2, 3] == pytest.approx(0.42, abs=1e-9)
    assert plan.sample(t).trunk[2, 3] < 0.41
    assert min(s.flying_foot[2, 3] for s in stop.samples(0.005)) > -1e-6   # never below the ground


def test_shifted_plan_is_the_same_kick_later():
    # a kick planned while the clock ran on starts from its beginning at the first control step
    plan = engine().plan(KickGoal(0.2, -0.09, 0.2, 1.0), LEFT, RIGHT, t0=5.0)
    ref = engine().plan(KickGoal(0.2, -0.09, 0.2, 1.0), LEFT, RIGHT, t0=5.0)
    plan.shift(1.25)
    assert plan.start_time == pytest.approx(6.25) and plan.t_contact == pytest.approx(ref.t_contact + 1.25)
    for t in np.linspace(ref.start_time, ref.end_time, 37):
        a, b = plan.sample(t + 1.25), ref.sample(t)
        assert a.phase == b.phase
        assert np.allclose(a.trunk, b.trunk) and np.allclose(a.flying_foot, b.flying_foot)
        assert np.allclose(plan.com_bias_at(t + 1.25), ref.com_bias_at(t))


# ---- another humanoid: other proportions, names and axes (urdf/small_humanoid.*), nothing tuned to the kid
@pytest.fixture(scope="module")
def small():
    from dynamic_kick.kinematics import Kinematics
    from dynamic_kick.robot_config import PACKAGE_ROOT
    robot = load_robot_yaml(os.path.join(PACKAGE_ROOT, "urdf", "small_humanoid.yaml"))
    with open(os.path.join(PACKAGE_ROOT, "urdf", "small_humanoid.urdf")) as f:
        return robot, Kinematics(robot, f.read())


@pytest.mark.parametrize("ahead,aside,deg,foot", [
    (1.25, -1.0, 0, "right"), (1.25, -1.0, 30, "right"),    # ahead of the right foot: straight, 30 inward
    (1.25, 0.6, 60, "right"), (1.1, -1.0, -90, "left"),      # side kicks
])
def test_another_humanoid_plans_in_its_own_proportions(small, ahead, aside, deg, foot):
    from dynamic_kick.goal_places import GoalPlaces
    robot, kin = small
    e = KickEngine(robot, reachability=kin.check, com_model=kin.com_for_poses, servos=kin)
    joints = dict(robot.standing_joints)
    left, right = kin.soles_in_base(joints)
    bias = kin.com_in_support("left", joints)[:2] - np.linalg.inv(left)[:2, 3]
    goal = KickGoal(*GoalPlaces.of(robot, e.params).goal(ahead, aside, deg, 0.6))
    plan = e.plan(goal, left, right, com_bias=bias, foot=foot)
    samples = plan.samples(0.005)
    check = kin.validate(samples, e.params.min_leg_distance)
    assert check.ok, check.reason
    v = plan.foot.sample(plan.t_contact, 1)[:2]
    assert np.dot(v / np.linalg.norm(v), plan.direction) == pytest.approx(1.0, abs=1e-6)
    # its legs' span comes from its own kinematics, not the kid's 0.339 m
    assert e.reach.span_max < 0.3


def test_replan_in_the_windup_with_the_robot_model(kinematics):
    e, left, right, bias = in_process(kinematics)
    plan = e.plan(KickGoal(0.2, -0.09, 0.0, 1.0), left, right, com_bias=bias)
    t = plan.phase_times("windup")[0] + 0.05
    goal = KickGoal(0.22, -0.06, math.radians(25), 1.2)
    new = e.replan(goal, plan, t)
    assert new.kicking_foot == plan.kicking_foot
    assert np.allclose(new.sample(t).flying_foot, plan.sample(t).flying_foot, atol=1e-9)
    assert np.allclose(new.foot.sample(t, 1), plan.foot.sample(t, 1), atol=1e-9)
    check = kinematics.validate(new.samples(0.005), e.params.min_leg_distance)
    assert check.ok, check.reason
    v = new.foot.sample(new.t_contact, 1)[:2]
    assert np.dot(v / np.linalg.norm(v), new.direction) == pytest.approx(1.0, abs=1e-6)
