"""rviz markers of a rolling ball's kick: the predicted path from where the ball is to where the foot
meets it, and the contact point; none of the path for a lying ball."""
import numpy as np
import pytest

pytest.importorskip("visualization_msgs.msg")
from visualization_msgs.msg import Marker  # noqa: E402

from dynamic_kick.engine import KickEngine, KickGoal  # noqa: E402
from dynamic_kick.geometry import pose_matrix  # noqa: E402
from dynamic_kick.robot_config import load_robot_yaml  # noqa: E402
from dynamic_kick.ros.markers import plan_markers  # noqa: E402

ROBOT = load_robot_yaml()
HALF = ROBOT.foot_distance / 2
LEFT = pose_matrix([0, HALF, -0.42, 0, 0, 0])
RIGHT = pose_matrix([0, -HALF, -0.42, 0, 0, 0])


def by_id(markers):
    return {m.id: m for m in markers.markers}


def test_rolling_ball_path_and_contact_point():
    e = KickEngine(ROBOT)
    # a ball in front of the right foot now, rolling in from ahead (placed from the sole and stance)
    goal = KickGoal(ROBOT.sole_length / 2 + 0.45, -HALF, 0.0, 1.0, ball_vx=-0.45, stamp=0.0)
    plan = e.plan(goal, LEFT, RIGHT)
    m = by_id(plan_markers(plan, "r_sole", None, ROBOT, e.params.contact_radius))
    path = np.array([[p.x, p.y] for p in m[8].points])
    assert m[8].action == Marker.ADD and len(path) > 10
    now = plan.footprint @ np.array([goal.ball_x, goal.ball_y, 0, 1])
    assert np.allclose(path[0], now[:2], atol=1e-6)              # from where the ball is
    assert np.allclose(path[-1], plan.ball, atol=1e-3)            # to where the foot meets it
    contact = np.array([m[7].pose.position.x, m[7].pose.position.y])
    assert np.allclose(contact, plan.ball - e.params.contact_radius * plan.direction)


def test_lying_ball_has_no_path():
    e = KickEngine(ROBOT)
    plan = e.plan(KickGoal(0.2, -HALF, 0.0, 1.0), LEFT, RIGHT)
    m = by_id(plan_markers(plan, "r_sole", None, ROBOT, e.params.contact_radius))
    assert m[8].action == Marker.DELETE and m[7].action == Marker.ADD
