"""make_robot_yaml (dynamic_kick.robot_yaml) on both URDFs: the kid humanoid's generated YAML is close
to its hand-tuned one, the small humanoid's YAML is the generator's output, the standing pose stands,
and URDFs without what a YAML needs give errors naming it."""
import math
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import yaml

from dynamic_kick.kick_params import KickParams
from dynamic_kick.robot_config import PACKAGE_ROOT, load_robot_config, load_robot_yaml
from dynamic_kick.robot_yaml import RobotYamlError, known_kick_keys, make_robot_yaml, robot_facts
from dynamic_kick.stabilizer import StabilizerParams

URDF_DIR = os.path.join(PACKAGE_ROOT, "urdf")
KID_URDF = os.path.join(URDF_DIR, "kid_humanoid.urdf")
KID_YAML = os.path.join(URDF_DIR, "kid_humanoid.yaml")
SMALL_URDF = os.path.join(URDF_DIR, "small_humanoid.urdf")
SMALL_YAML = os.path.join(URDF_DIR, "small_humanoid.yaml")


def read(path):
    with open(path) as f:
        return f.read()


@pytest.fixture(scope="module")
def kid_generated():
    return yaml.safe_load(make_robot_yaml(read(KID_URDF), urdf_name="kid_humanoid.urdf"))


@pytest.fixture(scope="module")
def small_generated_text():
    return make_robot_yaml(read(SMALL_URDF), urdf_name="small_humanoid.urdf")


# ------------------------------------------------------------------------------------ the kid humanoid
def test_kid_frames_legs_and_sole_are_its_yaml(kid_generated):
    g, ref = kid_generated, yaml.safe_load(read(KID_YAML))
    for key in ("base_link", "base_footprint", "imu"):
        assert g["frames"][key] == ref["frames"][key]
    for side in ("left", "right"):
        for key in ("sole", "toe", "joints", "cleats"):
            assert g["legs"][side][key] == ref["legs"][side][key], (side, key)
    for key in ("length", "width", "height", "cleat_x", "cleat_y"):
        assert g["sole"][key] == pytest.approx(ref["sole"][key], abs=1e-4), key


def test_kid_standing_pose_is_close_to_its_yaml(kid_generated):
    g, ref = kid_generated["standing"], yaml.safe_load(read(KID_YAML))["standing"]
    assert g["trunk_height"] == pytest.approx(ref["trunk_height"], abs=0.005)
    assert g["foot_distance"] == pytest.approx(ref["foot_distance"], abs=0.005)
    robot = load_robot_yaml(KID_YAML)
    for name in robot.leg_joints:       # the arms are not the maker's business
        assert g["joints"].get(name, 0.0) == pytest.approx(ref["joints"].get(name, 0.0), abs=0.01), name


def _close(got, want, key):
    if isinstance(want, bool) or isinstance(want, str):
        assert got == want, key
    elif isinstance(want, (list, tuple)):
        assert len(got) == len(want), key
        for a, b in zip(got, want):
            _close(a, b, key)
    else:   # 6 % or 3 mm (or 0.003 of a small gain): the rules give the hand-tuned values back
        assert got == pytest.approx(want, rel=0.06, abs=0.003), "kick.%s: generated %r, kid YAML %r" % (key, got, want)


def test_kid_kick_defaults_are_close_to_its_yaml(kid_generated):
    g, ref = kid_generated["kick"], yaml.safe_load(read(KID_YAML))["kick"]
    missing = [k for k in ref if k not in g]
    assert not missing, "the maker writes no %s" % missing
    for key, want in ref.items():
        _close(g[key], want, key)
    # what the kid's YAML leaves to the code's defaults: close to those
    defaults = {**vars(KickParams()), **vars(StabilizerParams())}
    for key in set(g) - set(ref):
        if key in defaults:
            _close(g[key], defaults[key], key)


# ------------------------------------------------------------------------------------ the small humanoid
def test_small_yaml_is_the_generators_output(small_generated_text):
    assert read(SMALL_YAML) == small_generated_text, \
        "urdf/small_humanoid.yaml differs from `make_robot_yaml urdf/small_humanoid.urdf`: regenerate it"


def test_small_robot_found_from_the_urdf(small_generated_text):
    g = yaml.safe_load(small_generated_text)
    assert g["frames"]["base_link"] == "base_link"
    assert g["frames"]["imu"] == "body_imu"
    assert g["frames"]["torso"] == "base_link"        # the root carries the trunk's mass
    assert g["legs"]["left"]["joints"] == ["l_hip_yaw", "l_hip_roll", "l_hip_pitch", "l_knee", "l_ank_pitch",
                                           "l_ank_roll"]
    assert g["legs"]["right"]["sole"] == "r_foot_contact"
    for side in ("left", "right"):
        assert "toe" not in g["legs"][side] and "cleats" not in g["legs"][side]   # none in the URDF
    assert g["sole"]["length"] == pytest.approx(0.12) and g["sole"]["width"] == pytest.approx(0.066)
    # no sensor frames: a rectangle inside the sole
    assert 0 < g["sole"]["cleat_x"] < g["sole"]["length"] / 2 and 0 < g["sole"]["cleat_y"] < g["sole"]["width"] / 2
    assert "NOTE" not in small_generated_text


def test_every_value_is_commented(small_generated_text):
    kick = small_generated_text.split("\nkick:\n")[1]
    for line in kick.splitlines():
        key = line.split(":")[0].strip()
        if re.match(r"cop_[xy]_[id]$", key) or key == "use_imu":
            continue        # the PID's other gains follow the commented p line
        assert "#" in line, line


def _urdf_mass(xml):
    return sum(float(m.get("value")) for m in ET.fromstring(xml).iter("mass"))


@pytest.mark.parametrize("urdf, robot_yaml", [(KID_URDF, None), (SMALL_URDF, SMALL_YAML)])
def test_generated_standing_pose_stands_on_the_soles(urdf, robot_yaml, kid_generated):
    """The IK's standing pose: both soles flat at +-stance/2, base_link trunk_height above them; the IK
    library's mass is the URDF's (a base_link with mass included)."""
    from dynamic_kick.kinematics import Kinematics
    data = kid_generated if robot_yaml is None else yaml.safe_load(read(robot_yaml))
    robot = load_robot_config(data)
    kin = Kinematics(robot, read(urdf))
    left, right = kin.soles_in_base(robot.standing_joints)
    for sole, sy in ((left, 1), (right, -1)):
        assert sole[:3, 3] == pytest.approx([0.0, sy * robot.foot_distance / 2, -robot.trunk_height], abs=1e-3)
        assert np.allclose(sole[:3, :3], np.eye(3), atol=1e-2)
    assert kin.total_mass() == pytest.approx(_urdf_mass(read(urdf)), rel=1e-9)


def test_generated_kick_keys_are_parameters_within_the_cfg_ranges(small_generated_text, kid_generated):
    cfg = pytest.importorskip("dynamic_kick.cfg.DynamicKickConfig")
    for g in (yaml.safe_load(small_generated_text)["kick"], kid_generated["kick"]):
        for key, value in g.items():
            assert key in known_kick_keys() | set(cfg.min), key
            if key == "kickable_x" and "kickable_x_min" in cfg.min:   # a pair in the YAML, two in the cfg
                assert cfg.min["kickable_x_min"] <= value[0] <= cfg.max["kickable_x_min"]
                assert cfg.min["kickable_x_max"] <= value[1] <= cfg.max["kickable_x_max"]
            low, high = cfg.min.get(key), cfg.max.get(key)
            if isinstance(low, (int, float)) and not isinstance(low, bool):
                assert low <= value <= high, "kick.%s = %r outside %r..%r of cfg/DynamicKick.cfg" % (key, value, low, high)


def test_sole_frames_named_on_the_command_line_give_the_same_yaml(small_generated_text):
    named = make_robot_yaml(read(SMALL_URDF), urdf_name="small_humanoid.urdf", base_link="base_link",
                            left_sole="l_foot_contact", right_sole="r_foot_contact")
    strip = lambda t: [re.sub(r"\s*#.*", "", l) for l in t.splitlines() if not l.startswith("#")]
    assert strip(named) == strip(small_generated_text)


# ------------------------------------------------------------------------------------ clear errors
def _without(xml, joints=(), links=()):
    """The URDF with these joints and links (and everything below them) removed."""
    root = ET.fromstring(xml)
    drop_links = set(links)
    children = {}
    for j in root.findall("joint"):
        children.setdefault(j.find("parent").get("link"), []).append(j)
    todo = [j.find("child").get("link") for j in root.findall("joint") if j.get("name") in joints] + list(links)
    while todo:
        link = todo.pop()
        drop_links.add(link)
        todo += [j.find("child").get("link") for j in children.get(link, [])]
    for j in root.findall("joint"):
        if j.get("name") in joints or j.find("child").get("link") in drop_links:
            root.remove(j)
    for l in root.findall("link"):
        if l.get("name") in drop_links:
            root.remove(l)
    return ET.tostring(root, encoding="unicode")


def test_urdf_without_legs_names_what_is_missing():
    xml = _without(read(KID_URDF), joints=("LHipYaw", "RHipYaw"))
    with pytest.raises(RobotYamlError) as e:
        make_robot_yaml(xml)
    msg = str(e.value)
    assert "no two legs" in msg and "no chain of six movable joints" in msg
    assert "longest chain has 3 movable joints" in msg      # the arms
    assert "--left-sole" in msg


def test_urdf_with_one_leg_names_the_leg_it_found():
    with pytest.raises(RobotYamlError) as e:
        make_robot_yaml(_without(read(SMALL_URDF), joints=("r_hip_yaw",)))
    assert "one chain of six movable joints, to l_ank_roll_link" in str(e.value)


def test_foot_without_a_sole_frame_names_the_option():
    with pytest.raises(RobotYamlError) as e:
        make_robot_yaml(_without(read(SMALL_URDF), joints=("l_foot_contact_joint",)))
    msg = str(e.value)
    assert "no frame at the bottom of the left foot" in msg and "--left-sole" in msg


def test_foot_without_a_collision_box_says_so():
    root = ET.fromstring(read(SMALL_URDF))
    foot = next(l for l in root.iter("link") if l.get("name") == "r_ank_roll_link")
    for c in foot.findall("collision"):
        foot.remove(c)
    with pytest.raises(RobotYamlError) as e:
        make_robot_yaml(ET.tostring(root, encoding="unicode"))
    assert "right foot" in str(e.value) and "collision" in str(e.value)


def test_unknown_sole_name_is_an_error():
    with pytest.raises(RobotYamlError, match="no link 'l_sole'"):
        robot_facts(read(SMALL_URDF), left_sole="l_sole", right_sole="r_foot_contact")


def test_the_script(tmp_path):
    script = os.path.join(PACKAGE_ROOT, "scripts", "make_robot_yaml")
    # (its max_kick_speed checked by simulated kicks: tens of seconds)
    r = subprocess.run([sys.executable, script, SMALL_URDF], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert yaml.safe_load(r.stdout)["legs"]["left"]["sole"] == "l_foot_contact"
    bad = tmp_path / "no_legs.urdf"
    bad.write_text(_without(read(SMALL_URDF), joints=("l_hip_yaw", "r_hip_yaw")))
    r = subprocess.run([sys.executable, script, str(bad)], capture_output=True, text=True, timeout=60)
    assert r.returncode == 1 and "make_robot_yaml: " in r.stderr and "no two legs" in r.stderr
    assert r.stdout == ""


def test_the_stance_is_between_the_feet_not_their_sole_frames():
    """A sole frame under the ankle of a foot whose box reaches 1 cm outward: the feet's boxes stand
    where they stand on a robot with centred soles; the sole frames 2 cm nearer each other."""
    root = ET.fromstring(read(SMALL_URDF))
    for name, sy in (("l_ank_roll_link", 1), ("r_ank_roll_link", -1)):
        link = next(l for l in root.iter("link") if l.get("name") == name)
        for tag in ("collision", "visual"):
            o = link.find(tag + "/origin")
            x, y, z = (float(v) for v in o.get("xyz").split())
            o.set("xyz", "%g %g %g" % (x, y + sy * 0.01, z))
    shifted = yaml.safe_load(make_robot_yaml(ET.tostring(root, encoding="unicode")))
    plain = yaml.safe_load(make_robot_yaml(read(SMALL_URDF)))
    assert shifted["standing"]["foot_distance"] == pytest.approx(plain["standing"]["foot_distance"] - 0.02, abs=2e-4)
    assert shifted["kick"]["foot_distance"] == shifted["standing"]["foot_distance"]


def test_zero_servo_limits_are_an_error():
    """velocity="0" effort="0", as CAD exporters write them, would give a YAML with every speed 0."""
    root = ET.fromstring(read(SMALL_URDF))
    joints = {j.get("name"): j for j in root.iter("joint")}
    joints["l_hip_yaw"].find("limit").set("velocity", "0")
    joints["r_knee"].find("limit").set("velocity", "0")
    joints["r_knee"].find("limit").set("effort", "0")
    with pytest.raises(RobotYamlError) as e:
        make_robot_yaml(ET.tostring(root, encoding="unicode"))
    assert "leg joints whose <limit> gives 0: l_hip_yaw (velocity), r_knee (velocity, effort)" in str(e.value)
    assert "no-load speed" in str(e.value)


def test_a_base_footprint_root_is_not_the_trunk():
    """A URDF whose root is a base_footprint link on the ground (base_footprint -> base_link, as many
    descriptions have): base_link is where the legs branch off, not the root (trunk_height was 0), and
    the kick's own frame between the soles gets another name than the URDF's link."""
    root = ET.fromstring(read(SMALL_URDF))
    ET.SubElement(root, "link", name="base_footprint")
    joint = ET.SubElement(root, "joint", name="base_footprint_joint", type="fixed")
    ET.SubElement(joint, "parent", link="base_footprint")
    ET.SubElement(joint, "child", link="base_link")
    ET.SubElement(joint, "origin", xyz="0 0 0.2885", rpy="0 0 0")
    made = yaml.safe_load(make_robot_yaml(ET.tostring(root, encoding="unicode")))
    plain = yaml.safe_load(make_robot_yaml(read(SMALL_URDF)))
    assert made["frames"]["base_link"] == "base_link"
    assert made["frames"]["base_footprint"] == "kick_footprint"
    assert made["standing"] == plain["standing"] and made["legs"] == plain["legs"]
    assert made["kick"]["trunk_height"] == plain["kick"]["trunk_height"]


def test_a_foot_plate_in_pieces_is_one_sole():
    """The small humanoid's foot plate as a heel box and a longer toe box (a CAD model's pieces): the sole
    is both, not the larger piece."""
    root = ET.fromstring(read(SMALL_URDF))
    for name in ("l_ank_roll_link", "r_ank_roll_link"):
        link = next(l for l in root.iter("link") if l.get("name") == name)
        c = link.find("collision")
        lx, ly, lz = (float(v) for v in c.find("geometry/box").get("size").split())
        x, y, z = (float(v) for v in c.find("origin").get("xyz").split())
        c.find("geometry/box").set("size", "%g %g %g" % (0.6 * lx, ly, lz))
        c.find("origin").set("xyz", "%g %g %g" % (x + 0.2 * lx, y, z))
        heel = ET.SubElement(link, "collision")
        ET.SubElement(heel, "origin", xyz="%g %g %g" % (x - 0.3 * lx, y, z), rpy="0 0 0")
        ET.SubElement(ET.SubElement(heel, "geometry"), "box", size="%g %g %g" % (0.4 * lx, ly, lz))
    pieces = yaml.safe_load(make_robot_yaml(ET.tostring(root, encoding="unicode")))
    plain = yaml.safe_load(make_robot_yaml(read(SMALL_URDF)))
    assert pieces["sole"] == plain["sole"]


def _kid_with_knee_effort(effort):
    root = ET.fromstring(read(KID_URDF))
    for j in root.iter("joint"):
        if j.get("name") in ("LKnee", "RKnee"):
            j.find("limit").set("effort", str(effort))
    return ET.tostring(root, encoding="unicode")


def test_a_robot_whose_servos_cannot_hold_it_standing_is_refused():
    """Knees of 1.5 N m under the kid's 7.5 kg (gravity puts about 1.9 N m on each in its standing pose on
    both feet): no YAML, an error naming the joint, instead of a YAML that silently falls."""
    with pytest.raises(RobotYamlError) as e:
        make_robot_yaml(_kid_with_knee_effort(1.5))
    assert "cannot stand" in str(e.value) and "Knee" in str(e.value)


def test_a_robot_that_cannot_stand_on_one_foot_is_told_so():
    """Knees of 3 N m hold the kid on both feet (1.9 N m) but not on one (3.9 N m): the YAML's NOTE says so."""
    from dynamic_kick.robot_yaml.standing_torque import standing_verdict
    from dynamic_kick.robot_yaml.urdf_tree import UrdfTree
    xml = _kid_with_knee_effort(3.0)
    joints = yaml.safe_load(read(KID_YAML))["standing"]["joints"]
    error, note = standing_verdict(UrdfTree(xml), robot_facts(xml), joints)
    assert error is None and "cannot stand on one foot" in note and "Knee" in note
    assert standing_verdict(UrdfTree(read(KID_URDF)), robot_facts(read(KID_URDF)), joints) == (None, None)
