"""The generated kid_humanoid.urdf: parses, physically consistent inertias, mass, joints, cleats."""
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from dynamic_kick.robot_config import DEFAULT_URDF, load_robot_yaml
import robot_checks

ROOT = ET.parse(DEFAULT_URDF).getroot()
LINKS = {l.get("name"): l for l in ROOT.iter("link")}
JOINTS = {j.get("name"): j for j in ROOT.iter("joint")}


def test_generator_output_is_committed():
    robot_checks.assert_generator_output_is_committed("gen_urdf.py")


def test_check_urdf_passes():
    robot_checks.assert_check_urdf_passes(DEFAULT_URDF, "base_link")


def _inertia(link):
    i = link.find("inertial/inertia")
    g = lambda k: float(i.get(k))
    return np.array([[g("ixx"), g("ixy"), g("ixz")], [g("ixy"), g("iyy"), g("iyz")],
                     [g("ixz"), g("iyz"), g("izz")]])


def test_inertials():
    assert LINKS["base_link"].find("inertial") is None, "the root must be massless for kdl_parser"
    for name, link in LINKS.items():
        if name == "base_link":
            continue
        assert link.find("inertial") is not None, "%s has no <inertial> (pybullet would make it 1 kg)" % name
        m = float(link.find("inertial/mass").get("value"))
        assert m > 0, name
        eig = np.linalg.eigvalsh(_inertia(link))
        assert eig.min() > 0, "%s inertia not positive definite" % name
        a, b, c = eig
        assert a + b >= c * (1 - 1e-9), "%s violates the triangle inequality" % name


def urdf_mass():
    return sum(float(l.find("inertial/mass").get("value")) for l in LINKS.values()
               if l.find("inertial") is not None)


def test_total_mass():
    assert 6.5 <= urdf_mass() <= 8.5


def test_actuated_joints():
    rev = [j for j in JOINTS.values() if j.get("type") == "revolute"]
    assert len(rev) == 20
    robot = load_robot_yaml()
    for name in robot.leg_joints:
        assert name in JOINTS and JOINTS[name].get("type") == "revolute", name
    for j in rev:
        lim = j.find("limit")
        assert float(lim.get("effort")) > 0 and float(lim.get("velocity")) > 0, j.get("name")
        assert float(lim.get("lower")) < float(lim.get("upper"))
    for j in JOINTS.values():
        o = j.find("origin")
        assert o is None or [float(v) for v in o.get("rpy", "0 0 0").split()] == [0, 0, 0]
    for name in robot.standing_joints:
        lim = JOINTS[name].find("limit")
        assert float(lim.get("lower")) <= robot.standing_joints[name] <= float(lim.get("upper"))


def test_cleats_match_yaml():
    robot = load_robot_yaml()
    for side in ("left", "right"):
        leg = robot.legs[side]
        assert leg.sole in LINKS and leg.toe in LINKS
        for cleat, (x, y) in zip(leg.cleats, robot.cleat_positions(side)):
            j = next(j for j in JOINTS.values() if j.find("child").get("link") == cleat)
            assert j.find("parent").get("link") == leg.sole
            xyz = [float(v) for v in j.find("origin").get("xyz").split()]
            assert xyz == pytest.approx([x, y, 0.0], abs=1e-9)
            assert LINKS[cleat].find("collision") is not None


def test_pybullet_mass_and_standing_fk():
    pybullet = pytest.importorskip("pybullet")
    from dynamic_kick.sim import KidSim
    sim = KidSim(imu_noise=False)
    try:
        assert sim.total_mass() == pytest.approx(urdf_mass(), rel=0.01)
        robot = load_robot_yaml()
        (base, _), _ = sim.robot_state()
        soles = [sim.link_pose(robot.legs[s].sole)[0] for s in ("left", "right")]
        for sole in soles:
            assert base[2] - sole[2] == pytest.approx(robot.trunk_height, abs=1e-3)
            assert sole[0] == pytest.approx(base[0], abs=1e-3)  # feet under the hips
        assert soles[0][1] - soles[1][1] == pytest.approx(robot.foot_distance, abs=1e-3)
    finally:
        sim.close()
