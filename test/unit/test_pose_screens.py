"""The search's screens (pose_screens.PoseScreens) answer as the robot model does: check_groups as one
check_arrays call per trunk until one passes; first_passing as validate_poses trunk by trunk; a check
whose first pose failed before with the same trunk (another pass asking again, another phase, another
distance for the IK's failure) gets the model's own answer; and a whole planning call with the screens
plans and refuses as one with a fresh screen per search."""
import numpy as np
import pytest

from dynamic_kick import feet_search
from dynamic_kick.controller import KickController, Sensors
from dynamic_kick.engine import GoalUnreachable, KickGoal
from dynamic_kick.geometry import pose_matrix
from dynamic_kick.kinematics import Kinematics
from dynamic_kick.pose_screens import PoseScreens
from dynamic_kick.robot_config import DEFAULT_URDF, load_robot_yaml

ROBOT = load_robot_yaml()
with open(DEFAULT_URDF) as _f:
    URDF = _f.read()


@pytest.fixture(scope="module")
def kin():
    return Kinematics(ROBOT, URDF)


def trunks(xs):
    """Trunks over the left sole at the standing height, moved along y (toward the right foot and
    beyond: the legs cross, the support leg leaves its reach)."""
    return np.array([pose_matrix([0.0, y, 0.40, 0.0, 0.0, 0.0]) for y in xs])


FEET = np.array([pose_matrix([0.02, -0.12, 0.03, 0.0, 0.0, 0.0]), pose_matrix([0.10, -0.12, 0.03, 0.0, 0.0, 0.0]),
                 pose_matrix([0.40, -0.12, 0.03, 0.0, 0.0, 0.0])])
INTO = pose_matrix([0.0, -0.07, 0.0, 0.0, 0.0, 0.0])    # the right sole slid into the left one


def answer(check):
    return (check.ok, check.index, check.kind, check.reason, check.links, check.distance)


def test_check_groups_answers_as_check_arrays(kin):
    """Each trunk's answer is check_arrays' on the trunk repeated, in order, up to the first that passes."""
    ts = trunks([0.5, -0.3, -0.06, 0.0, -0.12])
    for feet in (FEET, FEET[:2], FEET[:1]):
        for distance in (0.0, 0.01, None):
            groups = kin.check_groups("left", ts, feet, distance)
            alone = [kin.check_poses("left", np.repeat(t[None], len(feet), 0), feet, distance) for t in ts]
            passing = next((k for k, a in enumerate(alone) if a[0]), None)
            assert len(groups) == (len(ts) if passing is None else passing + 1)
            for g, a in zip(groups, alone):
                assert (g[0], g[1], g[2], g[4], g[5]) == (a[0], a[1], a[2], a[4], a[5])


def test_first_passing_and_repeats_answer_as_the_model(kin):
    """first_passing as validate_poses trunk by trunk, and validate_poses through the screens as the
    model's, the second time too (the failure kept), in another phase and at another distance."""
    screens = PoseScreens(kin)
    kinds = set()
    for ys in ([0.5, -0.3, 0.0], [-0.3, 0.5], [0.5, -0.06, -0.12], [0.5, -0.3]):
        ts = trunks(ys)
        for round_ in range(2):
            k, failures = screens.first_passing("left", ts, FEET[:2], "kick", 0.0)
            alone = [kin.validate_poses("left", np.repeat(t[None], 2, 0), FEET[:2], "kick", 0.0) for t in ts]
            passing = next((i for i, a in enumerate(alone) if a.ok), None)
            assert k == passing
            assert [answer(f) for f in failures] == [answer(a) for a in alone[:len(failures)]]
            assert len(failures) == (len(ts) if passing is None else passing)
            for t in list(ts) + list(trunks([-0.035])):
                for feet in (FEET[:1], INTO[None], np.array([INTO, FEET[2]])):
                    for phase, distance in (("windup", 0.01), ("kick", 0.0), ("kick", None)):
                        a = kin.validate_poses("left", np.repeat(t[None], len(feet), 0), feet, phase, distance)
                        b = screens.validate_poses("left", np.repeat(t[None], len(feet), 0), feet, phase, distance)
                        assert answer(a) == answer(b)
                        kinds.add(a.kind)
    assert {"", "ik", "collision"} <= kinds      # every kind of answer was compared


@pytest.mark.parametrize("goal", [KickGoal(0.20, 0.09, 0.0, 0.8), KickGoal(0.16, -0.14, 1.4, 1.2),
                                  KickGoal(0.25, 0.15, -1.5, 1.4)])
def test_plans_and_refusals_as_with_a_screen_per_search(kin, goal, monkeypatch):
    """A planning call whose passes share one PoseScreens plans the same samples, or refuses with the
    same reason, as one whose every search keeps its own."""
    def plan():
        controller = KickController(ROBOT, kin)
        try:
            p = controller.plan_kick(goal, Sensors(t=0.0, joints=dict(ROBOT.standing_joints)))
        except GoalUnreachable as e:
            return "unreachable", str(e)
        return "planned", np.array([np.concatenate([s.trunk.ravel(), s.flying_foot.ravel()]) for s in p.samples(0.01)])
    shared = plan()
    monkeypatch.setattr(feet_search, "PoseScreens", lambda model: None)   # each FootSearch its own
    own = plan()
    assert shared[0] == own[0]
    if shared[0] == "planned":
        np.testing.assert_array_equal(shared[1], own[1])
    else:
        assert shared[1] == own[1]
