"""The same robot under other names: every link and joint of a package robot renamed to a neutral token
(`link_07`, `joint_12`: nothing left of left, right, hip, knee, sole, foot or imu; the IMU declared as a
<gazebo> sensor, as a URDF for Gazebo does) must give the same robot YAML with the names mapped, and the
same plans: nothing may read a robot's names for what its links are."""
import os
import xml.etree.ElementTree as ET

import pytest
import yaml

from dynamic_kick.robot_config import PACKAGE_ROOT, load_robot_config
from dynamic_kick.robot_yaml import make_robot_yaml
from test_reframed_urdf import assert_same_values

URDF_DIR = os.path.join(PACKAGE_ROOT, "urdf")


def renamed(xml, imu):
    """(the URDF with every link and joint named by a token, {old name: new name}); `imu` (the old IMU
    link) gets a <gazebo> IMU sensor."""
    root = ET.fromstring(xml)
    names = {}
    for kind in ("link", "joint"):
        for i, el in enumerate(root.iter(kind)):
            names[el.get("name")] = "%s_%02d" % (kind, i)
    for el in list(root.iter("link")) + list(root.iter("joint")):
        el.set("name", names[el.get("name")])
    for j in root.iter("joint"):
        for end in ("parent", "child"):
            j.find(end).set("link", names[j.find(end).get("link")])
    g = ET.SubElement(root, "gazebo", reference=names[imu])
    ET.SubElement(g, "sensor", name="trunk_imu", type="imu")
    return ET.tostring(root, encoding="unicode"), names


def mapped(value, names, keys=False):
    """A parsed YAML with the URDF's names in it renamed (keys too where they are names: standing.joints)."""
    if isinstance(value, dict):
        return {(names.get(k, k) if keys else k): mapped(v, names, keys=(k == "joints" and isinstance(v, dict)))
                for k, v in value.items()}
    if isinstance(value, list):
        return [mapped(v, names) for v in value]
    return names.get(value, value) if isinstance(value, str) else value


@pytest.mark.parametrize("name", ("small_humanoid", "cad_humanoid"))
def test_the_maker_gives_the_same_yaml_under_other_names(name):
    with open(os.path.join(URDF_DIR, name + ".urdf")) as fh:
        xml = fh.read()
    before = yaml.safe_load(make_robot_yaml(xml))
    other, names = renamed(xml, before["frames"]["imu"])
    after = yaml.safe_load(make_robot_yaml(other))
    assert not set(names) & set(str(v) for v in after["frames"].values())
    assert_same_values(mapped(before, names), after)


def test_renamed_robot_plans_the_same_kicks():
    from dynamic_kick.controller import KickController, Sensors
    from dynamic_kick.engine import GoalUnreachable, KickGoal
    from dynamic_kick.goal_places import GoalPlaces
    from dynamic_kick.kinematics import Kinematics
    with open(os.path.join(URDF_DIR, "small_humanoid.urdf")) as fh:
        xml = fh.read()
    robots = []
    text = make_robot_yaml(xml)
    other, names = renamed(xml, yaml.safe_load(text)["frames"]["imu"])
    for urdf, yml in ((xml, text), (other, make_robot_yaml(other))):
        robot = load_robot_config(yaml.safe_load(yml))
        robots.append((robot, KickController(robot, Kinematics(robot, urdf))))
    places = GoalPlaces.of(robots[0][0])
    for goal in (places.goal(1.25, -1.125, 0.0, 14 / 15), places.goal(1.25, 1.125, -15.0, 0.8),
                 places.goal(1.0, 0.0, 45.0, 0.6)):
        answers = []
        for robot, controller in robots:
            try:
                plan = controller.plan_kick(KickGoal(*goal), Sensors(t=0.0, joints=dict(robot.standing_joints)))
                answers.append((plan.kicking_foot, round(plan.t_contact, 6), round(plan.phases[-1][2], 6),
                                round(plan.foot_velocity, 6)))
            except GoalUnreachable as e:
                answers.append(("unreachable", str(e).split(":")[0]))
        assert answers[0] == answers[1], goal
