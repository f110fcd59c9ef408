"""The CAD-style robot, urdf/cad_humanoid.urdf (turned joint frames with rpy, axes `0 0 1` in them, mixed
axis signs, the knee and the foot off the leg's line along x, the sole frame off the ankle, numbered names,
an extra fixed foot link, a turned IMU, a root with products of inertia) with its YAML: the URDF is the
generator's and as unlike the other robots as it claims, its YAML is make_robot_yaml's output untouched,
its goals plan, it stands and a simulated kick with each foot goes where it was sent."""
import math
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import yaml

from dynamic_kick.goal_places import GoalPlaces
from dynamic_kick.robot_args import load_robot
from dynamic_kick.robot_config import PACKAGE_ROOT
import robot_checks
from robot_checks import assert_masses_agree, assert_stands_with_its_weight_on_the_feet, in_process

URDF = os.path.join(PACKAGE_ROOT, "urdf", "cad_humanoid.urdf")
YAML = os.path.join(PACKAGE_ROOT, "urdf", "cad_humanoid.yaml")
ROBOT = load_robot(URDF, YAML)
ROOT = ET.parse(URDF).getroot()
JOINTS = {j.get("name"): j for j in ROOT.iter("joint")}


def urdf_mass():
    return sum(float(m.get("value")) for m in ROOT.iter("mass"))


def test_generator_output_is_committed():
    robot_checks.assert_generator_output_is_committed("gen_cad_humanoid.py")


def test_check_urdf_passes():
    robot_checks.assert_check_urdf_passes(URDF, "body_link")


def test_written_as_a_cad_exporter_writes_it():
    from dynamic_kick.robot_yaml import UrdfTree
    tree = UrdfTree(ROBOT.urdf_xml)
    cfg = ROBOT.config
    for side in ("left", "right"):
        for name in cfg.legs[side].joints:
            rpy = [float(v) for v in JOINTS[name].find("origin").get("rpy").split()]
            assert max(abs(v) for v in rpy) > 0.3, name                      # every leg frame turned
        ankle = tree.pose(tree.joints[cfg.legs[side].joints[-1]].child)[:3, 3]
        sole = tree.pose(cfg.legs[side].sole)
        assert np.allclose(sole[:3, :3], np.eye(3), atol=1e-4)              # the sole frame level ...
        assert math.hypot(*(sole[:2, 3] - ankle[:2])) > 0.02                 # ... and off the ankle
        assert tree.joints[cfg.legs[side].joints[-1]].child != tree.parent_joint[cfg.legs[side].sole].parent
    assert [j.find("axis").get("xyz") for j in ROOT.iter("joint") if j.get("name") == "leg_left_3_joint"] == ["0 0 1"]
    imu = tree.pose(cfg.imu_frame)[:3, :3]
    assert imu[2, 2] < -0.99                                                 # the IMU mounted upside down
    inertia = ROOT.find("link[@name='body_link']/inertial/inertia")
    assert abs(float(inertia.get("ixz"))) > 1e-3                             # products of inertia
    assert not set(cfg.leg_joints) & set(load_robot().config.leg_joints)


def test_yaml_is_make_robot_yamls_output():
    from dynamic_kick.robot_yaml import make_robot_yaml
    with open(URDF) as f:
        made = yaml.safe_load(make_robot_yaml(f.read(), urdf_name="cad_humanoid.urdf"))
    with open(YAML) as f:
        assert yaml.safe_load(f) == made


@pytest.fixture(scope="module")
def kinematics():
    from dynamic_kick.kinematics import Kinematics
    return Kinematics(ROBOT.config, ROBOT.urdf_xml)


def test_goals_plan(kinematics):
    """Planning only: straight and 30 deg kicks with each foot, a lying ball at half and at 0.8 of the
    top speed."""
    from dynamic_kick.engine import KickGoal
    engine, left, right, bias = in_process(ROBOT.config, kinematics)
    places = GoalPlaces.of(ROBOT.config)
    for aside, deg in ((-1.125, 0.0), (1.125, 0.0), (-1.125, 30.0), (1.125, -30.0)):
        for speed in (0.5, 0.8):
            plan = engine.plan(KickGoal(*places.goal(1.25, aside, deg, speed)), left, right, com_bias=bias)
            assert plan.kicking_foot == ("right" if aside < 0 else "left")


def test_fast_straight_kicks_plan(kinematics):
    """Planning only: at 14/15 of max_kick_speed (the benchmarks' fast kicks) a straight kick at every ball
    of the grid in front of the feet plans, near (a sixteenth of a reach clear of the toes) to far, the
    ball inside, in front of and outside each foot. The maker's old rule (1.25 x the servos' foot speed,
    1.53 m/s) left the near ones UNREACHABLE: the hip pitch servos drove the foot at 77-80 % of the speed."""
    from dynamic_kick.controller import KickController, Sensors
    from dynamic_kick.engine import KickGoal
    places = GoalPlaces.of(ROBOT.config)
    controller = KickController(ROBOT.config, kinematics)
    sensors = Sensors(t=0.0, joints=dict(ROBOT.config.standing_joints))
    for ahead in (0.9375, 1.25, 1.5625):
        for aside in (-1.875, -1.125, -0.625, 0.625, 1.125, 1.875):
            controller.plan_kick(KickGoal(*places.goal(ahead, aside, 0.0, 14 / 15)), sensors)


sim = robot_checks.sim_fixture(URDF, ROBOT.config)


def test_masses_agree(sim):
    assert_masses_agree(sim, ROBOT.config, ROBOT.urdf_xml, urdf_mass())


def test_stands_with_its_weight_on_the_feet(sim):
    assert_stands_with_its_weight_on_the_feet(sim, ROBOT.config, urdf_mass())


@pytest.mark.parametrize("aside,deg,foot", [(-1.125, 0.0, "right"), (1.125, -15.0, "left")])
def test_kicks_where_it_was_sent(sim, kinematics, aside, deg, foot):
    from dynamic_kick.controller import KickController
    from dynamic_kick.engine import KickGoal
    from dynamic_kick.sim_kick import run_kick
    goal = KickGoal(*GoalPlaces.of(ROBOT.config).goal(1.25, aside, deg, 0.8))
    o = run_kick(sim, KickController(ROBOT.config, kinematics), goal, after=1.0, seed=3)
    assert o.status == "kicked", o.reason
    assert o.kicking_foot == foot
    assert o.ball_hit and not o.fell and o.max_tilt < 20.0
    assert o.direction_error < 15.0
    assert abs(o.ball_speed / goal.kick_speed - 1.0) < 0.2, (o.ball_speed, goal.kick_speed)
    assert o.leg_contacts == 0, o.leg_contact_links


def test_hip_pitch_before_roll_plans():
    """The variant with the hip's pitch joint before its roll joint (yaw -> pitch -> roll, still meeting
    in a point): the maker says the order is not the usual one, and straight kicks with each foot plan
    (nothing takes the second joint for the roll)."""
    from dynamic_kick.engine import KickGoal
    from dynamic_kick.kinematics import Kinematics
    from dynamic_kick.robot_config import load_robot_config
    from dynamic_kick.robot_yaml import make_robot_yaml
    sys.path.insert(0, os.path.join(PACKAGE_ROOT, "urdf"))
    import gen_cad_humanoid
    xml = gen_cad_humanoid.build(hip_pitch_first=True).xml()
    text = make_robot_yaml(xml)
    assert "axes are z y x y y x at the zero pose" in text
    robot = load_robot_config(yaml.safe_load(text))
    kin = Kinematics(robot, xml)
    assert kin.ik.has_closed_form("left") and kin.ik.has_closed_form("right")
    engine, left, right, bias = in_process(robot, kin)
    places = GoalPlaces.of(robot)
    for aside in (-1.125, 1.125):
        plan = engine.plan(KickGoal(*places.goal(1.25, aside, 0.0, 0.6)), left, right, com_bias=bias)
        assert plan.kicking_foot == ("right" if aside < 0 else "left")
