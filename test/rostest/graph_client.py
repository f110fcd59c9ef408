"""What each rostest against the simulated kick graph does first, in one place: the test's node, the
kick's action client and the simulation's reset service, once the action server, the reset service and
the sensors are up (the node answers "no imu/data received yet" until its sensors come)."""
import math

import actionlib
import rospy
from sensor_msgs.msg import Imu, JointState

from dynamic_kick.msg import KickAction
from dynamic_kick.srv import ResetSim


def connect(node_name):
    """(action client, sim/reset proxy) for a test node called node_name, the graph up and its sensors
    flowing."""
    rospy.init_node(node_name)
    client = actionlib.SimpleActionClient("dynamic_kick", KickAction)
    assert client.wait_for_server(rospy.Duration(120)), "no dynamic_kick action server"
    rospy.wait_for_service("sim/reset", 60)
    rospy.wait_for_message("imu/data", Imu, 60)
    rospy.wait_for_message("joint_states", JointState, 60)
    return client, rospy.ServiceProxy("sim/reset", ResetSim)


def tilt_of(q):
    """The angle between the torso's z axis (orientation q) and the world's z axis."""
    return math.acos(max(-1.0, min(1.0, 1 - 2 * (q.x * q.x + q.y * q.y))))
