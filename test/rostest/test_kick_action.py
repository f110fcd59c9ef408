#!/usr/bin/env python3
"""The kick as a behaviour node uses it: goals through actionlib, the simulated ball and robot watched
through sim/ball and sim/robot (ground truth).

Goals are placed in the robot's own units (dynamic_kick.goal_places, from /robot_config): AHEAD x `reach`
(half the sole + the ball radius), ASIDE x half the stance, speeds as fractions of max_kick_speed. On the
kid humanoid a ball at (AHEAD, +-ASIDE) is (0.20, +-0.09) m and KICK_SPEED 1.4 m/s; kick_teen.test runs
the same cases on the teen humanoid. The parameter /kick_test/leave_out (space-separated case labels,
"outward_45", "far_ahead_fast") leaves cases out that a robot cannot kick; its .test file says why.
"""
import contextlib
import math
import subprocess
import time
import unittest

import actionlib
import numpy as np
import rospy
import rostest
import tf2_geometry_msgs  # noqa: F401  (registers geometry_msgs types with tf2)
import tf2_ros
from actionlib_msgs.msg import GoalStatus
from dynamic_reconfigure.client import Client as ReconfigureClient
from geometry_msgs.msg import Point, PointStamped, Pose2D, TransformStamped, Vector3
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState
from std_msgs.msg import Header, UInt32

from dynamic_kick.foot_selection import select_kicking_foot
from dynamic_kick.geometry import yaw_of_quaternion
from dynamic_kick.goal_places import GoalPlaces
from dynamic_kick.msg import KickAction, KickGoal, KickResult
from dynamic_kick.robot_config import load_robot_config
from graph_client import connect, tilt_of

AHEAD = 1.25        # the ball a quarter of `reach` past the toes (goal_places units)
ASIDE = 1.125       # in front of a foot, a little outside its centre line
KICK_FRACTION = 14 / 15   # of max_kick_speed: 1.4 m/s on the kid humanoid
ROLL_FRACTION = 0.3       # the ball rolls at least this fraction of v^2 / (2 x SIM_BALL_DECELERATION) (self.roll),
                          # 0.3 x self.roll within 2 s of a kick's end
SIM_BALL_DECELERATION = 0.3   # m/s^2: the simulated field (dynamic_kick.sim); 1.0 m at 1.4 m/s
SPEED_TOLERANCE = 0.2   # the ball's peak speed within 20 % of the goal's kick_speed
FLOOD = 50              # goals at 100 Hz during a kick
ROTATED_FRAME = "kick_test_frame"   # a static frame turned -160.4 deg from base_footprint (setUpClass)


@contextlib.contextmanager
def collect(errors, label):
    """Run one case of a table; record its failure and go on with the next (rosunit's XML drops
    unittest's subTest details)."""
    try:
        yield
    except AssertionError as e:
        errors.append("%s: %s" % (label, e))


class KickActionTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.client, cls.reset_srv = connect("test_kick_action")
        cls.ball = cls.robot = None
        cls.peak_speed = 0.0
        cls.leg_contacts = 0
        rospy.Subscriber("sim/ball", Odometry, cls.on_ball, queue_size=100000)
        rospy.Subscriber("sim/robot", Odometry, cls.on_robot, queue_size=100000)
        rospy.Subscriber("sim/leg_contacts", UInt32, lambda m: setattr(cls, "leg_contacts", m.data),
                         queue_size=10)
        cls.max_tilt = 0.0
        cls.robot_config = load_robot_config(rospy.get_param("/robot_config"))
        cls.places = GoalPlaces.of(cls.robot_config)
        cls.bx, cls.by = cls.places.x(AHEAD), cls.places.y(ASIDE)   # in front of the left foot
        cls.kick_speed = cls.places.speed(KICK_FRACTION)
        cls.roll = ROLL_FRACTION * cls.kick_speed ** 2 / (2 * SIM_BALL_DECELERATION)
        cls.leave_out = set(rospy.get_param("/kick_test/leave_out", "").split())
        if cls.leave_out:
            rospy.logwarn("test_kick_action: left out for this robot: %s", " ".join(sorted(cls.leave_out)))
        cls.tf_buffer = tf2_ros.Buffer()
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)
        # a frame turned -160.4 deg from base_footprint, as a behaviour's odom or map may be
        frame = TransformStamped()
        frame.header.stamp, frame.header.frame_id, frame.child_frame_id = rospy.Time.now(), "base_footprint", ROTATED_FRAME
        frame.transform.translation = Vector3(0.1, -0.05, 0.0)
        frame.transform.rotation.z, frame.transform.rotation.w = math.sin(-1.4), math.cos(-1.4)
        cls.static_tf = tf2_ros.StaticTransformBroadcaster()
        cls.static_tf.sendTransform(frame)

    @classmethod
    def on_ball(cls, msg):
        cls.ball = msg
        v = msg.twist.twist.linear
        cls.peak_speed = max(cls.peak_speed, math.hypot(v.x, v.y))

    @classmethod
    def on_robot(cls, msg):
        cls.robot = msg
        cls.max_tilt = max(cls.max_tilt, tilt_of(msg.pose.pose.orientation))

    def reset(self, bx, by):
        self.reset_srv(robot=Pose2D(0, 0, 0), ball_position=Point(bx, by, 0), ball_velocity=Vector3())
        rospy.sleep(0.5)   # sim time: the robot settles
        type(self).max_tilt = 0.0
        type(self).peak_speed = 0.0

    @staticmethod
    def eq1_foot(bx, by, yaw_deg):
        """The foot the paper's Eq. (1) picks (with the node's corridor_width)."""
        return select_kicking_foot(bx, by, math.radians(yaw_deg), rospy.get_param("/dynamic_kick/corridor_width"))

    def goal(self, bx, by, yaw_deg, speed, frame="base_footprint"):
        g = KickGoal()
        g.header.frame_id = frame
        g.ball_position = Point(bx, by, 0.0)
        yaw = math.radians(yaw_deg)
        g.kick_direction.z, g.kick_direction.w = math.sin(yaw / 2), math.cos(yaw / 2)
        g.kick_speed = speed
        return g

    def send(self, goal, timeout=60.0):
        """Send a goal and wait for its result; `timeout` is in wall seconds, since sim time races
        while no kick runs and would make the wait depend on the machine's load."""
        feedback = []
        self.client.send_goal(goal, feedback_cb=lambda f: feedback.append((rospy.get_time(), f)))
        deadline = time.monotonic() + timeout
        done = False
        while not done and time.monotonic() < deadline and not rospy.is_shutdown():
            done = self.client.wait_for_result(rospy.Duration(0.05))
        self.assertTrue(done, "no result within %.0f s" % timeout)
        return self.client.get_state(), self.client.get_result(), feedback

    def ball_xy(self):
        p = self.ball.pose.pose.position
        return np.array([p.x, p.y])

    def test_kicks_go_where_they_were_sent(self):
        # straight, diagonal inward with each foot, 45 deg outward (Eq. 1 picks the other foot)
        bx, BY, speed = self.bx, self.by, self.kick_speed
        cases = [(-BY, 0), (BY, 0), (-BY, 15), (BY, -15)]
        if "outward_45" not in self.leave_out:
            cases += [(-BY, -45), (BY, 45)]
        errors = []
        for by, deg in cases:
            with collect(errors, "ball y %.3f, %d deg" % (by, deg)):
                self.reset(bx, by)
                start = self.ball_xy()
                state, res, feedback = self.send(self.goal(bx, by, deg, speed))
                self.assertEqual(state, GoalStatus.SUCCEEDED, res.reason)
                self.assertEqual(res.code, KickResult.SUCCESS)
                # feedback at 10 Hz or more while the kick ran
                span = feedback[-1][0] - feedback[0][0]
                self.assertGreaterEqual(len(feedback), 10 * span, "feedback too rare")
                # the foot Eq. (1) picks, all along (these balls are within reach of it)
                foot = self.eq1_foot(bx, by, deg)
                self.assertEqual({f.kicking_foot for _, f in feedback}, {foot})
                self.assertIn(foot, res.reason)
                # the robot stays up until 2 s after the kick ends, and the ball rolls self.roll metres
                end = rospy.get_time() + 2.0
                while rospy.get_time() < end + 6.0:
                    moved = self.ball_xy() - start
                    if rospy.get_time() > end and np.hypot(*moved) >= self.roll:
                        break
                    rospy.sleep(0.05)
                self.assertLess(math.degrees(self.max_tilt), 20.0, "the robot fell")
                moved = self.ball_xy() - start
                self.assertGreaterEqual(np.hypot(*moved), self.roll, "the ball rolled only %.2f m (%.2f asked)"
                                        % (np.hypot(*moved), self.roll))
                err = math.degrees(math.atan2(moved[1], moved[0])) - deg
                self.assertLess(abs(err), 15.0, "ball went %.1f deg off" % err)
                self.assertLess(abs(self.peak_speed / speed - 1.0), SPEED_TOLERANCE,
                                "ball speed %.2f m/s for %.2f asked" % (self.peak_speed, speed))
                self.assertEqual(self.leg_contacts, 0, "the legs touched each other")
        self.assertFalse(errors, "\n".join(errors))

    def goal_in_frame(self, frame, bx, by, deg, speed):
        """The goal (ball at (bx, by) in base_footprint, kick direction deg there) expressed in `frame`,
        as a behaviour holding the ball in that frame would send it; the direction's quaternion from
        the yaw in that frame, normalized to -180..180 deg."""
        tf = self.tf_buffer.lookup_transform(frame, "base_footprint", rospy.Time(0), rospy.Duration(5))
        ball = tf2_geometry_msgs.do_transform_point(
            PointStamped(header=Header(frame_id="base_footprint"), point=Point(bx, by, 0.0)), tf)
        r = tf.transform.rotation
        yaw = deg + math.degrees(yaw_of_quaternion(r.x, r.y, r.z, r.w))
        yaw = (yaw + 180.0) % 360.0 - 180.0
        g = self.goal(ball.point.x, ball.point.y, yaw, speed, frame=frame)
        g.ball_position.z = ball.point.z
        return g

    def test_goals_in_other_frames_kick_where_they_mean(self):
        """The same kind of goal given in the left sole's frame, base_link and a frame turned -160 deg (where the goal's
        yaw plus the frame's passes -180 deg), and as 345 deg in base_footprint: the ball goes the way
        meant in base_footprint, kicked by the foot Eq. (1) picks there."""
        bx, BY, speed, r = self.bx, self.by, self.kick_speed, self.robot_config
        cases = [("base_footprint", -BY, 345.0), (r.legs["left"].sole, BY, 0.0), (r.base_link, -BY, 10.0),
                 (ROTATED_FRAME, BY, 20.0)]
        errors = []
        for frame, by, deg in cases:
            with collect(errors, "%s, %g deg" % (frame, deg)):
                self.reset(bx, by)
                start = self.ball_xy()
                if frame == "base_footprint":
                    goal = self.goal(bx, by, deg, speed)
                else:
                    goal = self.goal_in_frame(frame, bx, by, deg, speed)
                    # in the turned frame the goal's own yaw and the frame's add up beyond -180 deg
                    if frame == ROTATED_FRAME:
                        q = goal.kick_direction
                        self.assertGreater(abs(math.degrees(yaw_of_quaternion(q.x, q.y, q.z, q.w))), 170.0)
                meant = (deg + 180.0) % 360.0 - 180.0
                state, res, feedback = self.send(goal)
                self.assertEqual(state, GoalStatus.SUCCEEDED, res.reason)
                self.assertEqual({f.kicking_foot for _, f in feedback}, {self.eq1_foot(bx, by, meant)})
                end = rospy.get_time() + 2.0
                while rospy.get_time() < end:
                    rospy.sleep(0.05)
                moved = self.ball_xy() - start
                self.assertGreater(np.hypot(*moved), 0.3 * self.roll, "the ball rolled only %.2f m" % np.hypot(*moved))
                err = math.degrees(math.atan2(moved[1], moved[0])) - meant
                self.assertLess(abs(err), 15.0, "the ball went %.1f deg off" % err)
                self.assertLess(math.degrees(self.max_tilt), 20.0, "the robot fell")
        self.assertFalse(errors, "\n".join(errors))

    def test_far_ahead_and_far_aside_balls_over_ros(self):
        """Balls far ahead and far to the side, where the kick fell over ROS (issue 10) although it kicked
        them in-process: the robot stays up, the ball goes the way and at the speed asked, the legs
        never touch. Placed from the robot's sole and stance, not in fixed metres."""
        r = self.robot_config
        L, W, D = r.sole_length, r.sole_width, r.foot_distance
        ahead = L / 2 + 0.9 * L          # 0.16 m past the toes of the kid robot
        aside = D / 2 + 0.5 * W          # the ball's centre half a foot outside the foot's centre line
        v = self.places.speed     # fractions of max_kick_speed: 1.3, 1.1, 1.0 m/s on the kid humanoid
        fast = "far_ahead_fast" not in self.leave_out
        cases = ([(ahead, -(D / 2 - 0.3 * W), -7, v(13 / 15))] if fast else []) + [
            (ahead, 0.0, 3, v(11 / 15)), (L / 2 + 0.5 * L, aside, 0, v(10 / 15)), (L / 2 + 0.5 * L, -aside, 0, v(10 / 15))]
        errors = []
        for bx, by, deg, speed in cases:
            with collect(errors, "ball (%.3f, %.3f), %d deg, %.2f m/s" % (bx, by, deg, speed)):
                self.reset(bx, by)
                start = self.ball_xy()
                state, res, _ = self.send(self.goal(bx, by, deg, speed))
                self.assertEqual(state, GoalStatus.SUCCEEDED, res.reason)
                end = rospy.get_time() + 2.0
                while rospy.get_time() < end:
                    rospy.sleep(0.05)
                self.assertLess(math.degrees(self.max_tilt), 20.0, "the robot tilted %.0f deg"
                                % math.degrees(self.max_tilt))
                moved = self.ball_xy() - start
                self.assertGreater(np.hypot(*moved), 0.3 * self.roll, "the ball rolled only %.2f m" % np.hypot(*moved))
                err = math.degrees(math.atan2(moved[1], moved[0])) - deg
                self.assertLess(abs(err), 15.0, "the ball went %.1f deg off" % err)
                self.assertLess(abs(self.peak_speed / speed - 1.0), 0.2, "ball speed %.2f m/s for %.2f asked"
                                % (self.peak_speed, speed))
                self.assertEqual(self.leg_contacts, 0, "the legs touched each other")
        self.assertFalse(errors, "\n".join(errors))

    def test_new_goal_during_the_windup_replans(self):
        # the behaviour changes its mind while the foot is lifted: the same ball, now 15 deg left
        bx, by, speed = self.bx, -self.by, self.kick_speed
        self.reset(bx, by)
        start = self.ball_xy()
        first = actionlib.SimpleActionClient("dynamic_kick", KickAction)
        self.assertTrue(first.wait_for_server(rospy.Duration(10)))
        phases = []
        first.send_goal(self.goal(bx, by, 0, speed), feedback_cb=lambda f: phases.append(f.phase))
        deadline = time.monotonic() + 60
        while "raise_foot" not in phases and time.monotonic() < deadline:
            rospy.sleep(0.01)
        self.assertIn("raise_foot", phases, "the first kick never lifted its foot")
        state, res, _ = self.send(self.goal(bx, by, 15, speed))
        self.assertEqual(state, GoalStatus.SUCCEEDED, res.reason)
        first.wait_for_result(rospy.Duration(5))
        self.assertEqual(first.get_result().code, KickResult.ABORTED)
        self.assertIn("replaced", first.get_result().reason)
        end = rospy.get_time() + 3.0
        while rospy.get_time() < end:
            rospy.sleep(0.05)
        moved = self.ball_xy() - start
        self.assertGreater(np.hypot(*moved), 0.3 * self.roll)
        err = math.degrees(math.atan2(moved[1], moved[0])) - 15
        self.assertLess(abs(err), 15.0, "the ball went %.1f deg off the new goal" % err)
        self.assertLess(math.degrees(self.max_tilt), 20.0, "the robot fell")

    def test_goals_during_a_kick_never_freeze_the_node(self):
        """A behaviour re-sending its decision at 100 Hz during a kick (this froze the node for good: a
        lock-order inversion between the node and actionlib): every one of FLOOD goals gets an answer,
        the simulation's clock goes on, and a real goal sent after them kicks the ball where it says."""
        bx, by, speed = self.bx, -self.by, self.kick_speed
        self.reset(bx, by)
        client = actionlib.ActionClient("dynamic_kick", KickAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(10)))
        handles = []
        for _ in range(FLOOD):
            handles.append(client.send_goal(self.goal(bx, by, 0, speed)))
            time.sleep(0.01)
        deadline = time.monotonic() + 90
        while not all(h.get_comm_state() == actionlib.CommState.DONE for h in handles) and \
                time.monotonic() < deadline:
            time.sleep(0.05)
        self.assertTrue(all(h.get_comm_state() == actionlib.CommState.DONE for h in handles),
                        "%d of %d goals were left without a result"
                        % (sum(h.get_comm_state() != actionlib.CommState.DONE for h in handles), FLOOD))
        states = [h.get_goal_status() for h in handles]
        self.assertTrue(set(states) <= {GoalStatus.SUCCEEDED, GoalStatus.ABORTED, GoalStatus.REJECTED}, states)
        self.assertLess(math.degrees(self.max_tilt), 20.0, "the robot fell")
        before = rospy.wait_for_message("joint_states", JointState, 10).header.stamp
        rospy.sleep(0.2)
        after = rospy.wait_for_message("joint_states", JointState, 10).header.stamp
        self.assertGreater(after, before, "the simulation's clock stopped")
        # the real one, after the flood: it kicks
        self.reset(bx, by)
        start = self.ball_xy()
        state, res, _ = self.send(self.goal(bx, by, 5, speed))
        self.assertEqual(state, GoalStatus.SUCCEEDED, res.reason)
        end = rospy.get_time() + 2.0
        while rospy.get_time() < end:
            rospy.sleep(0.05)
        moved = self.ball_xy() - start
        self.assertGreater(np.hypot(*moved), 0.3 * self.roll, "the ball rolled only %.2f m" % np.hypot(*moved))
        err = math.degrees(math.atan2(moved[1], moved[0])) - 5
        self.assertLess(abs(err), 15.0, "the ball went %.1f deg off" % err)
        self.assertLess(math.degrees(self.max_tilt), 20.0, "the robot fell")

    def test_cancel_brings_the_foot_down(self):
        self.reset(self.bx, -self.by)
        before = rospy.wait_for_message("joint_states", JointState, 10)
        phases = []
        self.client.send_goal(self.goal(self.bx, -self.by, 0, self.kick_speed),
                              feedback_cb=lambda f: phases.append(f.phase))
        deadline = time.monotonic() + 60
        while "raise_foot" not in phases and time.monotonic() < deadline:
            rospy.sleep(0.01)
        self.assertIn("raise_foot", phases, "the kick never lifted its foot")
        self.client.cancel_goal()
        deadline = time.monotonic() + 60
        while not self.client.wait_for_result(rospy.Duration(0.05)) and time.monotonic() < deadline:
            pass
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED)
        self.assertEqual(self.client.get_result().code, KickResult.ABORTED)
        self.assertIn("canceled", self.client.get_result().reason)
        self.assertNotIn("kick", phases, "canceled while raising the foot, it kicked anyway")
        rospy.sleep(1.0)
        after = rospy.wait_for_message("joint_states", JointState, 10)
        # standing on both feet in the default pose again, upright
        legs = [i for i, n in enumerate(after.name) if n in self.robot_config.leg_joints]
        self.assertEqual(len(legs), 12)
        diff = np.abs(np.array(after.position)[legs] - np.array(before.position)[legs]).max()
        self.assertLess(diff, 0.05, "the legs ended %.3f rad from where they started" % diff)
        self.assertLess(math.degrees(self.max_tilt), 20.0, "the robot fell")

    def test_unreachable_goal_moves_nothing(self):
        # inside the kickable area near its far edge (the kid humanoid: 0.38 m, 29 cm past the toes):
        # neither leg reaches the contact
        area = self.places.reach
        bx = rospy.get_param("/dynamic_kick/kickable_x_max") - 0.125 * area
        by = self.places.y(-0.625)
        self.reset(bx, by)
        before = rospy.wait_for_message("joint_states", JointState, 10)
        ball_before = self.ball_xy()
        state, res, _ = self.send(self.goal(bx, by, 0, self.places.speed(2 / 3)))
        self.assertEqual(res.code, KickResult.UNREACHABLE, res.reason)
        self.assertEqual(state, GoalStatus.REJECTED)
        self.assertIn("reach", res.reason)
        self.assertIn("right foot", res.reason)
        self.assertIn("left foot", res.reason)   # both feet were tried
        rospy.sleep(0.5)
        after = rospy.wait_for_message("joint_states", JointState, 10)
        self.assertLess(np.abs(np.array(after.position) - np.array(before.position)).max(), 0.01)
        self.assertLess(np.hypot(*(self.ball_xy() - ball_before)), 0.005)

    def test_bad_goals_are_rejected_with_a_reason(self):
        nan = float("nan")
        bx, by, v = self.bx, self.by, self.places.speed(2 / 3)
        zero_q = self.goal(bx, by, 0, v)
        zero_q.kick_direction.z = zero_q.kick_direction.w = 0.0
        long_q = self.goal(bx, by, 0, v)
        long_q.kick_direction.w = 2.0
        far = rospy.get_param("/dynamic_kick/kickable_x_max") + 10 * self.places.reach
        cases = {
            "nan": (self.goal(nan, by, 0, v), "NaN"),
            "inf speed": (self.goal(bx, by, 0, float("inf")), "NaN or infinite"),
            "zero quaternion": (zero_q, "unit quaternion"),
            "non-unit quaternion": (long_q, "unit quaternion"),
            "negative speed": (self.goal(bx, by, 0, -v), "positive"),
            "too fast": (self.goal(bx, by, 0, self.places.speed(20.0)), "max_kick_speed"),
            "unknown frame": (self.goal(bx, by, 0, v, frame="no_such_frame"), "no_such_frame"),
            "out of area": (self.goal(far, 0.0, 0, v), "kickable area"),
            "backwards": (self.goal(bx, by, 180, v), "backwards"),
        }
        errors = []
        for name, (goal, words) in cases.items():
            with collect(errors, name):
                state, res, _ = self.send(goal, timeout=10)
                self.assertEqual(state, GoalStatus.REJECTED)
                self.assertEqual(res.code, KickResult.REJECTED)
                self.assertIn(words, res.reason)
        self.assertFalse(errors, "\n".join(errors))

    def test_reconfigure_changes_the_next_kick(self):
        # `dynparam set` of a slower foot_speed (half the YAML's) makes the next kick last longer
        durations = []
        own = float(rospy.get_param("/dynamic_kick/foot_speed"))
        for foot_speed in (own, own / 2):
            subprocess.run(["rosrun", "dynamic_reconfigure", "dynparam", "set", "/dynamic_kick", "foot_speed",
                            str(foot_speed)], check=True, timeout=60)
            self.assertAlmostEqual(rospy.get_param("/dynamic_kick/foot_speed"), foot_speed)
            self.reset(self.bx, -self.by)
            t0 = rospy.get_time()
            state, res, _ = self.send(self.goal(self.bx, -self.by, 0, self.places.speed(2 / 3)))
            self.assertEqual(state, GoalStatus.SUCCEEDED, res.reason)
            durations.append(rospy.get_time() - t0)
            rospy.sleep(1.0)
        ReconfigureClient("dynamic_kick", timeout=10).update_configuration({"foot_speed": own})
        self.assertGreater(durations[1], durations[0] + 0.2)


if __name__ == "__main__":
    rostest.rosrun("dynamic_kick", "test_kick_action", KickActionTest)
