"""pybullet's base is the root link's inertial frame (its centre of mass, turned to the principal axes when
the tensor has products of inertia, as a CAD exporter writes them), not the URDF's root frame: the
simulation must place, read and tilt-check base_link, not that frame. On the small humanoid (its root
base_link carries the trunk's mass off its origin) with products of inertia added to that tensor."""
import math
import os
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from dynamic_kick.robot_config import PACKAGE_ROOT, load_robot_yaml

SMALL_URDF = os.path.join(PACKAGE_ROOT, "urdf", "small_humanoid.urdf")
SMALL = load_robot_yaml(os.path.join(PACKAGE_ROOT, "urdf", "small_humanoid.yaml"))


def with_products_of_inertia(path, out):
    tree = ET.parse(path)
    root_link = next(l for l in tree.getroot().iter("link") if l.get("name") == SMALL.base_link)
    inertia = root_link.find("inertial/inertia")
    ixx, izz = float(inertia.get("ixx")), float(inertia.get("izz"))
    inertia.set("ixz", "%.6g" % (0.4 * math.sqrt(ixx * izz)))      # principal axes turned some 20 deg
    inertia.set("ixy", "%.6g" % (0.1 * ixx))
    tree.write(str(out))
    return str(out)


@pytest.mark.parametrize("products", [False, True])
def test_base_link_stands_where_the_yaml_puts_it(tmp_path, products):
    from dynamic_kick.sim import KidSim
    path = with_products_of_inertia(SMALL_URDF, tmp_path / "small.urdf") if products else SMALL_URDF
    sim = KidSim(path, robot=SMALL, imu_noise=False)
    sim.reset()
    (pos, q), _velocity = sim.robot_state()
    soles = [np.array(sim.link_pose(SMALL.legs[s].sole)[0]) for s in ("left", "right")]
    assert np.allclose(q, (0, 0, 0, 1), atol=1e-6)
    assert np.allclose(pos, 0.5 * (soles[0] + soles[1]) + np.array([0, 0, SMALL.trunk_height]), atol=1e-4)
    for _ in range(int(1.0 / sim.time_step)):
        sim.step()
    assert sim.torso_tilt() < math.radians(3)
    (_pos, _q), (linear, angular) = sim.robot_state()
    assert np.linalg.norm(linear) < 0.02 and np.linalg.norm(angular) < 0.1


def test_a_robot_without_an_imu_link_reads_base_link():
    """make_robot_yaml names base_link as the IMU where the URDF has no IMU link."""
    import copy
    from dynamic_kick.sim import KidSim
    robot = copy.deepcopy(SMALL)
    robot.imu_frame = robot.base_link
    sim = KidSim(SMALL_URDF, robot=robot, imu_noise=False)
    sim.reset()
    for _ in range(50):
        sim.step()
    q, gyro, acc = sim.imu()
    assert np.allclose(q, sim.robot_state()[0][1], atol=1e-9)
    assert np.linalg.norm(gyro) < 0.5 and acc[2] == pytest.approx(9.81, abs=0.5)
