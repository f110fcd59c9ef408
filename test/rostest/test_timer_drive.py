#!/usr/bin/env python3
"""The timer drive (what runs on a robot) against a real-time fake robot: kicks land where they were
sent, with the foot Eq. (1) picks, the control loop runs at engine_rate on the wall clock, a change of
engine_rate takes effect at once, and a goal re-aimed in the windup is planned beside the running loop."""
import math
import threading
import time
import unittest

import actionlib
import numpy as np
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from dynamic_reconfigure.client import Client as ReconfigureClient
from geometry_msgs.msg import Point, Pose2D, Vector3
from nav_msgs.msg import Odometry

from dynamic_kick.foot_selection import select_kicking_foot
from dynamic_kick.goal_places import GoalPlaces
from dynamic_kick.msg import KickAction, KickGoal, KickResult, LegPoses, SupportState
from dynamic_kick.robot_config import load_robot_config
from graph_client import connect, tilt_of

# the ball in front of the left foot, in the robot's own units (goal_places; the kid humanoid: (0.20,
# 0.09) m, 1.2 m/s)
PLACES = None
BALL = None
SPEED = None


class TimerDriveTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.client, cls.reset_srv = connect("test_timer_drive")
        global PLACES, BALL, SPEED
        PLACES = GoalPlaces.of(load_robot_config(rospy.get_param("/robot_config")))
        BALL, SPEED = (PLACES.x(1.25), PLACES.y(1.125)), PLACES.speed(0.8)
        cls.lock = threading.Lock()
        cls.ball = None
        cls.stamps, cls.max_tilt, cls.peak_speed = [], 0.0, 0.0
        rospy.Subscriber("sim/ball", Odometry, cls.on_ball, queue_size=1000)
        rospy.Subscriber("sim/robot", Odometry, cls.on_robot, queue_size=1000)
        rospy.Subscriber("kick/leg_poses", LegPoses, cls.on_poses, queue_size=5000, tcp_nodelay=True)
        cls.kicking = None
        rospy.Subscriber("support_state", SupportState, lambda m: setattr(cls, "kicking", m.kicking), queue_size=10)
        time.sleep(1.0)

    @classmethod
    def on_ball(cls, msg):
        with cls.lock:
            cls.ball = msg
            v = msg.twist.twist.linear
            cls.peak_speed = max(cls.peak_speed, math.hypot(v.x, v.y))

    @classmethod
    def on_robot(cls, msg):
        with cls.lock:
            cls.max_tilt = max(cls.max_tilt, tilt_of(msg.pose.pose.orientation))

    @classmethod
    def on_poses(cls, msg):
        if msg.header.frame_id:
            with cls.lock:
                cls.stamps.append(msg.header.stamp.to_sec())

    def reset(self, bx, by):
        # a kick left running by a test that failed ends first
        self.client.cancel_all_goals()
        deadline = time.monotonic() + 20
        while self.kicking is not False and time.monotonic() < deadline:
            time.sleep(0.05)
        self.assertIs(self.kicking, False, "a kick is still running")
        self.reset_srv(robot=Pose2D(0, 0, 0), ball_position=Point(bx, by, 0), ball_velocity=Vector3())
        time.sleep(1.0)      # the robot settles (in real time)
        with self.lock:
            type(self).stamps, type(self).max_tilt, type(self).peak_speed = [], 0.0, 0.0

    def ball_xy(self):
        with self.lock:
            p = self.ball.pose.pose.position
        return np.array([p.x, p.y])

    @staticmethod
    def goal(bx, by, deg, speed):
        g = KickGoal()
        g.header.frame_id = "base_footprint"
        g.ball_position = Point(bx, by, 0.0)
        g.kick_direction.z, g.kick_direction.w = math.sin(math.radians(deg) / 2), math.cos(math.radians(deg) / 2)
        g.kick_speed = speed
        return g

    def send(self, goal, client=None, timeout=60.0, feedback=None):
        client = client or self.client
        client.send_goal(goal, feedback_cb=feedback)
        self.assertTrue(client.wait_for_result(rospy.Duration(timeout)), "no result within %.0f s" % timeout)
        return client.get_state(), client.get_result()

    def kick_and_watch(self, bx, by, deg, speed=None):
        """One kick: its result, the foot its feedback named, the ball's travel after 2 s, the control
        periods (ms) of the kick/leg_poses stamps."""
        speed = SPEED if speed is None else speed
        self.reset(bx, by)
        start = self.ball_xy()
        feet = set()
        state, res = self.send(self.goal(bx, by, deg, speed), feedback=lambda f: feet.add(f.kicking_foot))
        time.sleep(2.0)
        with self.lock:
            periods = np.diff(self.stamps) * 1e3
        return state, res, feet, self.ball_xy() - start, periods

    def test_kicks_on_the_timer(self):
        corridor = rospy.get_param("/dynamic_kick/corridor_width")
        rate = rospy.get_param("/dynamic_kick/engine_rate")
        for by, deg in ((-BALL[1], 0.0), (BALL[1], -15.0)):
            state, res, feet, moved, periods = self.kick_and_watch(BALL[0], by, deg)
            label = "ball y %.2f, %g deg: " % (by, deg)
            self.assertEqual(state, GoalStatus.SUCCEEDED, label + res.reason)
            self.assertEqual(res.code, KickResult.SUCCESS)
            self.assertEqual(feet, {select_kicking_foot(BALL[0], by, math.radians(deg), corridor)}, label)
            self.assertGreater(np.hypot(*moved), 0.3, label + "the ball rolled only %.2f m" % np.hypot(*moved))
            err = math.degrees(math.atan2(moved[1], moved[0])) - deg
            self.assertLess(abs(err), 15.0, label + "the ball went %.1f deg off" % err)
            self.assertLess(abs(self.peak_speed / SPEED - 1.0), 0.2, label + "ball speed %.2f m/s for %.2f asked"
                            % (self.peak_speed, SPEED))
            self.assertLess(math.degrees(self.max_tilt), 20.0, label + "the robot fell")
            # one control step per timer period, on the wall clock
            self.assertGreater(len(periods), 500, label)
            self.assertAlmostEqual(float(np.median(periods)), 1e3 / rate, delta=0.05 * 1e3 / rate)

    def test_engine_rate_changes_at_once(self):
        reconfigure = ReconfigureClient("dynamic_kick", timeout=10)
        try:
            reconfigure.update_configuration({"engine_rate": 250})
            state, res, _feet, moved, periods = self.kick_and_watch(BALL[0], -BALL[1], 0.0)
        finally:
            reconfigure.update_configuration({"engine_rate": 500})
        self.assertEqual(state, GoalStatus.SUCCEEDED, res.reason)
        self.assertAlmostEqual(float(np.median(periods)), 4.0, delta=0.2)
        self.assertGreater(np.hypot(*moved), 0.3)

    def test_a_goal_re_aimed_in_the_windup(self):
        """The behaviour changes its mind while the foot is lifted: the new goal is planned beside the
        running loop (no control period far above the nominal one) and the ball goes the new way."""
        self.reset(BALL[0], -BALL[1])
        start = self.ball_xy()
        first = actionlib.SimpleActionClient("dynamic_kick", KickAction)
        self.assertTrue(first.wait_for_server(rospy.Duration(10)))
        phases = []
        first.send_goal(self.goal(BALL[0], -BALL[1], 0.0, SPEED), feedback_cb=lambda f: phases.append(f.phase))
        deadline = time.monotonic() + 30
        while "raise_foot" not in phases and time.monotonic() < deadline:
            time.sleep(0.005)
        self.assertIn("raise_foot", phases, "the first kick never lifted its foot")
        t_sent = time.time()
        state, res = self.send(self.goal(BALL[0], -BALL[1], 15.0, SPEED))
        self.assertEqual(state, GoalStatus.SUCCEEDED, res.reason)
        self.assertTrue(first.wait_for_result(rospy.Duration(5)))
        self.assertEqual(first.get_result().code, KickResult.ABORTED)
        self.assertIn("replaced", first.get_result().reason)
        time.sleep(2.0)
        moved = self.ball_xy() - start
        self.assertGreater(np.hypot(*moved), 0.3)
        err = math.degrees(math.atan2(moved[1], moved[0])) - 15.0
        self.assertLess(abs(err), 15.0, "the ball went %.1f deg off the new goal" % err)
        self.assertLess(math.degrees(self.max_tilt), 20.0, "the robot fell")
        with self.lock:
            stamps = np.array(self.stamps)
        around = np.diff(stamps[(stamps >= t_sent - 0.01) & (stamps <= t_sent + 0.5)]) * 1e3
        self.assertGreater(len(around), 100)
        # the loop went on while the new goal was planned: its median period stays the timer's
        self.assertAlmostEqual(float(np.median(around)), 2.0, delta=0.1)


if __name__ == "__main__":
    rostest.rosrun("dynamic_kick", "test_timer_drive", TimerDriveTest)
