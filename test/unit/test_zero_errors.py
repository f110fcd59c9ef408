"""The legs apart on a robot whose joint zeros are off (zero_errors.py): the spread of the legs' distance
the mechanism computes against drawn zero errors, the search's preference (the goals planned the
same), and a kick in the simulation on the randomized robot whose zeros bring the legs of the plan
most at risk closest: the legs never touch."""
import math
from dataclasses import replace

import numpy as np
import pytest

from dynamic_kick.controller import KickController, Sensors
from dynamic_kick.engine import GoalRejected, GoalUnreachable, KickParams
from dynamic_kick.feasibility import Feasibility
from dynamic_kick.goal_places import GoalPlaces
from dynamic_kick.reach_region import QUICK, region_goals
from dynamic_kick.zero_errors import ZERO_ERROR_SIGMAS, closest_poses, distance_spread

ERROR = math.radians(1.5)


def crossing_pose(kinematics, distance=0.012):
    """The standing pose with the left hip rolled inward (the left leg towards the right one) until the
    legs are `distance` apart: bisection on the roll."""
    names = kinematics.joint_names
    q = np.array([kinematics.robot.standing_joints.get(n, 0.0) for n in names])
    roll = next(i for i, n in enumerate(names) if n in kinematics.robot.legs["left"].joints
                and "roll" in n.lower() and "hip" in n.lower())
    step = np.eye(12)[roll]
    # the way the roll brings the legs together: the one where they meet sooner, scanned 0.01 rad a step
    ways = []
    for sign in (1.0, -1.0):
        a = next((k * 0.01 for k in range(1, 60) if kinematics.leg_distance(q + sign * k * 0.01 * step)[0] < distance),
                 None)
        if a is not None:
            ways.append((a, sign))
    hi, sign = min(ways)
    lo = hi - 0.01
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        if kinematics.leg_distance(q + sign * mid * step)[0] > distance:
            lo = mid
        else:
            hi = mid
    return q + sign * lo * np.eye(12)[roll]


def test_spread_is_that_of_drawn_zero_errors(kinematics):
    q = crossing_pose(kinematics)
    d, sd = distance_spread(kinematics.leg_distances, q[None], ERROR)
    assert abs(d[0] - 0.012) < 1e-4 and sd[0] > 1e-3
    rng = np.random.default_rng(5)
    drawn = kinematics.leg_distances(q[None] + rng.uniform(-ERROR, ERROR, (600, 12)))[0]
    assert abs(np.std(drawn) - sd[0]) < 0.2 * sd[0]
    assert abs(np.mean(drawn) - d[0]) < 0.5 * sd[0]
    # at the margin asked, the legs of hardly any drawn robot meet
    assert np.mean(drawn < d[0] - ZERO_ERROR_SIGMAS * sd[0]) < 0.01


def test_closest_poses_are_the_minima_nearest_first():
    assert closest_poses([5, 3, 4, 2, 2, 6, 1]) == [6, 4, 1]
    assert closest_poses([1.0, 2.0]) == [0, 1]


def quick_goals(kinematics):
    return region_goals(QUICK, GoalPlaces.of(kinematics.robot))


@pytest.fixture(scope="module")
def at_risk(kinematics):
    """The quick grid's goals planned without the margin (joint_zero_error 0): (goal, plan, angles,
    distance less the margin at the closest pose, that pose's angles) of those whose plan misses the
    margin, most at risk first."""
    robot = kinematics.robot
    params = replace(KickParams.from_dict(robot.kick_defaults), joint_zero_error=0.0)
    controller = KickController(robot, kinematics, params)
    sensors = Sensors(t=0.0, joints=dict(robot.standing_joints))
    check = Feasibility(robot, replace(params, joint_zero_error=ERROR), kinematics)
    out = []
    for g in quick_goals(kinematics):
        try:
            plan = controller.plan_kick(g, sensors)
        except (GoalRejected, GoalUnreachable):
            continue
        samples = plan.samples()
        angles = kinematics.trajectory_angles(samples)
        rows = check.risky_rows(samples)
        if check.zero_error_verdict(samples, angles, rows).ok:
            continue
        d, sd = distance_spread(kinematics.leg_distances, angles[rows], ERROR)
        k = int(np.argmin(d - ZERO_ERROR_SIGMAS * sd))
        out.append((g, float(d[k] - ZERO_ERROR_SIGMAS * sd[k]), angles[rows][k]))
    return sorted(out, key=lambda x: x[1])


def test_goals_planned_the_same_and_plans_keep_the_margin(kinematics, at_risk):
    """Every goal the search plans without the margin it plans with it (the first plan is kept when no
    other keeps the margin), and of the plans that missed it some now keep it."""
    assert at_risk, "no plan of the quick grid misses the margin: nothing to try"
    robot = kinematics.robot
    params = KickParams.from_dict(robot.kick_defaults)
    assert params.joint_zero_error > 0
    controller = KickController(robot, kinematics, params)
    sensors = Sensors(t=0.0, joints=dict(robot.standing_joints))
    check = Feasibility(robot, params, kinematics)
    kept = 0
    for g, _, _ in at_risk:
        plan = controller.plan_kick(g, sensors)       # raises if the goal lost its plan
        samples = plan.samples()
        kept += check.zero_error_verdict(samples, kinematics.trajectory_angles(samples),
                                         check.risky_rows(samples)).ok
    assert kept >= len(at_risk) / 2


def test_kick_on_the_robot_whose_zeros_meet_the_legs(kinematics, at_risk):
    """Of the plans missing the margin without it (the five most at risk) and 100 randomized robots, the
    pair whose joint zeros bring the legs closest at the plan's closest pose (they meet there as that
    robot's motors hold the joints): with the YAML's parameters that goal's kick on that robot keeps
    the legs apart in the simulation, stands and is on target."""
    from dynamic_kick.sim import KidSim
    from dynamic_kick.sim_kick import run_kick
    from dynamic_kick.robot_config import DEFAULT_URDF
    robot = kinematics.robot
    sim = KidSim(DEFAULT_URDF, robot=robot, realism="randomized")
    names = kinematics.joint_names
    poses = np.array([pose for _, _, pose in at_risk[:5]])
    held = {}
    for seed in range(100):
        sim.reset(seed=seed)
        offsets = np.array([sim.faults.joint_offset.get(n, 0.0) for n in names])
        d = kinematics.leg_distances(poses - offsets)[0]    # the motors hold command - zero offset
        held[(int(np.argmin(d)), seed)] = float(np.min(d))
    (k, seed), closest = min(held.items(), key=lambda kv: kv[1])
    assert closest < 0.0, "no robot's zeros meet the legs of the plans most at risk"
    goal = at_risk[k][0]
    controller = KickController(robot, kinematics, KickParams.from_dict(robot.kick_defaults))
    out = run_kick(sim, controller, goal, seed=seed)
    assert out.status == "kicked", out.reason
    assert out.leg_contacts == 0, out.leg_contact_links
    assert not out.fell
    assert out.ball_hit and out.direction_error <= 15.0
