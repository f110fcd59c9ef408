"""KickSession: the goal life cycle and the sensor handling that the ROS node and the in-process runs
share (the robot stands still here: the sensors are the standing pose's; the simulation tests kick)."""
import math
from dataclasses import replace

import pytest

from dynamic_kick.controller import KickController
from dynamic_kick.engine import KickGoal, KickParams
from dynamic_kick.kick_session import ABORTED, REJECTED, SUCCESS, UNREACHABLE, KickSession
from dynamic_kick.kinematics import Kinematics
from dynamic_kick.robot_config import DEFAULT_URDF, load_robot_yaml

ROBOT = load_robot_yaml()
DT = 0.002
UPRIGHT = (0.0, 0.0, 0.0, 1.0)
# a goal in front of the right foot, placed from the robot's stance and sole (not fixed metres)
GOAL = KickGoal(ROBOT.sole_length / 2 + 0.11, -ROBOT.foot_distance / 2, 0.0, 1.0)


@pytest.fixture(scope="module")
def kinematics():
    with open(DEFAULT_URDF) as f:
        return Kinematics(ROBOT, f.read())


def standing_joints():
    joints = {n: 0.0 for leg in ROBOT.legs.values() for n in leg.joints}
    joints.update(ROBOT.standing_joints)
    return joints


def fed(kinematics, t=0.0, orientation=UPRIGHT):
    s = KickSession(KickController(ROBOT, kinematics))
    feed(s, t, orientation)
    return s


def feed(s, t, orientation=UPRIGHT, pressure=True):
    joints = standing_joints()
    s.on_joints(list(joints), list(joints.values()), t)
    if pressure:
        s.on_pressure([9.0] * 4, [9.0] * 4, t)
    s.on_imu(orientation, (0.0, 0.0, 0.0), t)


def run_until_done(s, t, limit=10.0, orientation=UPRIGHT):
    events, phases = [], []
    while t < limit and not events:
        t += DT
        feed(s, t, orientation)
        out = s.step(t)
        events = out.events
        if out.command is not None:
            phases.append(out.command.phase)
    return t, events, phases


def test_a_goal_runs_to_success(kinematics):
    s = fed(kinematics)
    events = s.submit("a", GOAL, 0.0)
    assert [e.status for e in events] == ["accepted"] and "right foot" in events[0].reason
    t, events, phases = run_until_done(s, 0.0)
    assert [(e.goal_id, e.status, e.code) for e in events] == [("a", "succeeded", SUCCESS)]
    assert "kick" in phases and not s.active and s.goal_id is None


def test_a_new_goal_in_the_windup_replaces_the_old(kinematics):
    s = fed(kinematics)
    s.submit("a", GOAL, 0.0)
    t = 0.0
    while s.controller.plan.phase_at(t) != "raise_foot":
        t += DT
        feed(s, t)
        s.step(t)
    events = s.submit("b", replace(GOAL, kick_yaw=math.radians(15)), t)
    assert [(e.goal_id, e.status) for e in events] == [("b", "accepted"), ("a", "aborted")]
    assert events[1].code == ABORTED and "replaced" in events[1].reason
    _, done, _ = run_until_done(s, t)
    assert [(e.goal_id, e.status) for e in done] == [("b", "succeeded")]


def test_a_goal_canceled_while_it_is_planned_never_starts(kinematics):
    s = fed(kinematics)
    prepared = s.prepare("a", GOAL, s.snapshot(0.0))
    s.cancel("a")                         # arrives while the plan is being made
    events = s.commit(prepared)
    assert [(e.status, e.code) for e in events] == [("canceled", ABORTED)]
    assert not s.active


def test_cancel_brings_the_kick_to_an_end(kinematics):
    s = fed(kinematics)
    s.submit("a", GOAL, 0.0)
    t = 0.0
    for _ in range(400):
        t += DT
        feed(s, t)
        s.step(t)
    s.cancel("a")
    assert s.submit("b", GOAL, t)[0].code == REJECTED     # not while it is being canceled
    _, events, phases = run_until_done(s, t)
    assert [(e.goal_id, e.status) for e in events] == [("a", "canceled")]
    assert "kick" not in phases


def test_no_goal_before_every_leg_joint_was_seen(kinematics):
    s = KickSession(KickController(ROBOT, kinematics))
    left = ROBOT.legs["left"].joints
    s.on_joints(left, [0.0] * len(left), 0.0)              # one bus has reported, the other not yet
    events = s.submit("a", GOAL, 0.0)
    assert events[0].status == "rejected" and events[0].code == REJECTED
    assert ROBOT.legs["right"].joints[0] in events[0].reason and not s.active


def test_joint_states_from_several_sources_are_merged(kinematics):
    s = KickSession(KickController(ROBOT, kinematics))
    joints = standing_joints()
    names = list(joints)
    s.on_joints(names[:6], [joints[n] for n in names[:6]], 0.0)
    s.on_joints(names[6:], [joints[n] for n in names[6:]], 0.001)
    assert s.missing_leg_joints() == []
    assert s.sensors(0.001).joints == joints


def test_a_nan_joint_keeps_its_last_value(kinematics):
    s = fed(kinematics)
    knee = ROBOT.legs["left"].joints[3]
    before = s.joints[knee]
    warning = s.on_joints([knee], [float("nan")], 0.01)
    assert warning and knee in warning
    assert s.joints[knee] == before


def test_bad_pressure_is_dropped_and_the_imu_still_balances(kinematics):
    s = fed(kinematics)
    assert s.on_pressure([float("nan"), 1, 1, 1], [1, 1, 1, 1], 0.0) is not None
    assert s.pressure_stamp == 0.0                # the last good reading stays, and ages
    assert s.on_imu((0, 0, 0, float("nan")), (0, 0, 0), 0.0) is not None
    s.submit("a", GOAL, 0.0)
    t, modes, notices = 0.0, set(), []
    while t < 1.5:                               # pressure never comes again: into single support
        t += DT
        feed(s, t, pressure=False)
        out = s.step(t)
        notices += out.notices
        modes.add(out.command.stabilizer_mode)
    assert "closed_loop (pressure stale: IMU only)" in modes
    assert any("older than pressure_timeout" in n for n in notices)


def test_a_fall_ends_the_kick_aborted(kinematics):
    s = fed(kinematics)
    s.submit("a", GOAL, 0.0)
    lean = math.radians(60)
    _, events, _ = run_until_done(s, 0.0, orientation=(math.sin(lean / 2), 0.0, 0.0, math.cos(lean / 2)))
    assert [(e.status, e.code) for e in events] == [("aborted", ABORTED)]
    assert "fell" in events[0].reason and not s.active


def test_unreachable_goal_is_rejected_with_the_reason(kinematics):
    s = fed(kinematics)
    far = replace(GOAL, ball_x=GOAL.ball_x + 0.15)
    events = s.submit("a", far, 0.0)
    assert events[0].status == "rejected" and events[0].code == UNREACHABLE
    assert "left foot" in events[0].reason and "right foot" in events[0].reason
    assert not s.active


def test_engine_parameters_apply_from_the_next_kick(kinematics):
    s = fed(kinematics)
    s.submit("a", GOAL, 0.0)
    slower = replace(s.controller.engine.params, foot_speed=s.controller.engine.params.foot_speed / 2)
    s.set_engine_params(slower)
    assert s.controller.engine.params.foot_speed != slower.foot_speed   # the running kick keeps its plan
    run_until_done(s, 0.0)
    assert s.controller.engine.params.foot_speed == slower.foot_speed
    assert isinstance(s.controller.engine.params, KickParams)
