"""A new goal for a running kick that a later pass planned (the CoM held toward the ball, com_shift.py;
the trunk lowered or turned): the kick is replanned with the same trunk (KickPlan.search_pass,
feet_search.replan_foot), so a goal changed a little while the foot is lifted stays kickable, and the
replanned kick holds the CoM where the running kick holds it while the robot stands on one foot."""
import math
from dataclasses import replace

import numpy as np
import pytest

from dynamic_kick.com_shift import shifted_target
from dynamic_kick.controller import KickController, Sensors
from dynamic_kick.engine import GoalUnreachable, KickGoal
from dynamic_kick.geometry import pose_matrix, wrap_angle
from dynamic_kick.goal_places import GoalPlaces
from dynamic_kick.kinematics import Kinematics
from dynamic_kick.robot_config import DEFAULT_URDF, DEFAULT_YAML, load_robot_yaml
from dynamic_kick.urdf_text import read_urdf

from robot_checks import assert_outcome_as_asked

# the goal changed a little, as a ball estimate or the behaviour's aim changes between two messages:
# the ball (x, y) moved (m) and the direction turned (deg)
CHANGES = ((0.015, 0.0, 0.0), (0.0, 0.015, 0.0), (0.0, -0.015, 0.0), (-0.01, 0.01, -4.0), (0.0, 0.0, 4.0))


@pytest.fixture(scope="module")
def kid():
    robot = load_robot_yaml(DEFAULT_YAML)
    return robot, Kinematics(robot, read_urdf(DEFAULT_URDF))


def far_ball(robot, params):
    """A ball far ahead of the left foot, beside it (1.6 reaches ahead, 1.25 half stances aside), kicked
    15 deg outward at 2/3 of max_kick_speed: beyond the flying leg with the CoM over the stabilizing
    point (test_com_shift), kicked with it held toward the ball."""
    return KickGoal(*GoalPlaces.of(robot, params).goal(1.625, 1.25, 15.0, 2 / 3))


def changed(goal, change):
    dx, dy, deg = change
    return replace(goal, ball_x=goal.ball_x + dx, ball_y=goal.ball_y + dy, kick_yaw=goal.kick_yaw + math.radians(deg))


def late_pass_plan(robot, kinematics):
    """The controller and its plan of the far ball, which only the CoM held toward the ball reaches."""
    controller = KickController(robot, kinematics)
    params = controller.engine.params
    goal = far_ball(robot, params)
    sensors = Sensors(t=0.0, joints=dict(robot.standing_joints))
    held = KickController(robot, kinematics, replace(params, max_com_shift=0.0, max_swing_turn=0.0))
    with pytest.raises(GoalUnreachable):
        held.plan_kick(goal, sensors)
    return controller, goal, controller.plan_kick(goal, sensors)


def com_toward_ball(kinematics, plan, stab, full):
    """How far toward the ball the plan holds the CoM at the kick's start (the kick-ready pose, for which
    the trunk is balanced and then held), as a fraction of max_com_shift's share of the way to the edge."""
    t0 = plan.phase_times("kick")[0]
    com = kinematics.com_for_poses(plan.support, pose_matrix(plan.trunk.sample(t0)),
                                   pose_matrix(plan.foot.sample(t0)))
    toward = (full - stab) / np.linalg.norm(full - stab)
    return (com[:2] - stab) @ toward / np.linalg.norm(full - stab)


def test_a_late_pass_kick_given_a_slightly_changed_goal_is_replanned_with_the_com_held(kid):
    """The far ball's goal changed a little (the ball 1-1.5 cm away, the direction 4 deg) in the weight
    shift, while the foot rises and in the windup: replanned, the same foot kicking, the ball where the
    new goal has it, and in single support the CoM still held toward the ball (at least a third of
    max_com_shift's share of the way to the sole's edge, as the running kick held it) and over the
    support sole."""
    robot, kinematics = kid
    controller, goal, plan = late_pass_plan(robot, kinematics)
    engine, params = controller.engine, controller.engine.params
    plate = robot.plate(plan.support)
    stab = engine.stabilizing_target(plan.support)
    assert com_toward_ball(kinematics, plan, stab, shifted_target(plate, stab, plan.ball, params.max_com_shift)) >= 1 / 3
    for phase in ("trunk_to_support", "raise_foot", "windup"):
        t0, t1 = plan.phase_times(phase)
        t = t0 + 0.6 * (t1 - t0)
        for change in CHANGES:
            new_goal = changed(goal, change)
            new = engine.replan(new_goal, plan, t)
            assert new.kicking_foot == plan.kicking_foot and new.start_time == pytest.approx(t)
            ball = (plan.footprint @ np.array([new_goal.ball_x, new_goal.ball_y, 0.0, 1.0]))[:2]
            assert np.allclose(new.ball, ball, atol=1e-9)
            full = shifted_target(plate, stab, new.ball, params.max_com_shift)
            assert com_toward_ball(kinematics, new, stab, full) >= 1 / 3, (phase, change)
            for s in new.samples(0.01):
                if s.phase in ("raise_foot", "windup", "kick", "move_back"):
                    c = kinematics.com_for_poses(new.support, s.trunk, s.flying_foot)
                    assert np.all(np.abs(c[:2] - plate.centre) <= [plate.half_length, plate.half_width]), (
                        phase, change, s.phase, c)


@pytest.mark.parametrize("change", [(0.0, -0.015, 4.0), (0.0, 0.015, -4.0)])
def test_a_late_pass_kick_whose_goal_changes_as_the_foot_rises_kicks_the_new_goal(kid, change):
    """In the simulation (servo lag and leg self-collision on, closed loop): the far ball lies 1.5 cm
    aside of where the first goal said; the corrected goal, 4 deg turned too, comes while the foot rises. It is
    accepted (the first goal replaced), the robot stays up, the legs apart, the ball goes within 15 deg
    and 20 % of the new goal's direction and speed, and the new goal succeeds."""
    pytest.importorskip("pybullet")
    from dynamic_kick.sim import KidSim
    from dynamic_kick.sim_kick import DynamicKick, run_kick
    robot, kinematics = kid
    controller, goal, _plan = late_pass_plan(robot, kinematics)
    new_goal = changed(goal, change)

    class ChangingGoal(DynamicKick):
        """The dynamic kick whose goal is sent again, corrected, at the first step the foot rises."""
        events = None

        def joint_goals(self, sensors):
            plan = self.session.controller.plan
            if self.events is None and plan is not None and plan.phase_at(sensors.t) == "raise_foot":
                self.events = self.session.submit("corrected", new_goal, sensors.t)
            return super().joint_goals(sensors)

    kick = ChangingGoal(controller)
    sim = KidSim(DEFAULT_URDF, robot=robot)
    try:
        o = run_kick(sim, kick, goal, ball_offset=change[:2], seed=3)
    finally:
        sim.close()
    assert kick.events is not None, "the foot never rose"
    assert [(e.goal_id, e.status) for e in kick.events] == [("corrected", "accepted"), ("kick-1", "aborted")], [
        (e.goal_id, e.status, e.reason) for e in kick.events]
    assert o.result == "succeeded", (o.result, o.result_reason)
    o.direction_error = abs(math.degrees(wrap_angle(o.ball_direction - new_goal.kick_yaw)))
    assert_outcome_as_asked(o, new_goal)
