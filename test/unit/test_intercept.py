"""Kicking a rolling ball: the ball model against the simulation's ball, the impact relative to the
ball, interception (the foot meets the predicted ball, the robot waits standing), clear UNREACHABLE
answers, kick_distance, re-aiming while waiting, and lying balls planned exactly as before."""
import math

import numpy as np
import pytest

from dynamic_kick.ball_motion import BallMotion, rolled_distance, speed_for_distance
from dynamic_kick.engine import GoalRejected, GoalUnreachable, KickEngine, KickGoal
from dynamic_kick.geometry import matrix_pose, pose_matrix
from dynamic_kick.goal_places import GoalPlaces
from dynamic_kick.intercept import impact
from dynamic_kick.robot_config import load_robot_yaml
import robot_checks

ROBOT = load_robot_yaml()
PLACES = GoalPlaces.of(ROBOT)


def in_process(kin):
    return robot_checks.in_process(ROBOT, kin)


def rolling_goal(e, through_ahead, through_aside, heading_deg, speed_there, after, kick_deg=0.0, kick_speed=1.0,
                 t0=0.0):
    """A ball that passes (ahead, aside) (goal_places units) at `after` s from t0 with speed_there,
    travelling along heading_deg: where it is and how fast at t0."""
    a = e.params.ball_deceleration
    h = np.array([math.cos(math.radians(heading_deg)), math.sin(math.radians(heading_deg))])
    v0 = speed_there + a * after
    back = v0 * after - 0.5 * a * after * after
    p = np.array([PLACES.x(through_ahead), PLACES.y(through_aside)]) - back * h
    return KickGoal(float(p[0]), float(p[1]), math.radians(kick_deg), kick_speed, ball_vx=float(v0 * h[0]),
                    ball_vy=float(v0 * h[1]), stamp=t0)


def contact_point(plan, e):
    """Where the kicking foot's contact point is at the contact, in base_footprint (the sole's origin
    moved by the plan's contact offset: the point the foot is aimed with)."""
    foot = plan.foot.sample(plan.t_contact)
    from_footprint = np.linalg.inv(plan.footprint)
    ball_in_support = plan.ball - e.params.contact_radius * plan.direction
    xy = from_footprint @ np.array([ball_in_support[0], ball_in_support[1], 0.0, 1.0])
    return foot, xy[:2]


def soles_in_base(plan, t):
    """(left, right) soles in base_link at time t of a plan."""
    support = np.linalg.inv(pose_matrix(plan.trunk.sample(t)))
    flying = support @ pose_matrix(plan.foot.sample(t))
    return (support, flying) if plan.support == "left" else (flying, support)


# ---------------------------------------------------------------- the ball model
def test_ball_model_is_the_simulations_ball():
    from dynamic_kick.sim import KidSim
    sim = KidSim(robot=ROBOT, imu_noise=False)
    sim.reset(ball_position=(0.6, 0.8), ball_velocity=(0.8, 0.3))
    start = np.array(sim.ball_state()[0][:2])
    model = BallMotion(start[0], start[1], 0.8, 0.3, sim.time, KickEngine(ROBOT).params.ball_deceleration)
    worst = 0.0
    for _ in range(1600):
        sim.step()
        worst = max(worst, float(np.linalg.norm(np.array(sim.ball_state()[0][:2]) - model.position_at(sim.time))))
    sim.close()
    assert worst < 0.01, worst        # within a centimetre over 3.2 s and 1.2 m of rolling
    assert model.stop_time - model.t0 == pytest.approx(math.hypot(0.8, 0.3) / 0.3)
    assert np.allclose(model.velocity_at(model.stop_time + 1.0), 0.0)


def test_kick_distance_and_speed_are_inverse():
    p = KickEngine(ROBOT).params
    model = (p.ball_deceleration, p.ball_roll_gain, p.ball_roll_offset)
    for d in (0.1, 0.3, 1.0, 2.5):
        assert rolled_distance(speed_for_distance(d, *model), *model) == pytest.approx(d)
    assert speed_for_distance(2.0, *model) > speed_for_distance(1.0, *model) > speed_for_distance(0.1, *model)
    # a slow kick rolls on at its speed, a fast one slides first and keeps less of it
    assert rolled_distance(0.3, *model) == pytest.approx(0.3 ** 2 / (2 * p.ball_deceleration))
    assert rolled_distance(1.4, *model) < 0.6 * 1.4 ** 2 / (2 * p.ball_deceleration)


def test_impact_relative_to_the_ball():
    gain = 1.0
    # a lying ball: the foot aims where the ball should go, at kick_speed / gain
    aim, foot = impact((0.0, 0.0), 0.3, 1.2, gain)
    assert aim == pytest.approx(0.3) and foot == pytest.approx(1.2)
    # any ball velocity: the ball leaves with the asked velocity by V = u + gain (v_foot - u.d) d
    for u in ((-0.6, 0.0), (0.0, -0.5), (0.3, 0.1), (-0.4, 0.4)):
        for yaw, speed in ((0.0, 1.0), (math.radians(-40), 0.8)):
            aim, foot = impact(u, yaw, speed, 1.3)
            d = np.array([math.cos(aim), math.sin(aim)])
            after = np.array(u) + 1.3 * (foot - np.dot(u, d)) * d
            assert np.allclose(after, speed * np.array([math.cos(yaw), math.sin(yaw)]), atol=1e-9)
    # a ball rolling across is met with the foot turned against its motion
    aim, _ = impact((0.0, -0.5), 0.0, 1.0, 1.0)
    assert aim > math.radians(20)


# ---------------------------------------------------------------- interception
@pytest.mark.parametrize("ahead,aside,heading,speed,kick_deg", [
    (1.25, 1.0, 180, 0.4, 0),      # toward the robot, in front of the left foot
    (1.25, -0.6, 90, 0.3, 0),      # across, from the right
    (1.25, 0.6, -90, 0.3, 20),     # across, from the left, kicked a little left
    (1.05, -1.0, 0, -0.25, 0),     # slowly away from the toes of the right foot (0.25 m/s now)
])
def test_the_foot_meets_the_predicted_ball(kinematics, ahead, aside, heading, speed, kick_deg):
    e, left, right, bias = in_process(kinematics)
    if speed > 0:
        goal = rolling_goal(e, ahead, aside, heading, speed, after=1.9, kick_deg=kick_deg)
    else:   # rolling from (ahead, aside) now
        goal = KickGoal(PLACES.x(ahead), PLACES.y(aside), math.radians(kick_deg), 1.0, ball_vx=-speed, stamp=0.0)
    plan = e.plan(goal, left, right, com_bias=bias)
    ball_then, velocity_then = plan.ball_motion.state_at(plan.t_contact)
    # the plan's ball is where the ball will be at the contact
    ball = np.linalg.inv(plan.footprint) @ np.array([plan.ball[0], plan.ball[1], 0.0, 1.0])
    assert np.linalg.norm(ball[:2] - ball_then) < 0.005
    # the foot's speed along the aim, relative to the ball's, sends it off as asked
    v = plan.foot.sample(plan.t_contact, 1)[:2]
    u = plan.footprint[:2, :2] @ velocity_then
    d = v / np.linalg.norm(v)
    after = u + e.params.kick_speed_gain * (np.linalg.norm(v) - u @ d) * d
    yaw = math.atan2(after[1], after[0]) - math.atan2(plan.footprint[1, 0], plan.footprint[0, 0])
    assert math.degrees(yaw) == pytest.approx(kick_deg, abs=0.5)
    assert np.linalg.norm(after) == pytest.approx(1.0, rel=0.01)
    # the robot waits standing (both feet down, nothing moves) before the kick starts
    if plan.phases[0][0] == "wait":
        t0, t1 = plan.phases[0][1:]
        for t in np.linspace(t0, t1, 7):
            assert np.allclose(plan.foot.sample(t), plan.foot.sample(t0), atol=1e-9)
            assert np.allclose(plan.trunk.sample(t), plan.trunk.sample(t0), atol=1e-9)
        assert plan.foot.sample(t1)[2] == pytest.approx(0.0, abs=1e-9)
    # the whole kick passes the robot model (IK, joint limits, the legs apart)
    check = kinematics.validate(plan.samples(0.005), e.params.min_leg_distance)
    assert check.ok, check.reason


def test_a_far_ball_rolling_in_is_a_goal(kinematics):
    # 0.9 m away (5.6 reach), far outside the kickable area: valid, because where it will be at contact counts
    e, left, right, bias = in_process(kinematics)
    goal = KickGoal(PLACES.x(5.6), PLACES.y(-1.0), 0.0, 1.0, ball_vx=-0.66, ball_vy=0.0, stamp=0.0)
    with pytest.raises(GoalRejected):
        e.plan(KickGoal(goal.ball_x, goal.ball_y, 0.0, 1.0), left, right, com_bias=bias)
    plan = e.plan(goal, left, right, com_bias=bias)
    assert e.params.kickable_x[0] <= plan.ball_motion.position_at(plan.t_contact)[0] <= e.params.kickable_x[1]


def test_unreachable_with_the_reason(kinematics):
    e, left, right, bias = in_process(kinematics)
    with pytest.raises(GoalUnreachable, match="misses the kickable area"):
        # rolling past far ahead
        e.plan(KickGoal(PLACES.x(4.4), PLACES.y(7.5), 0.0, 1.0, ball_vx=0.0, ball_vy=-0.8), left, right, com_bias=bias)
    with pytest.raises(GoalUnreachable, match="arrives too fast"):
        # at the toes in well under a second
        e.plan(KickGoal(PLACES.x(2.8), PLACES.y(-1.0), 0.0, 1.0, ball_vx=-0.8, ball_vy=0.0), left, right, com_bias=bias)


def test_lying_balls_are_planned_as_before(kinematics):
    e, left, right, bias = in_process(kinematics)
    for args in (PLACES.goal(1.25, -1.125, 0, 2 / 3), PLACES.goal(1.25, 0.625, 60, 2 / 3)):
        a = e.plan(KickGoal(*args), left, right, com_bias=bias)
        b = e.plan(KickGoal(*args, ball_vx=0.0, ball_vy=0.0, kick_distance=0.0, stamp=None), left, right,
                   com_bias=bias)
        assert a.phases == b.phases and a.t_contact == b.t_contact and a.ball_motion is None
        assert np.allclose(a.foot.sample_array(np.linspace(a.start_time, a.end_time, 50)),
                           b.foot.sample_array(np.linspace(a.start_time, a.end_time, 50)))


def test_kick_distance_sets_the_foot_speed(kinematics):
    e, left, right, bias = in_process(kinematics)
    lying = (PLACES.x(1.25), PLACES.y(-1.125))
    plan = e.plan(KickGoal(*lying, 0.0, 0.0, kick_distance=1.2), left, right, com_bias=bias)
    want = speed_for_distance(1.2, e.params.ball_deceleration, e.params.ball_roll_gain,
                              e.params.ball_roll_offset) / e.params.kick_speed_gain
    assert plan.foot_velocity == pytest.approx(want)
    with pytest.raises(GoalRejected, match="kick_distance"):
        e.plan(KickGoal(*lying, 0.0, 0.0, kick_distance=50.0), left, right, com_bias=bias)
    with pytest.raises(GoalRejected, match="kick_distance"):
        e.plan(KickGoal(*lying, 0.0, 1.0, kick_distance=-1.0), left, right, com_bias=bias)


def test_a_fresh_estimate_while_waiting_replans_without_a_jump(kinematics):
    e, left, right, bias = in_process(kinematics)
    goal = rolling_goal(e, 1.25, -0.6, 90, 0.3, after=2.3)
    plan = e.plan(goal, left, right, com_bias=bias)
    assert plan.phases[0][0] == "wait"
    t = plan.phases[0][1] + 0.5 * (plan.phases[0][2] - plan.phases[0][1])
    # the behaviour's estimate, 50 ms later: the ball 1 cm off its predicted place, a little faster
    p, v = plan.ball_motion.state_at(t)
    fresh = KickGoal(float(p[0]) + 0.01, float(p[1]), 0.0, 1.0, ball_vx=float(v[0]), ball_vy=float(v[1]) + 0.02,
                     stamp=t)
    new = e.replan(fresh, plan, t)
    # the soles where they are (in base_link; the new kick may stand on the other foot), nothing moving
    assert np.allclose(soles_in_base(new, t), soles_in_base(plan, t), atol=1e-6)
    for spline in (new.foot, new.trunk):
        assert np.allclose(spline.sample(t, 1), 0.0, atol=1e-9)
    assert abs(new.t_contact - plan.t_contact) < 0.5
    ball = np.linalg.inv(new.footprint) @ np.array([new.ball[0], new.ball[1], 0.0, 1.0])
    assert np.linalg.norm(ball[:2] - new.ball_motion.position_at(new.t_contact)) < 0.005
    assert matrix_pose(new.footprint) is not None
