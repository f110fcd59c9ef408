"""The second robot, urdf/small_humanoid.urdf (OP3-like, other names and proportions, base_link with mass,
plain box feet) with its generated YAML: the URDF is the generator's, the simulation's mass is the URDF's
and the IK library's, it stands with its weight on its feet, and an in-process straight kick kicks the
ball forward with the robot up and the legs apart."""
import math
import os
import xml.etree.ElementTree as ET

import pytest

from dynamic_kick.goal_places import GoalPlaces
from dynamic_kick.robot_args import load_robot
from dynamic_kick.robot_config import PACKAGE_ROOT
import robot_checks
from robot_checks import assert_masses_agree, assert_stands_with_its_weight_on_the_feet

URDF = os.path.join(PACKAGE_ROOT, "urdf", "small_humanoid.urdf")
YAML = os.path.join(PACKAGE_ROOT, "urdf", "small_humanoid.yaml")
ROBOT = load_robot(URDF, YAML)


def urdf_mass():
    return sum(float(m.get("value")) for m in ET.parse(URDF).getroot().iter("mass"))


def test_generator_output_is_committed():
    robot_checks.assert_generator_output_is_committed("gen_small_humanoid.py")


def test_check_urdf_passes():
    robot_checks.assert_check_urdf_passes(URDF, "base_link")


def test_urdf_is_another_robot():
    """What the package must not assume: it is not the kid humanoid's shape or names."""
    root = ET.parse(URDF).getroot()
    links = {l.get("name"): l for l in root.iter("link")}
    assert links["base_link"].find("inertial") is not None          # the root carries mass
    assert 3.0 <= urdf_mass() <= 4.0
    revolute = [j for j in root.iter("joint") if j.get("type") == "revolute"]
    assert len(revolute) == 20
    for j in revolute:
        lim = j.find("limit")
        assert float(lim.get("velocity")) > 0 and float(lim.get("effort")) > 0
    for side in ("l", "r"):   # the feet: one plain box, nothing below the sole frame
        foot = links["%s_ank_roll_link" % side]
        assert [c.find("geometry")[0].tag for c in foot.findall("collision")] == ["box"]
        assert links["%s_foot_contact" % side].find("collision") is None


sim = robot_checks.sim_fixture(URDF, ROBOT.config)


def test_masses_agree(sim):
    """The URDF, pybullet and the IK library's CoM model count the same mass (base_link's included)."""
    kin = assert_masses_agree(sim, ROBOT.config, ROBOT.urdf_xml, urdf_mass())
    # the CoM in the standing pose lies over the support polygon, as the IK's model says
    com, _ = kin.ik.centre_of_mass(ROBOT.config.standing_joints)
    left, right = kin.soles_in_base(ROBOT.config.standing_joints)
    mid = (left[:3, 3] + right[:3, 3]) / 2
    assert abs(com[0] - mid[0]) < ROBOT.config.sole_length / 4 and abs(com[1] - mid[1]) < 0.005


def test_stands_with_its_weight_on_the_feet(sim):
    assert_stands_with_its_weight_on_the_feet(sim, ROBOT.config, urdf_mass())
    for side in ("left", "right"):
        assert sim.link_pose(ROBOT.config.legs[side].sole)[0][2] == pytest.approx(0.0, abs=2e-3)


def test_straight_kick_kicks_the_ball_forward(sim):
    from dynamic_kick.controller import KickController
    from dynamic_kick.engine import KickGoal
    from dynamic_kick.kinematics import Kinematics
    from dynamic_kick.sim_kick import run_kick
    places = GoalPlaces.of(ROBOT.config)
    goal = KickGoal(*places.goal(1.25, -1.125, 0.0, 14 / 15))     # in front of the right foot
    o = run_kick(sim, KickController(ROBOT.config, Kinematics(ROBOT.config, ROBOT.urdf_xml)), goal, after=1.0,
                 seed=3)
    assert o.status == "kicked", o.reason
    assert o.kicking_foot == "right"
    assert o.ball_hit and not o.fell
    assert o.direction_error < 10.0
    assert o.ball_speed > 0.7 * goal.kick_speed
    assert o.leg_contacts == 0, o.leg_contact_links
    assert math.cos(o.ball_direction) > 0.95                      # forward
