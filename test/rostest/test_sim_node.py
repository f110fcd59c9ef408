#!/usr/bin/env python3
"""rostest for sim_node: equal stamps, reset, refusing bad goals, lockstep. Waits use wall time (the
node drives /clock, which stops while the lockstep waits)."""
import threading
import time
import unittest
import xml.etree.ElementTree as ET

import rospy
import rostest
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import UInt32
from std_srvs.srv import Trigger
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
from geometry_msgs.msg import Point, Pose2D, Vector3

from dynamic_kick.msg import FootPressure
from dynamic_kick.robot_config import load_robot_config
from dynamic_kick.srv import ResetSim, ResetSimRequest


def wait_until(pred, timeout=10.0, period=0.01):
    end = time.time() + timeout
    while time.time() < end:
        if pred():
            return True
        time.sleep(period)
    return pred()


class Recorder:
    def __init__(self, topic, cls, keep=2000):
        self.lock = threading.Lock()
        self.msgs = []
        self.keep = keep
        self.sub = rospy.Subscriber(topic, cls, self.cb, queue_size=1000, tcp_nodelay=True)

    def cb(self, msg):
        with self.lock:
            self.msgs.append(msg)
            del self.msgs[:-self.keep]

    def last(self):
        with self.lock:
            return self.msgs[-1] if self.msgs else None

    def stamps(self):
        with self.lock:
            return [m.header.stamp.to_nsec() for m in self.msgs]

    def clear(self):
        with self.lock:
            self.msgs = []


class TestSimNode(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_sim_node", anonymous=True)
        # two joints besides the legs (the kid humanoid's HeadPan and HeadTilt): the first whose range
        # holds 0.5 rad and not 9 rad, and another whose range holds 0.1 rad
        legs = set(load_robot_config(rospy.get_param("/robot_config")).leg_joints)
        others = [(j.get("name"), float(j.find("limit").get("lower")), float(j.find("limit").get("upper")))
                  for j in ET.fromstring(rospy.get_param("/robot_description")).iter("joint")
                  if j.get("type") == "revolute" and j.get("name") not in legs]
        cls.j1 = next(n for n, lo, hi in others if lo < 0.5 < hi and not lo < 9.0 < hi)
        cls.j2 = next(n for n, lo, hi in others if lo < 0.1 < hi and n != cls.j1)
        cls.joints = Recorder("joint_states", JointState)
        cls.pressure = Recorder("foot_pressure", FootPressure)
        cls.imu = Recorder("imu/data", Imu)
        cls.ball = Recorder("sim/ball", Odometry, keep=50)
        cls.timeouts = Recorder("sim/lockstep_timeouts", UInt32, keep=10)
        cls.goals = rospy.Publisher("joint_goals", JointTrajectory, queue_size=10, tcp_nodelay=True)
        assert wait_until(lambda: cls.joints.last() is not None and cls.pressure.last() is not None
                          and cls.imu.last() is not None, 30.0), "no sensor data from sim_node"
        assert wait_until(lambda: cls.goals.get_num_connections() > 0, 10.0)
        rospy.wait_for_service("sim/reset", 10.0)
        cls.reset = rospy.ServiceProxy("sim/reset", ResetSim)
        rospy.wait_for_service("sim/release_lockstep", 10.0)
        cls.release_srv = rospy.ServiceProxy("sim/release_lockstep", Trigger)

    def send(self, names, positions, stamp=None):
        msg = JointTrajectory()
        msg.header.stamp = stamp if stamp is not None else self.joints.last().header.stamp
        msg.joint_names = list(names)
        if names or positions:
            msg.points = [JointTrajectoryPoint(positions=list(positions))]
        self.goals.publish(msg)

    def release(self):
        self.release_srv()
        time.sleep(0.1)

    def joint(self, name):
        m = self.joints.last()
        return m.position[list(m.name).index(name)]

    def alive(self):
        last = self.joints.last().header.stamp
        return wait_until(lambda: self.joints.last().header.stamp > last, 5.0)

    def test_1_equal_stamps(self):
        for r in (self.joints, self.pressure, self.imu):
            r.clear()
        time.sleep(1.0)
        js, fp, im = set(self.joints.stamps()), set(self.pressure.stamps()), set(self.imu.stamps())
        self.assertGreater(len(js), 50)
        common = js & fp & im
        self.assertGreater(len(common), 0.8 * len(js), "joint_states, foot_pressure and imu/data "
                           "must share their stamps")
        m = self.pressure.last()
        self.assertAlmostEqual(sum(m.left) + sum(m.right), 7.514 * 9.81, delta=5.0)
        self.assertAlmostEqual(self.imu.last().linear_acceleration.z, 9.81, delta=1.0)
        self.assertEqual(self.imu.last().header.frame_id, "imu_link")

    def test_2_reset_moves_ball(self):
        req = ResetSimRequest(robot=Pose2D(0.0, 0.0, 0.0), ball_position=Point(0.5, 0.3, 0.0),
                              ball_velocity=Vector3(0.0, 0.0, 0.0))
        res = self.reset(req)
        self.assertTrue(res.success, res.message)
        self.ball.clear()
        self.assertTrue(wait_until(lambda: self.ball.last() is not None, 5.0))
        p = self.ball.last().pose.pose.position
        self.assertAlmostEqual(p.x, 0.5, delta=0.01)
        self.assertAlmostEqual(p.y, 0.3, delta=0.01)
        self.assertAlmostEqual(p.z, 0.07, delta=0.005)

    def test_3_bad_goals_refused(self):
        self.send([self.j1], [0.5])
        self.release()                  # goals persist; let the sim run freely
        self.assertTrue(wait_until(lambda: abs(self.joint(self.j1) - 0.5) < 0.01, 10.0))
        bad = [([self.j1], [float("nan")]), (["NoSuchJoint"], [0.0]), ([self.j1], [9.0]),
               ([self.j1, self.j2], [0.1])]
        for names, pos in bad:
            self.send(names, pos)
            time.sleep(0.05)
        msg = JointTrajectory()         # names but no points
        msg.header.stamp = self.joints.last().header.stamp
        msg.joint_names = [self.j1]
        self.goals.publish(msg)
        self.release()
        self.assertTrue(self.alive(), "sim_node stopped publishing after bad goals")
        time.sleep(0.3)
        self.assertAlmostEqual(self.joint(self.j1), 0.5, delta=0.01)  # servos hold the last good goal
        self.send([self.j1], [0.0])
        self.release()

    def test_4_lockstep(self):
        self.send([self.j2], [0.1])             # engages the lockstep
        time.sleep(0.5)
        s = self.joints.last().header.stamp
        time.sleep(0.5)
        self.assertEqual(self.joints.last().header.stamp, s, "sim time advanced without an answer")
        for _ in range(3):                         # each answer lets exactly one tick through
            self.send([self.j2], [0.1], stamp=s)
            self.assertTrue(wait_until(lambda: self.joints.last().header.stamp > s, 3.0))
            time.sleep(0.2)
            s2 = self.joints.last().header.stamp
            self.assertEqual((s2 - s).to_nsec(), 2000000, "one answer must advance one 2 ms tick")
            s = s2
        for _ in range(2):                         # an answer without goals is an answer too
            self.send([], [], stamp=s)
            self.assertTrue(wait_until(lambda: self.joints.last().header.stamp > s, 3.0))
            time.sleep(0.2)
            s2 = self.joints.last().header.stamp
            self.assertEqual((s2 - s).to_nsec(), 2000000, "an empty answer must advance one 2 ms tick")
            s = s2
        self.assertEqual(self.timeouts.last().data if self.timeouts.last() else 0, 0)
        self.release()
        self.assertTrue(wait_until(lambda: (self.joints.last().header.stamp - s).to_sec() > 0.1, 5.0),
                        "sim/release_lockstep must release the lockstep")


if __name__ == "__main__":
    rostest.rosrun("dynamic_kick", "test_sim_node", TestSimNode)
