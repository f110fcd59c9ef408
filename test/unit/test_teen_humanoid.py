"""The teen-size robot, urdf/teen_humanoid.urdf (1.17 m, 17.9 kg, long feet, slower and stronger servos,
other names, a root link with mass) with its YAML: the URDF is the generator's and a teen-size humanoid
unlike the kid one, its inertias are those of its links' boxes, every leg link has collision geometry,
the simulation's, the URDF's and the IK library's masses agree, it stands with its weight on its feet,
its YAML is make_robot_yaml's output but for the lines its header lists, and an in-process kick with
each foot kicks the ball where it was sent with the robot up and the legs apart."""
import os
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import yaml

from dynamic_kick.goal_places import GoalPlaces
from dynamic_kick.robot_args import load_robot
from dynamic_kick.robot_config import PACKAGE_ROOT
import robot_checks
from robot_checks import assert_masses_agree, assert_stands_with_its_weight_on_the_feet

URDF = os.path.join(PACKAGE_ROOT, "urdf", "teen_humanoid.urdf")
YAML = os.path.join(PACKAGE_ROOT, "urdf", "teen_humanoid.yaml")
KID_URDF = os.path.join(PACKAGE_ROOT, "urdf", "kid_humanoid.urdf")
ROBOT = load_robot(URDF, YAML)
KID = load_robot(KID_URDF, os.path.join(PACKAGE_ROOT, "urdf", "kid_humanoid.yaml"))


def root_of(path):
    return ET.parse(path).getroot()


def urdf_mass(path=URDF):
    return sum(float(m.get("value")) for m in root_of(path).iter("mass"))


def leg_servos(robot, path):
    """(effort, velocity) of each leg joint's <limit>."""
    joints = {j.get("name"): j for j in root_of(path).iter("joint")}
    return [(float(joints[n].find("limit").get("effort")), float(joints[n].find("limit").get("velocity")))
            for n in robot.config.leg_joints]


def test_generator_output_is_committed():
    robot_checks.assert_generator_output_is_committed("gen_teen_humanoid.py")


def test_check_urdf_passes():
    robot_checks.assert_check_urdf_passes(URDF, "pelvis")


def height(robot):
    """m from the soles to the highest corner of any link's collision box, standing."""
    from dynamic_kick.robot_yaml import UrdfTree
    tree = UrdfTree(robot.urdf_xml)
    sole = tree.pose(robot.config.legs["left"].sole, robot.config.standing_joints)[2, 3]
    top = -np.inf
    for name, link in tree.links.items():
        for c in link.collisions:
            if c.kind == "box":
                T = tree.pose(name, robot.config.standing_joints) @ c.origin
                corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * np.array(c.size) / 2
                top = max(top, float(((T[:3, :3] @ corners.T).T + T[:3, 3])[:, 2].max()))
    return top - sole


def test_a_teen_size_robot_unlike_the_kid_one():
    cfg, kid = ROBOT.config, KID.config
    assert 15.0 <= urdf_mass() <= 20.0
    assert 1.0 <= height(ROBOT) <= 1.2 and height(KID) < 0.9
    assert cfg.sole_length >= 1.4 * kid.sole_length                                  # long feet
    assert cfg.sole_length / cfg.trunk_height > kid.sole_length / kid.trunk_height   # other proportions
    teen, kidsv = leg_servos(ROBOT, URDF), leg_servos(KID, KID_URDF)
    assert max(v for _e, v in teen) < min(v for _e, v in kidsv)                      # slower servos
    assert min(e for e, _v in teen) > max(e for e, _v in kidsv)                      # stronger servos
    assert not set(cfg.leg_joints) & set(kid.leg_joints) and cfg.base_link != kid.base_link
    assert root_of(URDF).find("link[@name='pelvis']/inertial") is not None           # the root has mass


def test_every_leg_link_has_collision_geometry_and_box_inertia():
    """Below each leg's first joint every link but the sole's frames has a collision box; every link's
    inertia is a uniform box's of its mass (the generator's boxes), positive and within the triangle
    inequalities."""
    root = root_of(URDF)
    links = {l.get("name"): l for l in root.iter("link")}
    parent = {j.find("child").get("link"): j for j in root.iter("joint")}
    for side in ("left", "right"):
        for joint in ROBOT.config.legs[side].joints:
            child = next(j for j in root.iter("joint") if j.get("name") == joint).find("child").get("link")
            assert links[child].find("collision/geometry/box") is not None, child
    for name, link in links.items():
        inertial = link.find("inertial")
        if inertial is None:
            continue
        i = inertial.find("inertia")
        ixx, iyy, izz = (float(i.get(k)) for k in ("ixx", "iyy", "izz"))
        assert min(ixx, iyy, izz) > 0 and ixx + iyy >= izz and iyy + izz >= ixx and ixx + izz >= iyy, name
        box = link.find("collision/geometry/box")
        if box is not None and parent.get(name) is not None or name == "pelvis":
            x, y, z = (float(v) for v in box.get("size").split())
            m = float(inertial.find("mass").get("value"))
            assert (ixx, iyy, izz) == pytest.approx((m * (y * y + z * z) / 12, m * (x * x + z * z) / 12,
                                                     m * (x * x + y * y) / 12), rel=1e-4), name


def test_yaml_is_make_robot_yaml_but_for_the_tuned_lines():
    """The YAML's header names the kick keys tuned by hand; every other line is make_robot_yaml's."""
    from dynamic_kick.robot_yaml import make_robot_yaml
    with open(URDF) as f:
        made = yaml.safe_load(make_robot_yaml(f.read(), urdf_name="teen_humanoid.urdf"))
    with open(YAML) as f:
        text = f.read()
    ours = yaml.safe_load(text)
    tuned = set()
    for line in text.splitlines():
        if line.startswith("# TUNED:"):
            tuned |= {k.strip() for k in line[len("# TUNED:"):].split("(")[0].split(",") if k.strip()}
    for section in ("frames", "legs", "sole", "standing"):
        assert ours[section] == made[section], section
    assert set(ours["kick"]) == set(made["kick"])
    differ = {k for k in made["kick"] if ours["kick"][k] != made["kick"][k]}
    assert differ == tuned, "tuned by hand: %s; the header lists %s" % (sorted(differ), sorted(tuned))


sim = robot_checks.sim_fixture(URDF, ROBOT.config)


def test_masses_agree(sim):
    assert_masses_agree(sim, ROBOT.config, ROBOT.urdf_xml, urdf_mass())


def test_stands_with_its_weight_on_the_feet(sim):
    assert_stands_with_its_weight_on_the_feet(sim, ROBOT.config, urdf_mass())


@pytest.mark.parametrize("aside,deg,foot", [(-1.125, 0.0, "right"), (1.125, -15.0, "left")])
def test_kicks_where_it_was_sent(sim, aside, deg, foot):
    from dynamic_kick.controller import KickController
    from dynamic_kick.engine import KickGoal
    from dynamic_kick.kinematics import Kinematics
    from dynamic_kick.sim_kick import run_kick
    places = GoalPlaces.of(ROBOT.config)
    goal = KickGoal(*places.goal(1.25, aside, deg, 14 / 15))
    o = run_kick(sim, KickController(ROBOT.config, Kinematics(ROBOT.config, ROBOT.urdf_xml)), goal, after=1.0,
                 seed=3)
    assert o.status == "kicked", o.reason
    assert o.kicking_foot == foot
    assert o.ball_hit and not o.fell
    assert o.direction_error < 15.0
    assert abs(o.ball_speed / goal.kick_speed - 1.0) < 0.2, (o.ball_speed, goal.kick_speed)
    assert o.leg_contacts == 0, o.leg_contact_links


@pytest.mark.parametrize("deg", [90, -90])
def test_side_kicks_from_between_the_feet_keep_the_tilted_foot_off_the_ground(deg):
    """The teen's 0.27 m foot tilted 0.2 rad about its width put its toe 14 mm above the ground at
    kick_height: in the simulation it stubbed the ground mid-kick and the robot fell (ball between the
    feet, +-90 deg, 2/3 of max_kick_speed; the same tilt at half of it). Every plan keeps the swinging foot's plate ground_clearance
    above the ground (or the goal is refused); some of them plan."""
    from dynamic_kick.controller import KickController, Sensors
    from dynamic_kick.engine import GoalUnreachable, KickGoal
    from dynamic_kick.feasibility import RISKY_PHASES, plate_bottom
    from dynamic_kick.kinematics import Kinematics
    controller = KickController(ROBOT.config, Kinematics(ROBOT.config, ROBOT.urdf_xml))
    clearance = controller.engine.params.ground_clearance
    planned = 0
    places = [(ahead, aside, speed) for ahead in (1.0625, 1.25) for aside in (-0.5, 0.0, 0.5) for speed in (0.5,)]
    for ahead, aside, speed in places:
        goal = KickGoal(*GoalPlaces.of(ROBOT.config).goal(ahead, aside, deg, speed))
        try:
            plan = controller.plan_kick(goal, Sensors(t=0.0, joints=dict(ROBOT.config.standing_joints)))
        except GoalUnreachable:
            continue
        planned += 1
        feet = np.array([s.flying_foot for s in plan.samples() if s.phase in RISKY_PHASES])
        assert plate_bottom(feet, ROBOT.config, plan.kicking_foot).min() >= clearance - 1e-9, (ahead, aside, speed, deg)
    assert planned >= 1
