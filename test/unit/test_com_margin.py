"""The planned CoM keeps com_margin inside the support foot's cleats (com_shift.com_verdict, the search's
stage 2): the trunk is held through the kick, so the follow-through carries the CoM toward the ball, and
with the late passes' CoM already held toward it (com_shift.py) the two added up to a planned CoM on
the cleats' line: far kicks that randomized robots fell over. Now those kicks keep the CoM inside, or
are planned otherwise, or refused."""

import numpy as np
import pytest

from dynamic_kick.com_shift import com_verdict
from dynamic_kick.controller import KickController
from dynamic_kick.engine import GoalUnreachable, KickGoal, KickParams
from dynamic_kick.evaluation import Worker, task
from dynamic_kick.geometry import pose_matrix
from dynamic_kick.goal_places import GoalPlaces
from dynamic_kick.kinematics import Kinematics
from dynamic_kick.robot_config import DEFAULT_URDF, DEFAULT_YAML, load_robot_yaml
from dynamic_kick.urdf_text import read_urdf

from robot_checks import assert_kicked_as_asked

SINGLE_SUPPORT = ("raise_foot", "windup", "kick", "move_back", "lower_foot")


def cleat_share(robot, support, com):
    """How far the CoM (x, y) lies from the support plate's middle toward its cleats' rectangle's edge
    (1: on the cleats' line)."""
    return float(np.max(np.abs(np.asarray(com[:2]) - robot.plate(support).centre) / [robot.cleat_x, robot.cleat_y]))


def test_the_verdict_refuses_a_com_past_the_margin_and_names_the_pose():
    """A stand-in CoM model: a CoM within 1 - com_margin of the cleats' half extents passes, one past it
    (forward, sideways) is refused at the pose where it lies, with how far it came."""
    robot = load_robot_yaml(DEFAULT_YAML)
    params = KickParams.from_dict(robot.kick_defaults)
    centre = robot.plate("right").centre
    half = np.array([robot.cleat_x, robot.cleat_y])
    allowed = 1.0 - params.com_margin
    eye = np.eye(4)

    def model_of(coms):
        return lambda support, trunk, foot: np.array(list(coms[int(foot[0, 3])]) + [0.3])

    def feet():
        return {name: pose_matrix([i, 0, 0, 0, 0, 0]) for i, name in enumerate(("ready", "contact_in", "end"))}
    inside = [centre + 0.9 * allowed * half * d for d in ([1, 0], [0, -1], [0.5, 0.5])]
    assert com_verdict(model_of(inside), robot, params, "right", eye, feet()).ok
    for axis in (0, 1):
        past = list(inside)
        past[2] = centre + np.eye(2)[axis] * (allowed + 0.1) * half[axis]
        v = com_verdict(model_of(past), robot, params, "right", eye, feet())
        assert not v.ok and v.kind == "balance" and "end pose" in v.reason, v.reason
        assert v.badness == pytest.approx(0.1)


@pytest.fixture(scope="module")
def kid():
    robot = load_robot_yaml(DEFAULT_YAML)
    return robot, Kinematics(robot, read_urdf(DEFAULT_URDF))


def far_goals(robot, params):
    """Balls far ahead (1.4-1.6 reaches), in front of either foot, between them and beside the flying
    one, kicked straight and 30-45 deg inward, at 2/3 and 14/15 of max_kick_speed: the kicks the late
    passes plan (the flying leg does not reach them with the CoM over the stabilizing point)."""
    places = GoalPlaces.of(robot, params)
    out = []
    for ahead, aside, deg, speed in ((1.625, 0.0, 0.0, 14 / 15), (1.4375, 1.875, 30.0, 2 / 3),
                                     (1.4375, -1.875, -30.0, 2 / 3), (1.625, 1.25, 15.0, 2 / 3),
                                     (1.5, 1.25, 45.0, 14 / 15), (1.625, -1.25, 0.0, 14 / 15),
                                     (1.0625, 1.875, 45.0, 14 / 15), (1.5, -1.875, -45.0, 2 / 3)):
        out.append(KickGoal(*places.goal(ahead, aside, deg, speed)))
    return out


def test_far_kicks_keep_the_com_inside_the_support_foots_cleats(kid):
    """Every far goal that plans: at every single-support sample of the plan the CoM (the robot model)
    lies at most 1 - com_margin / 2 of the way to the support foot's cleats' edge (the check is on the
    kick's poses, the trunk held; the splines between them stay near), and at least three of them
    plan with the CoM held toward the ball."""
    robot, kinematics = kid
    controller = KickController(robot, kinematics)
    engine, params = controller.engine, controller.engine.params
    left, right = kinematics.soles_in_base(dict(robot.standing_joints))
    shifted = 0
    for goal in far_goals(robot, params):
        try:
            plan = engine.plan(goal, left, right)
        except GoalUnreachable:
            continue
        toward = np.zeros(2)
        for s in plan.samples(0.01):
            if s.phase in SINGLE_SUPPORT:
                com = kinematics.com_for_poses(plan.support, s.trunk, s.flying_foot)
                assert cleat_share(robot, plan.support, com) <= 1.0 - params.com_margin / 2, (goal, s.phase, com)
                toward = np.maximum(toward, np.abs(com[:2] - engine.stabilizing_target(plan.support)))
        shifted += bool(np.max(toward / [robot.cleat_x, robot.cleat_y]) > 0.3)
    assert shifted >= 3


@pytest.mark.parametrize("seed, where", [
    # reach_benchmark --set max_com_shift=0.5 --only-gained --kick 30 --realism randomized (session 13):
    (1029, (1.625, 0.0, 0.0, 14 / 15)),       # the CoM held forward, the follow-through to the toes
    (1024, (1.4375, 1.875, 30.0, 2 / 3)),     # held toward the ball inward, to the front inner corner
])
def test_a_randomized_robot_that_fell_over_a_far_kick_now_kicks_it(seed, where):
    """The same far kick on the same randomized robot (closed loop): with com_margin 0 (no check: the
    planned CoM reached the cleats' line) it falls; with the margin it is planned with the CoM inside,
    and the robot stays up and kicks as asked."""
    pytest.importorskip("pybullet")
    w = Worker()
    goal = GoalPlaces.of(w.robot).goal(*where)
    before = w.run(task("dynamic", goal, seed=seed, realism="randomized", params={"com_margin": 0.0}))
    after = w.run(task("dynamic", goal, seed=seed, realism="randomized"))
    assert before["status"] == "kicked" and before["fell"], before
    assert_kicked_as_asked(after, goal)
