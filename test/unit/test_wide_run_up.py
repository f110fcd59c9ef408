"""The run-up turned past max_run_up_turn (wide_run_up.py, the search's last passes): a ball just ahead
of the toes between the feet, kicked 30 deg across at the region's top speed, is refused by every other
pass (the contact's poses pass, but no run-up within max_run_up_turn brings the foot there); with the
wide passes it plans, the run-up turned past max_run_up_turn, the foot never moving away from the ball
on its way in and meeting it along the kick direction; the kick does what was asked in the
simulation. Goals placed from the robot's feet and stance (goal_places)."""
import math
from dataclasses import replace

import numpy as np
import pytest

from dynamic_kick import feet_search
from dynamic_kick.controller import KickController, Sensors
from dynamic_kick.engine import GoalUnreachable, KickGoal
from dynamic_kick.evaluation import Worker, task
from dynamic_kick.goal_places import GoalPlaces
from dynamic_kick.keyframes import RUN_UP_ADVANCE, kick_times
from dynamic_kick.kick_params import KickParams
from dynamic_kick.robot_config import load_robot_yaml
from dynamic_kick.wide_run_up import wide_turn
import robot_checks

ROBOT = load_robot_yaml()
# the contact swing (swing_retries.py, tried before the wide passes) plans some of these kicks too:
# off here, so that the wide passes are what plans them
PARAMS = replace(KickParams.from_dict(ROBOT.kick_defaults), max_swing_turn=0.0)
PLACES = GoalPlaces.of(ROBOT, PARAMS)
# 1.0625 x (half the sole + the ball) ahead (the kid humanoid: x 0.17 m, 1 cm clear of the toes),
# between the feet, kicked 30 deg to one side at 14/15 of max_kick_speed (1.4 m/s); mirrored
BETWEEN = [(1.0625, 0.0, side * 30.0, 14 / 15) for side in (1, -1)]


def standing():
    return Sensors(t=0.0, joints=dict(ROBOT.standing_joints))


def test_the_run_up_is_timed_so_the_foot_never_moves_away_from_the_ball():
    """Within acos(2 / RUN_UP_ADVANCE) the run-up takes 2 s / v as it always did; turned further, no
    longer than RUN_UP_ADVANCE s cos(turn) / v, where the quintic's start along the kick direction is
    at rest and never backwards; the wide turn lies past max_run_up_turn and short of a right angle,
    where the run-up is no faster than the contact."""
    v, w = 1.4 / PARAMS.kick_speed_gain, 0.2
    s = w - PARAMS.contact_radius - PARAMS.contact_margin
    for u in (0.0, 0.3, -0.6):
        assert kick_times(w, v, PARAMS, u) == kick_times(w, v, PARAMS)
    wide = wide_turn(PARAMS)
    assert PARAMS.max_run_up_turn < wide < math.pi / 2
    T = kick_times(w, v, PARAMS, wide)[0]
    assert T == pytest.approx(max(RUN_UP_ADVANCE * s * math.cos(wide) / v, PARAMS.min_phase_time / 2))
    assert T > PARAMS.min_phase_time / 2
    # the quintic from rest over the chord (s long, turned by `wide`) to v along the kick direction
    x = np.linspace(0.0, 1.0, 2001)
    chord = s * (10 * x**3 - 15 * x**4 + 6 * x**5)
    end = v * T * (-4 * x**3 + 7 * x**4 - 3 * x**5)
    along, across = math.cos(wide) * chord + end, math.sin(wide) * chord
    assert np.all(np.diff(along) >= -1e-12) and np.all(np.diff(across) >= -1e-12)
    # and never faster than the contact's foot speed
    speed = np.hypot(np.diff(along), np.diff(across)) / (T * (x[1] - x[0]))
    assert np.max(speed) <= v * 1.001


def run_up(plan):
    """(turn, the most the foot moves back from the ball along the kick direction, the largest angle
    of its way off the kick direction through the constant-speed stretch, its peak speed) of a plan's
    kick phase up to the contact."""
    start, _end = plan.phase_times("kick")
    d = np.asarray(plan.direction, float)
    ts = np.linspace(start, plan.t_contact, 400)
    xy = np.array([plan.foot.sample(t)[:2] for t in ts])
    # the constant-speed stretch's start: from there on the foot moves at the contact's velocity
    velocity = np.array([plan.foot.sample(t, 1)[:2] for t in ts])
    off_stretch = np.linalg.norm(velocity - plan.foot_velocity * d, axis=1) > 1e-6
    entry = int(np.nonzero(off_stretch)[0][-1]) + 1
    assert plan.t_contact - ts[entry] > 0.005      # a stretch of some length before the contact
    chord = xy[entry] - xy[0]
    turn = math.atan2(d[0] * chord[1] - d[1] * chord[0], chord @ d)
    along = xy @ d
    back = float(np.max(np.maximum.accumulate(along) - along))
    way = np.diff(xy[entry:], axis=0)
    off = max(abs(math.atan2(d[0] * q[1] - d[1] * q[0], q @ d)) for q in way)
    return turn, back, off, float(np.max(np.linalg.norm(velocity, axis=1)))


@pytest.mark.parametrize("place", BETWEEN)
def test_a_ball_between_the_feet_kicked_across_plans_only_with_the_run_up_turned_wider(kinematics, monkeypatch, place):
    goal = KickGoal(*PLACES.goal(*place))
    controller = KickController(ROBOT, kinematics, PARAMS)
    with monkeypatch.context() as m:
        m.setattr(feet_search, "wide_run_ups", lambda *a, **k: None)
        with pytest.raises(GoalUnreachable) as refused:
            controller.plan_kick(goal, standing())
    assert "foot:" in str(refused.value)
    plan = controller.plan_kick(goal, standing())
    assert plan.search_pass.get("wide_run_up")
    turn, back, off, peak = run_up(plan)
    assert abs(turn) > PARAMS.max_run_up_turn + 0.1
    assert back < 1e-4          # the foot never moves away from the ball on its way in
    assert off < 1e-3           # and meets it along the kick direction
    assert peak <= 1.001 * plan.foot_velocity   # no faster than it meets the ball


@pytest.fixture(scope="module")
def worker():
    return Worker()


@pytest.mark.parametrize("place", BETWEEN)
def test_a_ball_between_the_feet_kicked_across_is_kicked_in_the_simulation(worker, place):
    """That kick in the simulation: the robot up, the ball within 15 deg and 20 % of what was asked, the
    legs never touching."""
    goal = PLACES.goal(*place)
    robot_checks.assert_kicked_as_asked(worker.run(task("dynamic", goal, seed=3, params={"max_swing_turn": 0.0})),
                                        goal)
