#!/usr/bin/env python3
"""Rolling balls kicked through ROS, as a behaviour would: the goal carries the ball's place, velocity and
stamp (here the simulation's ground truth, sim/ball), re-sent at 10 Hz as the estimate goes on; balls
rolling toward the robot, across in front of it and slowly away from it leave in the requested direction
(within 20 deg, measured from the contact), the robot stays up, the legs never touch.

The balls are placed in the robot's own units (dynamic_kick.rolling_set / goal_places, from
/robot_config), their speeds and the ball's deceleration from the robot's YAML."""
import math
import time
import unittest

import numpy as np
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Point, Pose2D, Vector3
from nav_msgs.msg import Odometry
from std_msgs.msg import UInt32

from dynamic_kick.goal_places import GoalPlaces
from dynamic_kick.msg import KickGoal
from dynamic_kick.robot_config import load_robot_config
from dynamic_kick.rolling_set import passing, RollingCase
from graph_client import connect, tilt_of

DIRECTION_TOLERANCE = 20.0   # deg, the ball's direction after the contact
UPRIGHT = 20.0               # deg of torso tilt
RESEND = 0.1                 # s (sim time) between re-sends of the goal


class RollingBallTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.client, cls.reset_srv = connect("test_rolling_ball")
        cls.balls = []            # (t, position xy, velocity xy) of every sim/ball message
        cls.max_tilt = 0.0
        cls.leg_contacts = 0
        rospy.Subscriber("sim/ball", Odometry, cls.on_ball, queue_size=100000)
        rospy.Subscriber("sim/robot", Odometry, cls.on_robot, queue_size=100000)
        rospy.Subscriber("sim/leg_contacts", UInt32, lambda m: setattr(cls, "leg_contacts", m.data), queue_size=10)
        robot = load_robot_config(rospy.get_param("/robot_config"))
        cls.places = GoalPlaces.of(robot)
        cls.deceleration = rospy.get_param("/dynamic_kick/ball_deceleration", 0.3)

    @classmethod
    def on_ball(cls, msg):
        p, v = msg.pose.pose.position, msg.twist.twist.linear
        cls.balls.append((msg.header.stamp.to_sec(), np.array([p.x, p.y]), np.array([v.x, v.y])))

    @classmethod
    def on_robot(cls, msg):
        cls.max_tilt = max(cls.max_tilt, tilt_of(msg.pose.pose.orientation))

    def goal(self, case, t, p, v):
        """The goal as a behaviour sends it: the ball where its estimate says at stamp t (the robot stands
        at the field's origin: base_footprint is the world frame until the foot lifts)."""
        g = KickGoal()
        g.header.frame_id = "base_footprint"
        g.header.stamp = rospy.Time.from_sec(t)
        g.ball_position = Point(p[0], p[1], 0.0)
        g.ball_velocity = Vector3(v[0], v[1], 0.0)
        g.kick_direction.z, g.kick_direction.w = math.sin(case.kick_yaw / 2), math.cos(case.kick_yaw / 2)
        g.kick_speed = case.kick_speed
        return g

    def kick(self, case, resend=False, timeout=120.0):
        """Reset with the ball rolling as the case says, send the goal (re-send it at 10 Hz with fresh
        ball states while the kick can still be re-aimed), wait for the result; returns the final
        state, result and the results of the replaced goals."""
        answer = self.reset_srv(robot=Pose2D(0, 0, 0), ball_position=Point(case.start[0], case.start[1], 0),
                                ball_velocity=Vector3(case.velocity[0], case.velocity[1], 0.0))
        self.assertTrue(answer.success, answer.message)
        self.t_reset = float(answer.message.split()[-1])     # "reset at sim time T"
        type(self).max_tilt = 0.0
        deadline = time.monotonic() + 30
        while len(self.since_reset()) < 5 and time.monotonic() < deadline:
            rospy.sleep(0.01)
        type(self).max_tilt = 0.0
        t, p, v = self.since_reset()[-1]
        self.t_goal = t
        phases = []
        self.client.send_goal(self.goal(case, t, p, v), feedback_cb=lambda f: phases.append(f.phase))
        replaced = []
        last_send = t
        deadline = time.monotonic() + timeout
        while not self.client.wait_for_result(rospy.Duration(0.02)):
            self.assertLess(time.monotonic(), deadline, "no result within %.0f s" % timeout)
            t, p, v = self.since_reset()[-1]
            if resend and t - last_send >= RESEND and (not phases or phases[-1] in ("wait", "trunk_to_support",
                                                                                   "raise_foot", "windup")):
                replaced.append(self.client.gh)    # its result comes through its handle
                self.client.send_goal(self.goal(case, t, p, v), feedback_cb=lambda f: phases.append(f.phase))
                last_send = t
        return self.client.get_state(), self.client.get_result(), replaced, phases

    def since_reset(self):
        """The ball's states stamped after the last reset (messages of before may still come in)."""
        return [b for b in list(self.balls) if b[0] > self.t_reset]

    def after_contact(self, seconds=1.5):
        """(contact position, position `seconds` later) of the ball: the contact is the first jump of its
        velocity (a rolling ball loses 0.3 m/s^2 x 2 ms a tick)."""
        end = time.monotonic() + 60
        contact = None
        while time.monotonic() < end:
            balls = [b for b in self.since_reset() if b[0] > self.t_goal]
            if contact is None and len(balls) > 1:
                for (t0, _p0, v0), (t1, p1, v1) in zip(balls, balls[1:]):
                    if np.linalg.norm(v1 - v0) > 0.02 + 1.0 * self.deceleration * (t1 - t0):
                        contact = (t1, p1)
                        break
            if contact is not None and balls and balls[-1][0] >= contact[0] + seconds:
                later = next(p for t, p, _v in balls if t >= contact[0] + seconds)
                return contact[1], later
            rospy.sleep(0.05)
        self.fail("the foot never touched the ball" if contact is None else "the sim did not run on")

    def check_kick(self, case, resend=False, waits=True):
        """waits: the kick must wait for the ball (a goal sent once, placed so that the foot is early).
        Re-sent goals re-aim from the trunk shift's end, and depending on which ball estimate a re-send
        carries the re-aimed kick is timed by its phases, with no wait: there the ball's path after the
        contact is what shows the kick met it."""
        state, result, replaced, phases = self.kick(case, resend)
        self.assertEqual(state, GoalStatus.SUCCEEDED, result.reason)
        if waits:
            self.assertIn("wait", phases, "the robot did not wait for the ball")
        for gh in replaced:
            # ABORTED when its kick had started; REJECTED when the newer goal came before it was planned
            self.assertIn(gh.get_goal_status(), (GoalStatus.ABORTED, GoalStatus.REJECTED))
            self.assertIn("replaced", gh.get_result().reason)
        start, later = self.after_contact()
        moved = later - start
        self.assertGreater(np.hypot(*moved), 0.2, "the ball rolled only %.2f m after the contact" % np.hypot(*moved))
        err = math.degrees(math.atan2(moved[1], moved[0]) - case.kick_yaw)
        err = (err + 180.0) % 360.0 - 180.0
        rospy.loginfo("rolling ball %s: direction error %.1f deg, %.2f m in %.1f s after the contact, %d re-sends, "
                      "tilt %.1f deg", case.kind, err, np.hypot(*moved), 1.5, len(replaced), math.degrees(self.max_tilt))
        self.assertLess(abs(err), DIRECTION_TOLERANCE, "the ball went %.1f deg off" % err)
        self.assertLess(math.degrees(self.max_tilt), UPRIGHT, "the robot fell")
        self.assertEqual(self.leg_contacts, 0, "the legs touched each other")

    def test_ball_rolling_toward_the_robot(self):
        p = (self.places.x(1.25), self.places.y(-1.0))
        self.check_kick(passing("toward", p, 180.0, 0.6, self.deceleration, 0.0, self.places.speed(2 / 3)))

    def test_ball_rolling_across_re_sent_at_10_hz(self):
        p = (self.places.x(1.25), self.places.y(1.0))
        self.check_kick(passing("across", p, -90.0, 0.5, self.deceleration, 20.0, self.places.speed(2 / 3)),
                        resend=True, waits=False)

    def test_ball_rolling_slowly_away(self):
        start = (self.places.x(1.05), self.places.y(-1.0))
        self.check_kick(RollingCase("away", start, (0.2, 0.0), 0.0, self.places.speed(2 / 3)))


if __name__ == "__main__":
    rostest.rosrun("dynamic_kick", "test_rolling_ball", RollingBallTest)
