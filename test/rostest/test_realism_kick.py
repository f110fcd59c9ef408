#!/usr/bin/env python3
"""sim.launch realism:=randomized kicks: on four robots drawn from their reset seeds (none seen by any
tuning: the tuning's seeds start at 10000, the benchmark's at 0), a straight and a diagonal kick with
each foot, placed from the robot's sole and stance; each goal succeeds, the ball goes within 15 deg of
the direction asked, the robot stays up until 2 s after the kick, kick/fallen stays False, the legs
never touch."""
import math
import time
import unittest

import numpy as np
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Point, Pose2D, Vector3
from nav_msgs.msg import Odometry
from std_msgs.msg import Bool, UInt32

from dynamic_kick.goal_places import GoalPlaces
from dynamic_kick.msg import KickGoal, KickResult
from dynamic_kick.robot_config import load_robot_config
from graph_client import connect, tilt_of

SEEDS = (501, 502, 503, 504)
# (ahead, aside, direction deg, fraction of max_kick_speed): goal_places units
KICKS = ((1.25, -1.125, 0, 0.8), (1.25, 1.125, 0, 0.8), (1.25, -1.125, 15, 0.8), (1.25, 1.125, -15, 0.8))


class RealismKickTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.client, cls.reset_srv = connect("test_realism_kick")
        cls.ball = None
        cls.max_tilt = 0.0
        cls.leg_contacts = 0
        cls.fallen = []
        rospy.Subscriber("sim/ball", Odometry, lambda m: setattr(cls, "ball", m), queue_size=1000)
        rospy.Subscriber("sim/robot", Odometry, cls.on_robot, queue_size=1000)
        rospy.Subscriber("sim/leg_contacts", UInt32, lambda m: setattr(cls, "leg_contacts", m.data), queue_size=10)
        rospy.Subscriber("kick/fallen", Bool, lambda m: cls.fallen.append(m.data), queue_size=10)
        cls.places = GoalPlaces.of(load_robot_config(rospy.get_param("/robot_config")))

    @classmethod
    def on_robot(cls, msg):
        cls.max_tilt = max(cls.max_tilt, tilt_of(msg.pose.pose.orientation))

    def ball_xy(self):
        p = self.ball.pose.pose.position
        return np.array([p.x, p.y])

    def test_the_parameter_server_says_what_runs(self):
        self.assertEqual(rospy.get_param("/sim_node/realism"), "randomized")
        self.assertEqual(rospy.get_param("/sim_node/seed"), 7)

    def test_kicks_on_randomized_robots(self):
        errors = []
        for seed, (ahead, aside, deg, v) in zip(SEEDS, KICKS):
            bx, by, yaw, speed = self.places.goal(ahead, aside, deg, v)
            label = "seed %d, ball (%.3f, %.3f), %d deg" % (seed, bx, by, deg)
            self.reset_srv(robot=Pose2D(0, 0, 0), ball_position=Point(bx, by, 0), ball_velocity=Vector3(),
                           seed=seed)
            rospy.sleep(0.5)
            type(self).max_tilt = 0.0
            start = self.ball_xy()
            g = KickGoal()
            g.header.frame_id = "base_footprint"
            g.ball_position = Point(bx, by, 0.0)
            g.kick_direction.z, g.kick_direction.w = math.sin(yaw / 2), math.cos(yaw / 2)
            g.kick_speed = speed
            self.client.send_goal(g)
            deadline = time.monotonic() + 60.0
            done = False
            while not done and time.monotonic() < deadline and not rospy.is_shutdown():
                done = self.client.wait_for_result(rospy.Duration(0.05))
            if not done:
                errors.append("%s: no result within 60 s" % label)
                continue
            state, res = self.client.get_state(), self.client.get_result()
            end = rospy.get_time() + 2.0
            while rospy.get_time() < end:
                rospy.sleep(0.05)
            moved = self.ball_xy() - start
            err = math.degrees(math.atan2(moved[1], moved[0])) - deg
            if state != GoalStatus.SUCCEEDED or res.code != KickResult.SUCCESS:
                errors.append("%s: %s" % (label, res.reason))
            if math.degrees(self.max_tilt) >= 20.0:
                errors.append("%s: the robot fell (tilt %.0f deg)" % (label, math.degrees(self.max_tilt)))
            if np.hypot(*moved) < 0.3 or abs(err) >= 15.0:
                errors.append("%s: the ball rolled %.2f m, %.1f deg off" % (label, np.hypot(*moved), err))
        self.assertEqual(self.leg_contacts, 0, "the legs touched each other")
        self.assertFalse(any(self.fallen), "kick/fallen said the robot fell")
        self.assertTrue(self.fallen, "kick/fallen was never published")
        self.assertFalse(errors, "\n".join(errors))


if __name__ == "__main__":
    rostest.rosrun("dynamic_kick", "test_realism_kick", RealismKickTest)
