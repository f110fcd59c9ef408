"""The support sole flat before it carries the robot alone (sole_flattening.py): with both feet down the
support foot turns against the rest of the robot until its centre of pressure lies where the CoM is; a
randomized robot whose joint zeros stood its support sole on an edge, and that tipped over the sole
as the other foot unloaded, now stands and kicks."""
import math
from dataclasses import replace

import numpy as np
import pytest

from dynamic_kick.controller import KickController
from dynamic_kick.engine import KickGoal
from dynamic_kick.kinematics import Kinematics
from dynamic_kick.robot_config import DEFAULT_URDF, GRAVITY, load_robot_yaml
from dynamic_kick.sim import KidSim
from dynamic_kick.sim_kick import run_kick
from dynamic_kick.sole_flattening import HOLDING_SHARE, SoleFlattening
from dynamic_kick.stabilizer import StabilizerParams

ROBOT = load_robot_yaml()
WEIGHT = 7.0 * GRAVITY
PARAMS = StabilizerParams.from_dict(ROBOT.kick_defaults)


def loads_at(x, y, total):
    """The 4 cells' loads (FL FR BL BR) of the right foot whose CoP is at (x, y) (bilinear)."""
    cx, cy = ROBOT.cleat_x, ROBOT.cleat_y
    centre = ROBOT.plate("right").centre
    u, v = 0.5 + 0.5 * (x - centre[0]) / cx, 0.5 + 0.5 * (y - centre[1]) / cy
    return [total * u * v, total * u * (1 - v), total * (1 - u) * v, total * (1 - u) * (1 - v)]


def run(flat, pressure, double=True, com=(0.0, 0.0, 0.35), seconds=0.5, t0=0.0, other=None):
    """Control steps at 500 Hz with these loads and a live cell's noise (0.3 N); other: the other
    foot's total load (N), None: not read."""
    t, rng = t0, np.random.default_rng(1)
    for _ in range(int(seconds / 0.002)):
        t += 0.002
        cells = None if pressure is None else np.asarray(pressure, float) + rng.normal(0.0, 0.3, 4)
        other_cells = None if other is None else np.full(4, other / 4.0) + rng.normal(0.0, 0.3, 4)
        turn = flat.update(t, "right", double, cells, np.array(com), stamp=t, other_pressure=other_cells)
    return turn.copy(), t


def test_the_loaded_edge_rises_and_the_turn_is_held_and_limited():
    assert PARAMS.flatten_rate > 0 and PARAMS.flatten_limit > 0
    centre = ROBOT.plate("right").centre
    flat = SoleFlattening(PARAMS, ROBOT, WEIGHT)
    inner_back = loads_at(centre[0] - 0.8 * ROBOT.cleat_x, centre[1] + 0.9 * ROBOT.cleat_y, 0.6 * WEIGHT)
    turn, t = run(flat, inner_back, com=(centre[0], centre[1], 0.35))
    assert turn[0] > 0.01 and turn[1] > 0.01          # the +y (inner) and the back edge rise
    held, t = run(flat, inner_back, double=False, t0=t)   # the foot up: the turn holds
    assert np.array_equal(held, turn)
    longer, _ = run(flat, inner_back, seconds=5.0, t0=t)
    assert np.all(np.abs(longer) <= PARAMS.flatten_limit + 1e-12) and longer[0] == pytest.approx(PARAMS.flatten_limit)


def test_a_cop_where_the_com_is_or_a_foot_barely_loaded_turns_nothing():
    centre = ROBOT.plate("right").centre
    flat = SoleFlattening(PARAMS, ROBOT, WEIGHT)
    at_com = loads_at(centre[0] + 0.01, centre[1] - 0.01, 0.6 * WEIGHT)
    turn, _ = run(flat, at_com, com=(centre[0] + 0.01, centre[1] - 0.01, 0.35))
    assert np.allclose(turn, 0.0, atol=1e-3)       # the noise only: under 0.06 deg
    flat.reset()
    edge_light = loads_at(centre[0], centre[1] + 0.9 * ROBOT.cleat_y, 0.1 * WEIGHT)
    turn, _ = run(flat, edge_light)
    assert np.allclose(turn, 0.0)
    flat.reset()
    assert np.allclose(run(flat, None)[0], 0.0)
    off = SoleFlattening(replace(PARAMS, flatten_rate=0.0), ROBOT, WEIGHT)
    assert np.allclose(run(off, edge_light)[0], 0.0)


def test_the_turn_acts_only_while_the_other_foot_holds_the_robot():
    """With the other foot unloaded, turning the support foot would tilt the whole robot towards the
    loaded edge (a robot already rolling over it falls): the turn holds until that foot carries load."""
    centre = ROBOT.plate("right").centre
    inner_back = loads_at(centre[0] - 0.8 * ROBOT.cleat_x, centre[1] + 0.9 * ROBOT.cleat_y, 0.6 * WEIGHT)
    com = (centre[0], centre[1], 0.35)
    flat = SoleFlattening(PARAMS, ROBOT, WEIGHT)
    held, t = run(flat, inner_back, com=com, other=0.5 * HOLDING_SHARE * WEIGHT)
    assert np.allclose(held, 0.0)
    turned, _ = run(flat, inner_back, com=com, other=2.0 * HOLDING_SHARE * WEIGHT, t0=t)
    assert turned[0] > 0.01 and turned[1] > 0.01


def test_the_support_foot_turned_by_its_ankle_alone(kinematics):
    """The turn brings no part of the legs above the support ankle nearer the other leg: the support
    hip and knee keep their angles, the flying leg all of its, and the support sole is turned against
    the trunk by the turn (roll about its x, pitch about its y)."""
    support = "left"
    roll, pitch = 0.05, -0.04
    trunk = np.eye(4)
    trunk[:3, 3] = (0.0, 0.06, 0.36)
    flying = np.eye(4)
    flying[:3, 3] = (0.05, -0.16, 0.04)
    before = kinematics.solve(support, trunk, flying)
    motion = kinematics.ankle_turn(support, before, roll, pitch)
    rest = np.linalg.inv(motion)
    t2, f2 = rest @ trunk, rest @ flying
    after = kinematics.solve(support, t2, f2)
    legs = ROBOT.legs
    for j in legs[support].joints[:4] + legs["right"].joints:
        assert after[j] == pytest.approx(before[j], abs=1e-6), j
    assert np.allclose(np.linalg.inv(t2) @ f2, np.linalg.inv(trunk) @ flying)
    # the sole against the trunk: turned by the motion, which is the roll and the pitch asked for
    assert np.allclose(np.linalg.inv(t2), np.linalg.inv(trunk) @ motion)
    R = motion[:3, :3]
    assert math.atan2(R[2, 1], R[2, 2]) == pytest.approx(roll, abs=2e-3)
    assert math.asin(-R[2, 0]) == pytest.approx(pitch, abs=2e-3)
    assert np.allclose(kinematics.ankle_turn(support, before, 0.0, 0.0), np.eye(4))


@pytest.fixture(scope="module")
def kinematics():
    return Kinematics(ROBOT, open(DEFAULT_URDF).read())


@pytest.mark.parametrize("seed, goal, phase", [
    # reach_benchmark --kick 40 --robots 5 --realism randomized: both fell in every stabilizer mode
    (1041, (0.26, 0.15, 0.0, 0.6), "trunk_to_support"),        # over the support foot's outer edge
    (1123, (0.20, 0.05, 60.0, 0.6), "windup"),                 # toward the flying foot, once it was up
])
def test_a_randomized_robot_standing_on_its_sole_s_edge_now_stands_and_kicks(kinematics, seed, goal, phase):
    sim = KidSim(DEFAULT_URDF, robot=ROBOT, realism="randomized")
    x, y, deg, v = goal
    kick = KickGoal(x, y, math.radians(deg), v)
    out = {}
    for rate in (0.0, PARAMS.flatten_rate):
        c = KickController(ROBOT, kinematics, stabilizer_params=replace(PARAMS, flatten_rate=rate))
        out[rate] = run_kick(sim, c, kick, seed=seed)
    before, after = out[0.0], out[PARAMS.flatten_rate]
    assert before.fell and before.fall_phase == phase
    assert not after.fell and after.success and after.leg_contacts == 0


def test_a_dead_cell_stops_the_turn():
    """A cell that reads the very same value while its foot is loaded is dead: its foot's CoP says
    nothing of the sole (a dead back cell puts the CoP at the toe), so the foot is not turned; a
    repeated message (the same stamp) is not a repeated reading."""
    centre = ROBOT.plate("right").centre
    flat = SoleFlattening(PARAMS, ROBOT, WEIGHT)
    rng = np.random.default_rng(3)
    t = 0.0
    for k in range(200):
        t += 0.002
        cells = np.array(loads_at(centre[0], centre[1] + 0.9 * ROBOT.cleat_y, 0.6 * WEIGHT)) + rng.normal(0, 0.3, 4)
        cells[3] = 0.0                                   # dead
        turn = flat.update(t, "right", True, cells, np.array((centre[0], centre[1], 0.35)), stamp=t)
    assert flat.dead_cell and np.all(np.abs(turn) < 0.006)   # what 25 readings turned, then no more
    live = SoleFlattening(PARAMS, ROBOT, WEIGHT)
    t = 0.0
    for k in range(200):
        t += 0.002
        cells = np.array(loads_at(centre[0], centre[1] + 0.9 * ROBOT.cleat_y, 0.6 * WEIGHT)) + rng.normal(0, 0.3, 4)
        for _ in range(5):                               # each message seen at five control steps
            turn = live.update(t + _ * 1e-4, "right", True, cells, np.array((centre[0], centre[1], 0.35)), stamp=t)
    assert not live.dead_cell and turn[0] > 0.01


@pytest.mark.parametrize("seed, goal", [
    # reach_benchmark --kick 40 --robots 5 --realism randomized, session 8: up without the turn, and
    (1087, (0.26, -0.05, 0.0, 1.0)),      # the turn, integrating as the robot rolled over the support
                                          # foot's outer edge (the other foot unloaded), felled it
    (1167, (0.14, 0.0, -15.0, 1.4)),      # the turn about the sole's origin leaned the support shank
                                          # into the flying foot (60 ticks of contact)
])
def test_the_turn_fells_no_robot_and_brings_no_leg_to_the_other(kinematics, seed, goal):
    sim = KidSim(DEFAULT_URDF, robot=ROBOT, realism="randomized")
    x, y, deg, v = goal
    out = run_kick(sim, KickController(ROBOT, kinematics, stabilizer_params=PARAMS),
                   KickGoal(x, y, math.radians(deg), v), seed=seed)
    assert not out.fell and out.success and out.leg_contacts == 0, out
