"""A class of goals that only the shorter constant-speed stretch reaches (search.STRETCH_FRACTION,
candidates.shortest_stretch): a ball just inside one foot, ahead of the stance, kicked 90 degrees out over
that foot by the other foot's inner side (from between the feet). With the whole stretch (contact_margin either side of the
contact) the poses before the contact lie beyond the leg's span; with the stretch shortened (and the
same run-up) the kick-ready point comes nearer the ball and the kick plans, the foot at full speed only
the shorter stretch before the contact; in the simulation the ball goes where it was asked at the speed
asked (robot up, within 15 deg and 20 %, the legs never touching). Goals placed from the robot's feet and
stance (goal_places)."""
import pytest

from dynamic_kick import search
from dynamic_kick.candidates import shortest_stretch
from dynamic_kick.controller import KickController, Sensors
from dynamic_kick.engine import GoalUnreachable, KickGoal
from dynamic_kick.evaluation import Worker, task
from dynamic_kick.goal_places import GoalPlaces
from dynamic_kick.kick_params import KickParams
from dynamic_kick.robot_config import load_robot_yaml
import robot_checks

ROBOT = load_robot_yaml()
PARAMS = KickParams.from_dict(ROBOT.kick_defaults)
PLACES = GoalPlaces.of(ROBOT, PARAMS)
# 1.44 x (half the sole + the ball) ahead (the kid humanoid: x 0.23 m), 0.625 x half the stance to one
# side (y 0.05 m: just inside that foot), kicked 90 deg to that side at 2/3 of max_kick_speed (1.0 m/s),
# mirrored
ACROSS = [(1.4375, side * 0.625, side * 90) for side in (-1, 1)]


def standing():
    return Sensors(t=0.0, joints=dict(ROBOT.standing_joints))


@pytest.mark.parametrize("ahead,aside,deg", ACROSS)
def test_a_side_kick_from_between_the_feet_plans_with_the_shorter_stretch(kinematics, monkeypatch, ahead, aside, deg):
    goal = KickGoal(*PLACES.goal(ahead, aside, deg, 2 / 3))
    controller = KickController(ROBOT, kinematics, PARAMS)
    with monkeypatch.context() as m:
        m.setattr(search, "STRETCH_FRACTION", 1.0)      # the whole stretch only: as before
        m.setitem(search.SEARCHES["default"], "late_passes", ())   # and no late passes (com_shift.py)
        with pytest.raises(GoalUnreachable) as refused:
            controller.plan_kick(goal, standing())
    assert "would have to reach" in str(refused.value) or "cannot reach" in str(refused.value)
    plan = controller.plan_kick(goal, standing())
    assert plan.kicking_foot == ("left" if aside < 0 else "right")
    # at full speed only the shorter stretch before the contact, still speeding up before it
    stretch = shortest_stretch(PARAMS, goal.kick_speed, search.STRETCH_FRACTION)
    assert stretch < 0.75 * PARAMS.contact_margin
    v = plan.foot_velocity

    def speed(before):
        return float(sum(x * x for x in plan.foot.sample(plan.t_contact - before / v, 1)[:3]) ** 0.5)
    assert speed(0.9 * stretch) == pytest.approx(v, rel=0.01)
    assert speed(0.5 * (stretch + PARAMS.contact_margin)) < 0.97 * v


@pytest.fixture(scope="module")
def worker():
    return Worker()


@pytest.mark.parametrize("ahead,aside,deg", ACROSS)
def test_a_side_kick_from_between_the_feet_is_kicked_in_the_simulation(worker, ahead, aside, deg):
    goal = PLACES.goal(ahead, aside, deg, 2 / 3)
    robot_checks.assert_kicked_as_asked(worker.run(task("dynamic", goal, seed=3)), goal)
