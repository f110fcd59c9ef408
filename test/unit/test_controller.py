"""The control step as the kick node and the simulation runs drive it, with a stand-in kinematics."""
import math
from dataclasses import replace

import numpy as np
import pytest

from dynamic_kick.controller import KickController, Sensors
from dynamic_kick.engine import KickGoal
from dynamic_kick.goal_places import GoalPlaces
from dynamic_kick.robot_config import load_robot_yaml
from dynamic_kick.stabilizer import StabilizerParams
from robot_checks import StandingKinematics

ROBOT = load_robot_yaml()
# in front of the right foot (goal_places: on the kid humanoid (0.20, -0.09) m), at 2/3 of max_kick_speed
GOAL = KickGoal(*GoalPlaces.of(ROBOT).goal(1.25, -1.125, 0.0, 2 / 3))


def tilted(angle):
    """IMU orientation (x, y, z, w) leaning by `angle` about x."""
    return (math.sin(angle / 2), 0.0, 0.0, math.cos(angle / 2))


def started(t0=0.0, **stabilizer):
    c = KickController(ROBOT, StandingKinematics(ROBOT), stabilizer_params=replace(
        StabilizerParams.from_dict(ROBOT.kick_defaults), **stabilizer))
    c.start(GOAL, Sensors(t=t0, joints={}))
    return c


def test_upright_robot_keeps_kicking():
    c = started()
    cmd = c.step(Sensors(t=0.5, joints={}, imu_orientation=tilted(math.radians(5))))
    assert not cmd.fell and not cmd.done and c.active


def test_a_fallen_robot_gives_the_kick_up():
    c = started()
    c.step(Sensors(t=0.5, joints={}, imu_orientation=tilted(0.0)))
    cmd = c.step(Sensors(t=0.6, joints={}, imu_orientation=tilted(math.radians(50))))
    assert cmd.fell and cmd.done
    assert not c.active and c.step(Sensors(t=0.7, joints={})) is None


def test_kick_starts_at_the_first_step_however_late():
    # planned at t=0, first run at t=2: it starts from its beginning (the trunk shift), not mid-windup
    c = started(0.0)
    cmd = c.step(Sensors(t=2.0, joints={}))
    assert cmd.phase == "trunk_to_support"
    assert c.plan.start_time == pytest.approx(2.0)


def test_a_kick_from_standing_says_its_first_command_is_due_until_it_is_given():
    # a transport steps at once when the plan is committed (not at its next tick); a re-aimed kick
    # takes over at its own start time, so nothing is due for it
    c = KickController(ROBOT, StandingKinematics(ROBOT))
    assert not c.first_command_due
    c.begin(c.plan_kick(GOAL, Sensors(t=0.0, joints={})))
    assert c.first_command_due
    c.step(Sensors(t=0.3, joints={}))
    assert not c.first_command_due
    c.retarget(replace(GOAL, kick_yaw=math.radians(10)), 0.35)
    assert not c.first_command_due
    c.cancel(0.4)
    assert not c.first_command_due


def test_a_nan_reading_never_reaches_the_command():
    # a CoM (or any reading) that is not a number: the command is the plan's, never NaN
    class NanKinematics(StandingKinematics):
        broken = False

        def com_in_support(self, support, joints, sole=None):
            com = super().com_in_support(support, joints, sole)
            return com * float("nan") if self.broken else com
    kinematics = NanKinematics(ROBOT)
    c = KickController(ROBOT, kinematics)
    c.start(GOAL, Sensors(t=0.0, joints={}))
    kinematics.broken = True             # after planning: the running kick's readings go bad
    for k in range(1, 400):
        cmd = c.step(Sensors(t=k * 0.002, joints={}, imu_orientation=tilted(0.0)))
        assert np.all(np.isfinite(cmd.trunk)) and np.all(np.isfinite(cmd.flying_foot))
    assert np.allclose(cmd.trunk, cmd.planned_trunk)


def test_the_stabilizer_balances_on_after_the_last_phase_then_hands_back():
    """After trunk_back: 'settle' until the robot is quiet (here a lean that stays: never quiet, so
    settle_max), the stabilizer's corrections in full, then faded out: the kick ends on the plan's pose.
    (The stand-in's CoM stays between the feet and the lean's rate never ends: the balance watch would
    give the kick up, so it is off here; test_capture.py has it.)"""
    c = started(capture_abort=False)
    p = c.stabilizer.params
    lean = tilted(math.radians(4))
    t, cmds, end = 0.0, [], None
    while c.active and (end is None or t < end + 5.0):
        t += 0.002
        cmds.append(c.step(Sensors(t=t, joints={}, imu_orientation=lean, imu_angular_velocity=(0.3, 0.0, 0.0))))
        end = end or c.plan.end_time       # the plan starts at its first step
    settle = [cmd for cmd in cmds if cmd.phase == "settle"]
    assert settle and settle[0].t == pytest.approx(end, abs=0.003)
    assert cmds[-1].done and cmds[-1].t == pytest.approx(end + p.settle_max + p.settle_fade, abs=0.01)
    # corrections in full through settle_max (the lean pushes the trunk), none at the end
    early = [cmd for cmd in settle if cmd.t < end + p.settle_max - 0.01]
    assert all(abs(cmd.trunk[1, 3] - cmd.planned_trunk[1, 3]) > 1e-3 for cmd in early)
    assert np.allclose(cmds[-1].trunk, cmds[-1].planned_trunk)


def test_feet_that_read_nothing_after_the_last_phase_are_no_problem():
    # all cells at 0 N (dead, or the robot in the air) while the robot settles: the kick ends normally
    c = started()
    t = 0.0
    while c.active and t < 20.0:
        t += 0.002
        cmd = c.step(Sensors(t=t, joints={}, pressure={"left": [0.0] * 4, "right": [0.0] * 4}, pressure_stamp=t,
                             imu_orientation=tilted(0.0), imu_angular_velocity=(0.0, 0.0, 0.0)))
    assert cmd.done and not cmd.fell and cmd.phase == "settle"
