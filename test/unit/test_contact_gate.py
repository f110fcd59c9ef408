"""The reach bound as a gate of the search (FootSearch.contact_possible, feet_search.plan_feet): after the
first pass, a foot none of whose contact poses (face, contact point, tilt of the pass's grid, the flying
sole at the ball at the moment of contact, the trunk where the trunk model puts it) passes the robot model is not searched
again — neither the later passes (trunk lowered, pelvis turned) nor the retries on the shorter stretch.
The answer is the same as without the gate (an UNREACHABLE reason names the first pass's closest misses);
only the searching that could not find a kick is left out.
Goals placed from the robot's feet and stance (goal_places)."""
import pytest

from dynamic_kick import search
from dynamic_kick.controller import KickController, Sensors
from dynamic_kick.engine import GoalUnreachable, KickGoal
from dynamic_kick.goal_places import GoalPlaces
from dynamic_kick.kick_params import KickParams
from dynamic_kick.robot_config import load_robot_yaml
from dynamic_kick.search import FootSearch

ROBOT = load_robot_yaml()
PARAMS = KickParams.from_dict(ROBOT.kick_defaults)
PLACES = GoalPlaces.of(ROBOT, PARAMS)


def standing():
    return Sensors(t=0.0, joints=dict(ROBOT.standing_joints))


def searched(kinematics, goal, monkeypatch, gate):
    """(the answer, [(foot, pass variant)] whose kicks were searched) with the gate on or off."""
    calls = []
    ranked = FootSearch.ranked_kicks

    def counted(self):
        calls.append((self.kicking, tuple(sorted(self.variant))))
        return ranked(self)
    with monkeypatch.context() as m:
        m.setattr(search, "CONTACT_GATE", gate)
        m.setattr(FootSearch, "ranked_kicks", counted)
        try:
            answer = KickController(ROBOT, kinematics, PARAMS).plan_kick(goal, standing())
        except GoalUnreachable as e:
            answer = str(e)
    return answer, calls


def test_a_ball_no_foot_can_be_at_is_not_searched_beyond_the_first_pass(kinematics, monkeypatch):
    # far out beside the left foot (1.875 half stances), kicked 90 deg to the right: no foot's sole can be
    # at the ball (test_reach_bound)
    goal = KickGoal(*PLACES.goal(1.25, 1.875, -90.0, 0.5))
    without, every = searched(kinematics, goal, monkeypatch, False)
    with_gate, gated = searched(kinematics, goal, monkeypatch, True)
    # the same first pass's closest misses name what stops each foot (the leg's span)
    assert isinstance(without, str) and isinstance(with_gate, str)
    assert with_gate.startswith(without.split("; nearest")[0]) and "would have to reach" in with_gate
    assert "right foot: the right leg would have to reach" in with_gate
    # every pass (the late ones too) x 2 feet without the gate
    assert len(every) == 2 * (len(search.SEARCHES["default"]["passes"]) + len(search.SEARCHES["default"]["late_passes"]))
    assert [v for _, v in gated] == [(), ()]                       # the first pass only, both feet


@pytest.mark.parametrize("ahead,aside,deg", [(1.0, 1.875, -30.0), (1.0, -1.875, 30.0)])
def test_a_kick_only_the_later_passes_find_still_plans(kinematics, monkeypatch, ahead, aside, deg):
    # a ball beyond a foot's outer edge kicked 30 deg inward (test_reach_kicks): the first pass has no
    # kick, the contact is there with the trunk lowered and the pelvis turned
    goal = KickGoal(*PLACES.goal(ahead, aside, deg, 2 / 3))
    without, _ = searched(kinematics, goal, monkeypatch, False)
    with_gate, _ = searched(kinematics, goal, monkeypatch, True)
    assert not isinstance(without, str) and not isinstance(with_gate, str)
    assert with_gate.kicking_foot == without.kicking_foot
