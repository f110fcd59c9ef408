"""The support foot turning on the ground (support_yaw.py): the controller turns the flying foot back by
the support sole's measured turn in single support, about the sole's pivot, bounded, filtered, not with
both feet down, not for the IMU's drift; and in the simulation a fast diagonal kick sends the ball in
its direction, where without it the ball goes off short."""
import math
from dataclasses import replace

import numpy as np
import pytest

from dynamic_kick.controller import KickController, Sensors
from dynamic_kick.engine import KickGoal
from dynamic_kick.geometry import matrix_rpy
from dynamic_kick.goal_places import GoalPlaces
from dynamic_kick.robot_args import load_robot
from dynamic_kick.robot_config import DEFAULT_URDF, DEFAULT_YAML
from dynamic_kick.stabilizer import StabilizerParams
from dynamic_kick.support_yaw import turned_about
import robot_checks
from robot_checks import StandingKinematics

ROBOT = load_robot(DEFAULT_URDF, DEFAULT_YAML)
CONFIG = ROBOT.config
PLACES = GoalPlaces.of(CONFIG)
# a fast diagonal kick in front of the right foot (kid humanoid: (0.20, -0.09) m, 15 deg, 1.4 m/s)
FAST_DIAGONAL = KickGoal(*PLACES.goal(1.25, -1.125, 15.0, 14 / 15))
DT = 0.002


def yawed(angle):
    """IMU orientation (x, y, z, w): the trunk turned by `angle` about the vertical."""
    return (0.0, 0.0, math.sin(angle / 2), math.cos(angle / 2))


def started(**stabilizer):
    # the stand-in's CoM stays where it stands: the balance watch would give the kick up
    stabilizer.setdefault("capture_abort", False)
    c = KickController(CONFIG, StandingKinematics(CONFIG), stabilizer_params=replace(
        StabilizerParams.from_dict(CONFIG.kick_defaults), **stabilizer))
    c.start(FAST_DIAGONAL, Sensors(t=0.0, joints={}))
    return c


def run(c, yaw_of_t, until, rate_of_t=None):
    """Steps from 0 to `until` (s from the plan's start) with the IMU's yaw (and yaw rate) as given;
    the commands."""
    out = []
    t0 = c.plan.start_time
    for t in np.arange(t0, t0 + until, DT):
        rate = 0.0 if rate_of_t is None else rate_of_t(t - t0)
        cmd = c.step(Sensors(t=float(t), joints={}, imu_orientation=yawed(yaw_of_t(t - t0)),
                             imu_angular_velocity=(0.0, 0.0, rate)))
        out.append(cmd)
    return out


def ramp(turn, t0, duration):
    """(yaw of t, its rate of t): a turn by `turn` from t0 over `duration` at a constant rate."""
    return (lambda t: turn * min(max((t - t0) / duration, 0.0), 1.0),
            lambda t: turn / duration if t0 < t < t0 + duration else 0.0)


def windup_start(c):
    return c.plan.phase_times("windup")[0] - c.plan.start_time


def yaw_of(pose):
    return matrix_rpy(pose[:3, :3])[2]


def test_the_flying_foot_turns_back_by_the_support_sole_s_turn():
    """The support sole turns 3 deg on the ground in windup: the flying foot's command turns back by
    3 deg about the sole's pivot (its position too), so it stays where the plan put it in the world."""
    c = started()
    turn = math.radians(-3.0)
    t_turn = windup_start(c) + 0.05
    yaw, rate = ramp(turn, t_turn, 0.05)
    cmds = run(c, yaw, t_turn + 0.3, rate)
    cmd = cmds[-1]
    assert cmd.phase in ("windup", "kick")
    planned = c.plan.sample(cmd.t + c.lead).flying_foot      # the goals lead the plan by servo_lag
    assert cmd.support_yaw == pytest.approx(turn, abs=1e-4)
    assert yaw_of(cmd.flying_foot) - yaw_of(planned) == pytest.approx(-cmd.support_yaw, abs=1e-9)
    expected = turned_about(planned, -cmd.support_yaw, c.support_yaw.pivot)
    np.testing.assert_allclose(cmd.flying_foot, expected, atol=1e-6)
    # the position turned about the pivot, not only the foot's yaw: it moved by about the turn x the
    # distance to the pivot
    moved = np.linalg.norm(cmd.flying_foot[:2, 3] - planned[:2, 3])
    lever = np.linalg.norm(planned[:2, 3] - c.support_yaw.pivot)
    assert moved == pytest.approx(abs(turn) * lever, rel=0.01)
    assert lever > 0.05


def test_switched_off_the_command_is_the_plan_s():
    c = started(support_yaw=False)
    t_turn = windup_start(c)
    cmds = run(c, lambda t: math.radians(-3.0) if t > t_turn else 0.0, t_turn + 0.3)
    cmd = cmds[-1]
    assert cmd.support_yaw == 0.0
    np.testing.assert_allclose(cmd.flying_foot, c.plan.sample(cmd.t + c.lead).flying_foot, atol=1e-12)


def test_the_robot_s_heading_and_a_turn_with_both_feet_down_are_no_turn_of_the_kick():
    """A robot standing turned 20 deg, and one turned 5 deg in a step while both feet stand: the
    reference is taken with both feet down, the flying foot is not turned; a larger turn than
    max_support_yaw in single support is taken back only up to that."""
    c = started()
    cmds = run(c, lambda t: math.radians(20.0), windup_start(c) + 0.2)
    assert max(abs(cmd.support_yaw) for cmd in cmds) < 1e-9
    c = started()
    t_step = 0.8 * (c.plan.phase_times("raise_foot")[0] - c.plan.start_time)
    cmds = run(c, lambda t: math.radians(5.0) if t > t_step else 0.0, windup_start(c) + 0.2)
    assert max(abs(cmd.support_yaw) for cmd in cmds) < math.radians(1.0)
    c = started()
    t_turn = windup_start(c)
    cmds = run(c, lambda t: math.radians(-30.0) if t > t_turn else 0.0, t_turn + 0.3)
    assert cmds[-1].support_yaw == pytest.approx(-c.stabilizer.params.max_support_yaw)


def test_the_imu_s_drift_is_not_taken_for_a_turn():
    """An IMU whose yaw drifts 0.02 rad/s (a gyro bias integrated) through the whole kick: the drift
    fitted while both feet stand is taken off; the sole turning 3 deg on top is still seen."""
    drift = 0.02
    c = started()
    t_end = c.plan.phase_times("kick")[1] - c.plan.start_time
    cmds = run(c, lambda t: drift * t, t_end, rate_of_t=lambda t: drift)
    assert max(abs(cmd.support_yaw) for cmd in cmds) < math.radians(0.3)
    c = started()
    t_turn = windup_start(c)
    turn = math.radians(-3.0)
    cmds = run(c, lambda t: drift * t + (turn if t > t_turn else 0.0), t_turn + 0.2, rate_of_t=lambda t: drift)
    assert cmds[-1].support_yaw == pytest.approx(turn, abs=math.radians(0.3))


def test_a_noisy_yaw_does_not_shake_the_leg():
    """IMU yaw noise 0.35 deg (3x the simulation's orientation noise) and gyro noise 0.015 rad/s: the
    correction moves less than 0.1 deg per step and stays within 0.3 deg."""
    rng = np.random.default_rng(5)
    c = started()
    cmds = run(c, lambda t: rng.normal(0.0, 0.006), c.plan.phase_times("kick")[1] - c.plan.start_time,
               rate_of_t=lambda t: rng.normal(0.0, 0.015))
    corr = np.array([cmd.support_yaw for cmd in cmds])
    assert np.max(np.abs(np.diff(corr))) < math.radians(0.1)
    assert np.max(np.abs(corr)) < math.radians(0.3)


def test_the_foot_goes_back_to_the_stance_beside_the_turned_support_foot():
    """The turn fades out over move_back: the foot lands at the plan's stance beside the support foot
    (no correction in lower_foot and after), without a step in the command."""
    c = started()
    t_turn = windup_start(c)
    cmds = run(c, lambda t: math.radians(-3.0) if t > t_turn else 0.0, c.plan.end_time - c.plan.start_time - DT)
    by_phase = {}
    for cmd in cmds:
        by_phase.setdefault(cmd.phase, []).append(cmd.support_yaw)
    assert by_phase["kick"][-1] == pytest.approx(math.radians(-3.0), abs=1e-4)
    assert all(v == 0.0 for v in by_phase["lower_foot"] + by_phase["trunk_back"])
    steps = np.abs(np.diff([cmd.support_yaw for cmd in cmds if cmd.phase in ("kick", "move_back", "lower_foot")]))
    assert steps.max() < math.radians(0.1)


sim = robot_checks.sim_fixture(ROBOT.urdf, CONFIG)


def kick_in_sim(sim, goal, **stabilizer):
    from dynamic_kick.kinematics import Kinematics
    from dynamic_kick.sim_kick import run_kick
    params = replace(StabilizerParams.from_dict(CONFIG.kick_defaults), **stabilizer)
    controller = KickController(CONFIG, Kinematics(CONFIG, ROBOT.urdf_xml), stabilizer_params=params)
    o = run_kick(sim, controller, goal, after=1.0, seed=1)
    assert o.status == "kicked", o.reason
    assert o.ball_hit and not o.fell and o.leg_contacts == 0
    return o


@pytest.mark.parametrize("aside,deg", [(-1.125, 15.0), (1.125, -15.0)])
def test_a_fast_diagonal_kick_goes_where_it_was_sent(sim, aside, deg):
    """At 14/15 of max_kick_speed the swing turns the support foot 3-5 deg on the ground; with the turn
    taken back the ball goes within 2 deg of its direction and 10 % of its speed."""
    goal = KickGoal(*PLACES.goal(1.25, aside, deg, 14 / 15))
    o = kick_in_sim(sim, goal)
    assert o.direction_error < 2.0, o.direction_error
    assert abs(o.ball_speed / goal.kick_speed - 1.0) < 0.1, (o.ball_speed, goal.kick_speed)


def test_without_the_compensation_the_fast_diagonal_kick_goes_off_short(sim):
    """The same kick with support_yaw off: the ball goes more than 3 deg short (the case the tests above
    hold is real)."""
    o = kick_in_sim(sim, FAST_DIAGONAL, support_yaw=False)
    assert math.degrees(o.ball_direction) < math.degrees(FAST_DIAGONAL.kick_yaw) - 3.0, o.direction_error
