"""The same robot in other frames (urdf_reframe.reframe_legs: every leg link's frame turned, as a CAD
exporter writes a URDF, joint origins with rpy and axes such as `0 0 1` in turned frames) must give the same
robot YAML, the same kinematics and the same plans: nothing may read a link's own axes as the robot's."""
import os

import numpy as np
import pytest
import yaml

from dynamic_kick.robot_config import PACKAGE_ROOT, load_robot_config, load_robot_yaml
from dynamic_kick.robot_yaml import make_robot_yaml
from urdf_reframe import reframe_legs

URDF_DIR = os.path.join(PACKAGE_ROOT, "urdf")
ROBOTS = ("kid_humanoid", "small_humanoid", "teen_humanoid")


def read(path):
    with open(path) as f:
        return f.read()


def urdf_and_config(name):
    return read(os.path.join(URDF_DIR, name + ".urdf")), load_robot_yaml(os.path.join(URDF_DIR, name + ".yaml"))


def assert_same_values(a, b, path=""):
    """Two parsed YAMLs alike: the same keys and strings, numbers within their rounding."""
    if isinstance(a, dict):
        assert sorted(a) == sorted(b), path
        for k in a:
            assert_same_values(a[k], b[k], "%s.%s" % (path, k))
    elif isinstance(a, list):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            assert_same_values(x, y, "%s[%d]" % (path, i))
    elif isinstance(a, (int, float)) and not isinstance(a, bool):
        assert b == pytest.approx(a, rel=2e-3, abs=2e-4), path
    else:
        assert a == b, path


@pytest.mark.parametrize("name", ROBOTS)
def test_the_maker_gives_the_same_yaml_in_turned_frames(name):
    xml, robot = urdf_and_config(name)
    turned = reframe_legs(xml, robot)
    assert turned != xml
    assert_same_values(yaml.safe_load(make_robot_yaml(xml)), yaml.safe_load(make_robot_yaml(turned)))


def test_turned_frames_keep_the_kinematics():
    from dynamic_kick.kinematics import Kinematics
    xml, robot = urdf_and_config("small_humanoid")
    a, b = Kinematics(robot, xml), Kinematics(robot, reframe_legs(xml, robot))
    rng = np.random.default_rng(3)
    for _ in range(5):
        q = dict(zip(a.joint_names, rng.uniform(-0.4, 0.4, 12)))
        for side in ("left", "right"):
            assert np.allclose(a.sole_in_base(side, q), b.sole_in_base(side, q), atol=1e-6)
        assert np.allclose(a.com_in_support("left", q), b.com_in_support("left", q), atol=1e-6)
        assert a.leg_distance(q)[0] == pytest.approx(b.leg_distance(q)[0], abs=1e-6)
    assert np.allclose(a.dynamics.accelerations("left", np.zeros((1, 6))),
                       b.dynamics.accelerations("left", np.zeros((1, 6))), rtol=1e-6)


def test_a_sole_frame_tilted_against_its_foot_is_an_error():
    from dynamic_kick.robot_yaml import RobotYamlError
    from urdf_reframe import reframe
    xml, _robot = urdf_and_config("small_humanoid")
    with pytest.raises(RobotYamlError) as e:
        make_robot_yaml(reframe(xml, {"l_foot_contact": (0.0, 0.1, 0.0)}))
    assert "left foot's collision box" in str(e.value) and "tilted 5.7 deg" in str(e.value)
    assert "--left-sole" in str(e.value)


def test_a_sole_frame_whose_x_is_not_forward_is_an_error():
    """A foot link's frame used as the sole with its x along the side (boxes measured along the wrong
    axes, every foot pose turned) is named, not taken."""
    from dynamic_kick.robot_yaml import RobotYamlError
    from urdf_reframe import reframe
    xml, _robot = urdf_and_config("small_humanoid")
    with pytest.raises(RobotYamlError) as e:
        make_robot_yaml(reframe(xml, {"r_foot_contact": (0.0, 0.0, 1.5708)}))
    assert "right sole frame r_foot_contact is turned 90 deg about z" in str(e.value)
    assert "--right-sole" in str(e.value)
    text = make_robot_yaml(reframe(xml, {"r_foot_contact": (0.0, 0.0, 0.2)}))
    assert "NOTE: the right sole frame r_foot_contact points 11.5 deg off base_link's x" in text
