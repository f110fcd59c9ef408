"""The ball as a sphere: the gap to the foot's plate, and a foot that rises next to it."""
import numpy as np
import pytest

from dynamic_kick.ball import foot_ball_gap, raised_pose
from dynamic_kick.geometry import pose_matrices, pose_matrix
from dynamic_kick.kick_params import KickParams
from dynamic_kick.robot_config import load_robot_yaml

ROBOT = load_robot_yaml()
P = KickParams.from_dict(ROBOT.kick_defaults)
R = P.ball_radius


def test_gap_to_the_plate_is_the_sphere_distance():
    foot = pose_matrix([0.0, 0.0, 0.0, 0, 0, 0])
    # the ball beside the plate, its centre at the plate's height range: horizontal distance less R
    ball = (ROBOT.sole_length / 2 + R + 0.03, 0.0)
    z_top = ROBOT.sole_height
    expected = np.hypot(0.03 + R, R - z_top) - R     # to the toe's top edge
    assert foot_ball_gap(foot[None], ball, ROBOT, P, "left")[0] == pytest.approx(expected, abs=1e-9)
    # above the ball's top: the vertical gap
    over = pose_matrix([0.0, 0.0, 2 * R + 0.02, 0, 0, 0])
    assert foot_ball_gap(over[None], (0.0, 0.0), ROBOT, P, "left")[0] == pytest.approx(0.02, abs=1e-9)


def test_a_foot_next_to_the_ball_rises_without_touching_it():
    here = np.array([0.0, 0.0, 0.0, 0, 0, 0])
    ball = (ROBOT.sole_length / 2 + 0.045, 0.0)     # just off the toe: legal, almost touching
    gap0 = foot_ball_gap(pose_matrix(here)[None], ball, ROBOT, P, "left")[0]
    raised = raised_pose(here, P.foot_rise, ball, ROBOT, P, "left")
    assert raised[2] == pytest.approx(P.foot_rise) and raised[0] < 0.0     # lifted and moved back
    way = pose_matrices(here[None] + np.linspace(0, 1, 50)[:, None] * (raised - here)[None])
    gaps = foot_ball_gap(way, ball, ROBOT, P, "left")
    assert gaps.min() >= min(P.ball_clearance, gap0 - 0.002) - 1e-6
    # straight up it would have come nearer
    up = here.copy()
    up[2] = P.foot_rise
    straight = pose_matrices(here[None] + np.linspace(0, 1, 50)[:, None] * (up - here)[None])
    assert foot_ball_gap(straight, ball, ROBOT, P, "left").min() < gap0 - 0.002
