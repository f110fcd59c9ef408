"""The trunk's shift over the support foot keeps its ZMP zmp_margin inside the support foot's edge
(zmp_timing.py), and a randomized robot that tipped over its support foot's outer edge as the shift
stopped -- its joint zeros off, its support sole tilted while both feet stood -- now stands."""
import math
from dataclasses import replace

import numpy as np
import pytest

from dynamic_kick.controller import KickController, Sensors
from dynamic_kick.engine import KickGoal, KickParams
from dynamic_kick.kinematics import Kinematics
from dynamic_kick.robot_config import DEFAULT_URDF, GRAVITY, load_robot_yaml
from dynamic_kick.sim import KidSim
from dynamic_kick.sim_kick import run_kick
from dynamic_kick.zmp_timing import edge_distance, shift_time, stabilizing_target

ROBOT = load_robot_yaml()


@pytest.fixture(scope="module")
def kinematics():
    return Kinematics(ROBOT, open(DEFAULT_URDF).read())


def test_the_edge_is_the_nearer_of_plate_and_cleats_along_the_direction():
    plate = ROBOT.plate("right")
    hy = min(plate.half_width, ROBOT.cleat_y)
    centre = plate.centre
    assert edge_distance(ROBOT, "right", centre, (0.0, -1.0)) == pytest.approx(hy)
    assert edge_distance(ROBOT, "right", centre + (0.0, 0.01), (0.0, -1.0)) == pytest.approx(hy + 0.01)
    diagonal = np.array([1.0, -1.0]) / math.sqrt(2.0)
    assert edge_distance(ROBOT, "right", centre, diagonal) == pytest.approx(hy * math.sqrt(2.0))
    assert edge_distance(ROBOT, "right", centre + (0.0, -0.2), (0.0, -1.0)) == 0.0   # outside already


def test_no_margin_no_bound_and_a_longer_shift_for_a_wider_margin():
    p = KickParams.from_dict(ROBOT.kick_defaults)
    args = ("right", (0.0, 0.08), (0.0, 0.0), 0.39)
    assert shift_time(ROBOT, replace(p, zmp_margin=0.0), *args) == 0.0
    times = [shift_time(ROBOT, replace(p, zmp_margin=m), *args) for m in (0.01, 0.02, 0.03)]
    assert times[0] < times[1] < times[2]
    # a margin wider than the foot leaves a quarter of the edge's distance: a long shift, not a stall
    assert math.isfinite(shift_time(ROBOT, replace(p, zmp_margin=1.0), *args))


def _zmp_past_target(plan, robot, params):
    """The largest distance the plan's ZMP (CoM less height / g times its acceleration) runs past the
    stabilizing point toward the support foot's edge in trunk_to_support and trunk_back, and that edge's
    distance (m)."""
    target = stabilizing_target(robot, params, plan.support)
    out, edge = -math.inf, None
    for name in ("trunk_to_support", "trunk_back"):
        t0, t1 = plan.phase_times(name)
        start, end = plan.trunk.sample(t0)[:2], plan.trunk.sample(t1)[:2]
        u = (end - start) / np.linalg.norm(end - start)
        u = u if name == "trunk_to_support" else -u
        edge = edge_distance(robot, plan.support, target, u)
        for t in np.linspace(t0, t1, 400):
            pose, acc = plan.trunk.sample(t), plan.trunk.sample(t, 2)
            zmp = pose[:2] + plan.com_bias_at(t) - pose[2] / GRAVITY * acc[:2]
            out = max(out, float((zmp - target) @ u))
    return out, edge


def test_the_planned_shift_keeps_its_zmp_the_margin_inside_the_edge(kinematics):
    params = KickParams.from_dict(ROBOT.kick_defaults)
    assert params.zmp_margin > 0.0
    sensors = Sensors(t=0.0, joints=dict(ROBOT.standing_joints))
    goal = KickGoal(0.2, 0.09, 0.0, 1.0)      # a straight kick with the left foot: the shift is sideways
    past = {}
    for margin in (0.0, params.zmp_margin):
        c = KickController(ROBOT, kinematics, replace(params, zmp_margin=margin))
        plan = c.plan_kick(goal, sensors)
        past[margin], edge = _zmp_past_target(plan, ROBOT, params)
    # the bound holds (the CoM's offset from base_link moves a little with the leg: 1 mm)
    assert past[params.zmp_margin] <= edge - params.zmp_margin + 1e-3
    # and it binds: trunk_speed alone runs the ZMP nearer the edge than the margin allows
    assert past[0.0] > edge - params.zmp_margin + 5e-3


def test_a_randomized_robot_that_tipped_over_its_support_foot_as_the_shift_stopped_now_stands(kinematics):
    """Seed 1145 of reach_benchmark's randomized sample (its joint zeros stand the support sole 2-3 deg
    tilted while both feet are down): with trunk_speed alone it tipped over the right foot's outer edge
    in trunk_to_support, with the ZMP's room kept it kicks the ball where it was sent."""
    goal = KickGoal(0.23, -0.10, math.radians(45.0), 0.6)
    sim = KidSim(DEFAULT_URDF, robot=ROBOT, realism="randomized")
    params = KickParams.from_dict(ROBOT.kick_defaults)
    outcomes = {}
    for margin in (0.0, params.zmp_margin):
        c = KickController(ROBOT, kinematics, replace(params, zmp_margin=margin))
        outcomes[margin] = run_kick(sim, c, goal, seed=1145)
    before, after = outcomes[0.0], outcomes[params.zmp_margin]
    assert before.fell and before.fall_phase == "trunk_to_support" and before.fall_side == "outer side"
    assert not after.fell and after.success and after.leg_contacts == 0
    assert after.direction_error < 15.0
