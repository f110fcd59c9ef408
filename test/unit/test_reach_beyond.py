"""reach.LegReach.beyond: the hip-to-ankle distance beyond which no joint angles put the flying sole within
the IK's tolerances. The search skips robot-model calls whose answer it fixes (kick_families: a family's
remaining trunks once one failed), so it must be a bound: a flying sole
whose ankle lies a little beyond it, in any direction from the hip and any orientation near the standing
one, is out of reach for the IK, on each robot of urdf/ and on unseen humanoids
(urdf/gen_random_humanoid.py); and it must be near
the leg's real reach (a sole just inside the knee's span is reached somewhere), or it would skip nothing."""
import os

import numpy as np
import pytest

from dynamic_kick.geometry import inverse, pose_matrix
from dynamic_kick.kinematics import Kinematics
from dynamic_kick.reach import LegReach
from dynamic_kick.robot_config import load_robot_yaml

URDF = os.path.join(os.path.dirname(__file__), "..", "..", "urdf")
ROBOTS = [None, "teen_humanoid", "cad_humanoid", "small_humanoid"]


def robot_of(name):
    if name is None:
        from dynamic_kick.robot_config import DEFAULT_URDF, DEFAULT_YAML
        urdf, yaml = DEFAULT_URDF, DEFAULT_YAML
    else:
        urdf, yaml = os.path.join(URDF, name + ".urdf"), os.path.join(URDF, name + ".yaml")
    robot = load_robot_yaml(yaml)
    with open(urdf) as f:
        return robot, Kinematics(robot, f.read())


def soles_at(reach, kinematics, robot, distance, rng, count=40):
    """(trunk, flying soles) in the left sole's frame: the right ankle `distance` from the right hip in
    random directions below the hip, each sole turned a little from its standing orientation."""
    left, right = kinematics.soles_in_base(dict(robot.standing_joints))
    trunk = inverse(left)
    hip = trunk[:3, :3] @ reach.hip["right"] + trunk[:3, 3]
    standing = trunk @ right
    feet = []
    for _ in range(count):
        u = rng.normal(size=3)
        u[2] = -abs(u[2]) - 0.5
        u /= np.linalg.norm(u)
        turn = pose_matrix(np.concatenate([[0, 0, 0], rng.uniform(-0.3, 0.3, 3)]))
        R = standing[:3, :3] @ turn[:3, :3]
        sole = np.eye(4)
        sole[:3, :3] = R
        sole[:3, 3] = hip + distance * u - R @ reach.ankle["right"]
        feet.append(sole)
    return trunk, feet


@pytest.mark.parametrize("name", ROBOTS)
def test_no_sole_beyond_the_bound_is_reached(name):
    robot, kinematics = robot_of(name)
    reach = LegReach.from_kinematics(kinematics, robot)
    assert np.isfinite(reach.beyond)
    assert reach.span_max < reach.beyond < reach.span_max + 0.02     # near the leg's span, not vacuous
    rng = np.random.default_rng(7)
    trunk, feet = soles_at(reach, kinematics, robot, reach.beyond + 1e-4, rng)
    for sole in feet:
        check = kinematics.validate_poses("left", trunk[None], sole[None], "kick", None)
        assert not check.ok and check.kind == "ik", (name, check.reason)


@pytest.mark.parametrize("name", ROBOTS)
def test_a_sole_inside_the_span_is_reached(name):
    robot, kinematics = robot_of(name)
    reach = LegReach.from_kinematics(kinematics, robot)
    rng = np.random.default_rng(11)
    trunk, feet = soles_at(reach, kinematics, robot, reach.span_max - 0.01, rng)
    reached = sum(kinematics.validate_poses("left", trunk[None], sole[None], "kick", None).ok for sole in feet)
    assert reached > 0, name


@pytest.mark.parametrize("seed", [3, 17, 29])
def test_the_bound_holds_on_unseen_humanoids(seed, tmp_path):
    import sys

    import yaml

    from dynamic_kick.robot_config import PACKAGE_ROOT, load_robot_config
    from dynamic_kick.robot_yaml import make_robot_yaml_file
    sys.path.insert(0, os.path.join(PACKAGE_ROOT, "urdf"))
    import gen_random_humanoid
    urdf, _draw = gen_random_humanoid.build(seed, os.path.join(str(tmp_path), "meshes_%d" % seed))
    path = os.path.join(str(tmp_path), "random_%d.urdf" % seed)
    with open(path, "w") as fh:
        fh.write(urdf.xml("gen_random_humanoid.py, seed %d" % seed, "test"))
    robot = load_robot_config(yaml.safe_load(make_robot_yaml_file(path, check_ball_speed=False)))
    with open(path) as f:
        kinematics = Kinematics(robot, f.read())
    reach = LegReach.from_kinematics(kinematics, robot)
    assert np.isfinite(reach.beyond) and reach.span_max < reach.beyond < reach.span_max + 0.02
    trunk, feet = soles_at(reach, kinematics, robot, reach.beyond + 1e-4, np.random.default_rng(seed))
    for sole in feet:
        check = kinematics.validate_poses("left", trunk[None], sole[None], "kick", None)
        assert not check.ok and check.kind == "ik", (seed, check.reason)
