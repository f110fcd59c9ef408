"""The flying foot swung about its contact point through the contact (contact_swing.py, swing_retries.py):
near balls kicked fast and diagonally, whose knee or hip pitch would be at its speed limit through the
constant-speed stretch (the foot meeting the ball below min_contact_speed_fraction of its speed), are
refused without the swing and planned with it; the point that meets the ball still runs straight along
the kick direction at the kick's speed, the face square to it at the contact; every plan made without
the swing is unchanged; and the swung kick sends the ball where and as fast as asked in the simulation."""
import hashlib
from dataclasses import replace

import numpy as np
import pytest

from dynamic_kick.contact_swing import swing_angles, swung
from dynamic_kick.controller import KickController
from dynamic_kick.engine import GoalUnreachable, KickGoal
from dynamic_kick.evaluation import Worker, task
from dynamic_kick.geometry import inverse, matrix_rpy
from dynamic_kick.goal_places import GoalPlaces
from dynamic_kick.kinematics import Kinematics
from dynamic_kick.robot_config import DEFAULT_URDF, DEFAULT_YAML, load_robot_yaml
from dynamic_kick.urdf_text import read_urdf

from robot_checks import assert_kicked_as_asked

# near balls (in reaches ahead, half stances aside) kicked at 14/15 of max_kick_speed 15-30 deg across
# the kicking foot's front: the leg passes under its hip as it runs through the contact
FAST_NEAR = ((0.875, 1.25, -15.0, 14 / 15), (0.875, -1.25, 15.0, 14 / 15), (0.875, 0.0, 30.0, 14 / 15),
             (1.0625, 0.0, -30.0, 14 / 15), (0.875, 0.625, -15.0, 14 / 15))


@pytest.fixture(scope="module")
def kid():
    robot = load_robot_yaml(DEFAULT_YAML)
    kinematics = Kinematics(robot, read_urdf(DEFAULT_URDF))
    controller = KickController(robot, kinematics)
    left, right = kinematics.soles_in_base(dict(robot.standing_joints))
    return robot, controller.engine, left, right


def plan_or_reason(engine, goal, left, right, **params):
    before = engine.params
    engine.params = replace(before, **params)
    try:
        return engine.plan(goal, left, right), ""
    except GoalUnreachable as e:
        return None, str(e)
    finally:
        engine.params = before


def stretch_times(plan, params):
    half = params.contact_margin / plan.foot_velocity
    return np.linspace(plan.t_contact - half, plan.t_contact + half, 11)


def test_a_turn_about_a_point_keeps_the_point_and_the_angles_add_up():
    """swung: the point stays where it is, the sole's distance to it too, the yaw grows by the turn;
    swing_angles: zero at the stretch's middle, rate x time across the stretch, half rate x time over
    the run-up and the follow-through (quintics from and to rest)."""
    pose = np.array([0.05, 0.2, 0.058, 0.2, 0.0, -0.3])
    point = np.array([0.13, 0.21])
    turned = swung(pose, point, 0.3)
    assert np.linalg.norm(turned[:2] - point) == pytest.approx(np.linalg.norm(pose[:2] - point))
    assert turned[5] == pytest.approx(-0.0) and turned[2:5] == pytest.approx(pose[2:5])
    a = swing_angles(4.0, (0.04, 0.05, 0.06))
    assert a["contact_out"] - a["contact_in"] == pytest.approx(4.0 * 0.05)
    assert a["contact_in"] - a["ready"] == pytest.approx(4.0 * 0.04 / 2)
    assert a["end"] - a["contact_out"] == pytest.approx(4.0 * 0.06 / 2)


def test_fast_near_kicks_the_servos_refused_plan_with_the_foot_swung(kid):
    """Each goal: without the swing (max_swing_turn 0) UNREACHABLE for a joint at its speed limit through
    the contact, or planned (then the swing must not change it); with it planned. In the swung plans the
    foot turns through the stretch, by at most max_swing_turn either side of its yaw at the contact; the
    point of the foot at the ball at the contact runs straight along the kick direction at the planned
    speed through the whole stretch; and the servos clamped to their speed limits from the kick's start
    move the foot through the contact at min_contact_speed_fraction of that or more."""
    robot, engine, left, right = kid
    p = engine.params
    places = GoalPlaces.of(robot, p)
    swung_plans = 0
    for where in FAST_NEAR:
        goal = KickGoal(*places.goal(*where))
        before, reason = plan_or_reason(engine, goal, left, right, max_swing_turn=0.0)
        plan, why = plan_or_reason(engine, goal, left, right)
        assert plan is not None, (where, why)
        if before is not None:
            continue
        assert "speed limit" in reason, reason
        swung_plans += 1
        ts = stretch_times(plan, p)
        feet = [s.flying_foot for s in plan.samples(ts=ts)]
        yaws = np.array([matrix_rpy(f[:3, :3])[2] for f in feet])
        middle = yaws[len(yaws) // 2]
        assert 0.02 < np.max(np.abs(yaws - middle)) <= p.max_swing_turn + 1e-3, yaws
        # the point of the foot at the ball at the contact (the contact radius before the ball's centre)
        at = np.r_[plan.ball - p.contact_radius * plan.direction, feet[len(feet) // 2][2, 3], 1.0]
        local = inverse(feet[len(feet) // 2]) @ at
        points = np.array([(f @ local)[:2] for f in feet])
        along = (points - points[0]) @ plan.direction
        across = (points - points[0]) @ np.array([-plan.direction[1], plan.direction[0]])
        assert np.max(np.abs(across)) < 0.001, across
        speed = np.diff(along) / np.diff(ts)
        assert speed == pytest.approx(plan.foot_velocity, rel=0.02), speed
        fraction, joint = engine.feasibility().tracked_contact_fraction(plan)
        assert fraction >= p.min_contact_speed_fraction, (where, fraction, joint)
    assert swung_plans >= 3


def test_plans_made_without_the_swing_are_unchanged(kid):
    """Goals over the kid's region at every direction (ahead, aside, direction, speed fraction on a
    coarse grid): planned with and without the swing, the same plan sample by sample or refused both
    times."""
    robot, engine, left, right = kid
    places = GoalPlaces.of(robot, engine.params)
    planned = 0
    for ahead in (0.9375, 1.4375):
        for aside in (-1.25, 0.0, 1.25):
            for deg in (-60.0, -15.0, 0.0, 30.0, 75.0):
                goal = KickGoal(*places.goal(ahead, aside, deg, 2 / 3))
                off, _ = plan_or_reason(engine, goal, left, right, max_swing_turn=0.0)
                if off is None:
                    continue
                on, why = plan_or_reason(engine, goal, left, right)
                assert on is not None, (goal, why)
                assert digest(on) == digest(off), goal
                planned += 1
    assert planned >= 15


def digest(plan):
    h = hashlib.sha1()
    for s in plan.samples(0.01):
        h.update(np.round(np.concatenate([s.trunk.ravel(), s.flying_foot.ravel()]), 6).tobytes())
    return h.hexdigest()


@pytest.mark.parametrize("where, seed, realism", [
    (FAST_NEAR[0], None, "ideal"),
    (FAST_NEAR[3], 1000, "randomized"),
])
def test_a_swung_kick_sends_the_ball_as_asked_in_the_simulation(where, seed, realism):
    """A goal planned only with the swing, kicked in the simulation (ideal robot; a randomized robot,
    closed loop): the robot stays up, the ball goes within 15 deg and 20 % of the direction and speed
    asked, the legs never touch."""
    pytest.importorskip("pybullet")
    w = Worker()
    goal = GoalPlaces.of(w.robot).goal(*where)
    kw = dict(seed=seed, realism=realism)
    if realism != "ideal":
        kw["stabilizer"] = "closed_loop"
    assert_kicked_as_asked(w.run(task("dynamic", goal, **kw)), goal)
