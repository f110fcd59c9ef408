"""An IMU mounted turned in the trunk (upside down, a quarter turn: its URDF frame turned against
base_link) reports its own frame's orientation and rates; the kick must read them as the trunk's
(imu_mount.ImuMount), or an upright robot reads as fallen and its roll and pitch rates swap."""
import math
import os

import numpy as np
import pytest

from dynamic_kick.geometry import matrix_rpy, quaternion_from_rpy, rpy_matrix, tilt_of_quaternion
from dynamic_kick.imu_mount import ImuMount
from dynamic_kick.robot_config import DEFAULT_URDF, load_robot_yaml
from dynamic_kick.sensor_inputs import SensorInputs
from urdf_reframe import reframe

ROBOT = load_robot_yaml()
TURN = (math.pi, 0.0, -math.pi / 2)     # upside down, a quarter turn about the vertical


def read(path):
    with open(path) as f:
        return f.read()


class _Kinematics:
    def __init__(self, mount):
        self.imu_mount = mount


def _quaternion_matrix(q):
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def test_the_kid_imu_is_not_turned():
    assert ImuMount.from_urdf(read(DEFAULT_URDF), ROBOT) is None


def test_a_turned_imu_reads_as_the_trunk():
    mount = ImuMount.from_urdf(reframe(read(DEFAULT_URDF), {ROBOT.imu_frame: TURN}), ROBOT)
    assert mount is not None and np.allclose(mount.rotation, rpy_matrix(*TURN), atol=1e-9)
    trunk = rpy_matrix(0.05, -0.1, 0.7)                 # base_link in the world: leaning, turned
    rates = np.array([0.2, -0.3, 0.05])                 # base_link's angular velocity in base_link
    imu = trunk @ mount.rotation                        # what the turned board reports
    reading = quaternion_from_rpy(*matrix_rpy(imu)), tuple(mount.rotation.T @ rates)
    inputs = SensorInputs(ROBOT, _Kinematics(mount))
    assert inputs.on_imu(*reading, stamp=1.0) is None
    assert np.allclose(_quaternion_matrix(inputs.imu_orientation), trunk, atol=1e-9)
    assert np.allclose(inputs.imu_rates, rates, atol=1e-12)
    assert math.degrees(tilt_of_quaternion(*inputs.imu_orientation)) < 7
    assert math.degrees(tilt_of_quaternion(*reading[0])) > 170      # as read: upside down


def test_an_imu_on_a_moving_link_is_an_error():
    robot = load_robot_yaml()
    robot.imu_frame = "head"
    with pytest.raises(ValueError, match="not fixed to base_link.*HeadPan"):
        ImuMount.from_urdf(read(DEFAULT_URDF), robot)


def test_the_maker_takes_no_imu_on_a_moving_link():
    """An IMU link in the head is no trunk IMU: make_robot_yaml names base_link, with a note."""
    import xml.etree.ElementTree as ET
    import yaml
    from dynamic_kick.robot_config import PACKAGE_ROOT
    from dynamic_kick.robot_yaml import make_robot_yaml
    root = ET.fromstring(read(os.path.join(PACKAGE_ROOT, "urdf", "small_humanoid.urdf")))
    next(j for j in root.iter("joint") if j.get("name") == "body_imu_joint").find("parent").set("link", "head_tilt_link")
    text = make_robot_yaml(ET.tostring(root, encoding="unicode"))
    assert yaml.safe_load(text)["frames"]["imu"] == "base_link"
    assert "NOTE: the IMU link body_imu moves against base_link" in text


def _small_with_imu_renamed(name, gazebo):
    """The small humanoid with its IMU link renamed (and, if gazebo, declared as a Gazebo IMU sensor)."""
    import xml.etree.ElementTree as ET
    from dynamic_kick.robot_config import PACKAGE_ROOT
    root = ET.fromstring(read(os.path.join(PACKAGE_ROOT, "urdf", "small_humanoid.urdf")))
    next(l for l in root.iter("link") if l.get("name") == "body_imu").set("name", name)
    next(j for j in root.iter("joint") if j.get("name") == "body_imu_joint").find("child").set("link", name)
    if gazebo:
        g = ET.SubElement(root, "gazebo", reference=name)
        ET.SubElement(g, "sensor", name="trunk_imu_sensor", type="imu")
    return ET.tostring(root, encoding="unicode")


def test_the_maker_finds_the_imu_by_its_gazebo_sensor_whatever_its_name():
    import yaml
    from dynamic_kick.robot_yaml import make_robot_yaml
    text = make_robot_yaml(_small_with_imu_renamed("mpu6050_board", gazebo=True))
    assert yaml.safe_load(text)["frames"]["imu"] == "mpu6050_board"
    assert "<gazebo> IMU sensor" in text and "NOTE: no IMU link" not in text


def test_the_maker_says_when_it_finds_no_imu():
    """A board named after its chip, undeclared: base_link, and a note saying what that means."""
    import yaml
    from dynamic_kick.robot_yaml import make_robot_yaml
    text = make_robot_yaml(_small_with_imu_renamed("mpu6050_board", gazebo=False))
    assert yaml.safe_load(text)["frames"]["imu"] == "base_link"
    assert "NOTE: no IMU link in the URDF" in text and "set frames.imu" in text


def test_an_imu_reading_in_another_frame_is_named_once():
    inputs = SensorInputs(ROBOT, _Kinematics(None))
    upright = (0.0, 0.0, 0.0, 1.0)
    assert inputs.on_imu(upright, (0.0, 0.0, 0.0), stamp=1.0, frame=ROBOT.imu_frame) is None
    warning = inputs.on_imu(upright, (0.1, 0.0, 0.0), stamp=2.0, frame="/mpu6050_board")
    assert warning and "mpu6050_board" in warning and ROBOT.imu_frame in warning
    assert inputs.imu_stamp == 2.0 and inputs.imu_rates == (0.1, 0.0, 0.0)     # the reading is still used
    assert inputs.on_imu(upright, (0.0, 0.0, 0.0), stamp=3.0, frame="mpu6050_board") is None
    bad = inputs.on_imu((0.0, 0.0, 0.0, float("nan")), (0.0, 0.0, 0.0), stamp=4.0, frame="other_board")
    assert "other_board" in bad and "not finite" in bad and inputs.imu_stamp == 3.0
