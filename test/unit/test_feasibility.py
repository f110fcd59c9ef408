"""Feasibility of one candidate trajectory: each check says what stopped it."""
import math

import numpy as np

from dynamic_kick.engine import KickEngine
from dynamic_kick.feasibility import Feasibility
from dynamic_kick.geometry import pose_matrix
from dynamic_kick.kick_params import KickParams
from dynamic_kick.kick_plan import KickGoal
from dynamic_kick.robot_config import load_robot_yaml

ROBOT = load_robot_yaml()
HALF = ROBOT.foot_distance / 2
LEFT = pose_matrix([0, HALF, -0.42, 0, 0, 0])
RIGHT = pose_matrix([0, -HALF, -0.42, 0, 0, 0])


class Servos:
    """A stand-in robot model: every sample reachable at fixed joint angles."""
    joint_names = ["j%d" % i for i in range(12)]
    speed_limits = np.full(12, 5.0)
    lower_limits = np.full(12, -1.0)
    upper_limits = np.full(12, 1.0)

    def __init__(self, angle=0.0):
        self.angle = angle

    def trajectory_angles(self, samples):
        return np.full((len(samples), 12), self.angle)

    def check(self, samples):
        return True, ""

    def flying_in_support(self, support, angles):
        return np.eye(4)


def plan():
    return KickEngine(ROBOT).plan(KickGoal(0.2, -0.09, 0.0, 1.0), LEFT, RIGHT)


def test_joint_near_its_limit_is_named():
    p = plan()
    f = Feasibility(ROBOT, KickParams.from_dict(ROBOT.kick_defaults), servos=Servos(angle=0.98))
    v = f.check(p, p.samples())
    assert not v.ok and v.kind == "limits" and "j0" in v.reason


def test_lifted_foot_through_the_ball_is_caught():
    p = plan()
    samples = p.samples()
    # move the ball onto the foot's raised pose: the foot would push it before the kick
    raised = [s for s in samples if s.phase == "raise_foot"][-1]
    p.ball = raised.flying_foot[:2, 3].copy()
    v = Feasibility(ROBOT, KickParams.from_dict(ROBOT.kick_defaults)).check(p, samples)
    assert not v.ok and v.kind == "ball" and "ball" in v.reason


def test_a_good_plan_passes():
    p = plan()
    v = Feasibility(ROBOT, KickParams.from_dict(ROBOT.kick_defaults), servos=Servos()).check(p, p.samples())
    assert v.ok, v.reason
