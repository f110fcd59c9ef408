"""The simulated robot's sensors as ROS messages (sim_node publishes them every physics tick, all with
the tick's stamp): /clock, foot_pressure, cop_l / cop_r (only while that foot carries >= 5 N), imu/data,
sim/ball, sim/robot and, last, joint_states (the kick node's lockstep drive steps once the tick's
joint_states is in). The messages are made once and refilled every tick."""
import numpy as np
import rospy
from geometry_msgs.msg import PointStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, JointState

from .. import sim as kidsim
from ..msg import FootPressure


def _diag(v):
    return [v, 0.0, 0.0, 0.0, v, 0.0, 0.0, 0.0, v]


class SimTopics:
    def __init__(self, robot, joint_names):
        # queue_size=None: synchronous publishing, in order (joint_states arrives last) and without a
        # queue thread's latency in the lockstep loop
        pub = lambda name, cls: rospy.Publisher(name, cls, queue_size=None, tcp_nodelay=True)
        self.pub_clock = pub("/clock", Clock)
        self.pub_joints = pub("joint_states", JointState)
        self.pub_pressure = pub("foot_pressure", FootPressure)
        self.pub_cop = {"left": pub("cop_l", PointStamped), "right": pub("cop_r", PointStamped)}
        self.pub_imu = pub("imu/data", Imu)
        self.pub_ball = pub("sim/ball", Odometry)
        self.pub_robot = pub("sim/robot", Odometry)
        self.m_clock = Clock()
        self.m_joints = JointState()
        self.m_joints.name = list(joint_names)
        self.m_pressure = FootPressure()
        self.m_cop = {}
        for side in ("left", "right"):
            m = PointStamped()
            m.header.frame_id = robot.legs[side].sole
            self.m_cop[side] = m
        self.m_imu = Imu()
        self.m_imu.header.frame_id = robot.imu_frame
        self.m_imu.orientation_covariance = _diag(kidsim.ORIENTATION_NOISE ** 2)
        self.m_imu.angular_velocity_covariance = _diag(kidsim.GYRO_NOISE ** 2)
        self.m_imu.linear_acceleration_covariance = _diag(kidsim.ACCEL_NOISE ** 2)
        self.m_ball = Odometry()
        self.m_ball.header.frame_id = "world"
        self.m_ball.child_frame_id = "ball"
        self.m_ball.pose.pose.orientation.w = 1.0
        self.m_robot = Odometry()
        self.m_robot.header.frame_id = "world"
        self.m_robot.child_frame_id = robot.base_link

    def publish(self, sim, tick_ns):
        """Every sensor of the tick `tick_ns` (its sim time in ns) of the KidSim `sim`."""
        stamp = rospy.Time(tick_ns // 1000000000, tick_ns % 1000000000)
        self.m_clock.clock = stamp
        self.pub_clock.publish(self.m_clock)

        left, right = sim.foot_pressure()
        m = self.m_pressure
        m.header.stamp = stamp
        m.left, m.right = left, right
        self.pub_pressure.publish(m)
        for side in ("left", "right"):
            c = sim.cop(side)
            if c is not None:
                m = self.m_cop[side]
                m.header.stamp = stamp
                m.point.x, m.point.y = c
                self.pub_cop[side].publish(m)

        q, gyro, acc = sim.imu()
        m = self.m_imu
        m.header.stamp = stamp
        o = m.orientation
        o.x, o.y, o.z, o.w = q
        v = m.angular_velocity
        v.x, v.y, v.z = gyro
        a = m.linear_acceleration
        a.x, a.y, a.z = acc
        self.pub_imu.publish(m)

        (bp, bv) = sim.ball_state()
        m = self.m_ball
        m.header.stamp = stamp
        p = m.pose.pose.position
        p.x, p.y, p.z = bp
        t = m.twist.twist.linear
        t.x, t.y, t.z = bv          # the ball frame is world-aligned
        self.pub_ball.publish(m)

        (rp, rq), (rl, ra) = sim.robot_state()
        m = self.m_robot
        m.header.stamp = stamp
        p = m.pose.pose.position
        p.x, p.y, p.z = rp
        o = m.pose.pose.orientation
        o.x, o.y, o.z, o.w = rq
        # nav_msgs/Odometry: the twist is expressed in the child frame (base_link).
        R = kidsim.quat_to_matrix(rq)
        lin = R.T @ np.array(rl)
        ang = R.T @ np.array(ra)
        t = m.twist.twist
        t.linear.x, t.linear.y, t.linear.z = lin.tolist()
        t.angular.x, t.angular.y, t.angular.z = ang.tolist()
        self.pub_robot.publish(m)

        names, pos, vel, eff = sim.joint_states()
        m = self.m_joints
        m.header.stamp = stamp
        m.position, m.velocity, m.effort = pos, vel, eff
        self.pub_joints.publish(m)
