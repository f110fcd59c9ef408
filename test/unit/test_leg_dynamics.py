"""The legs' torque against their inertia and gravity, from the URDF (leg_dynamics.py), checked against
pybullet's own rigid-body dynamics of the same URDF (the simulation's model)."""
import os

import numpy as np
import pybullet
import pytest

from dynamic_kick.leg_dynamics import LegDynamics
from dynamic_kick.robot_config import load_robot_yaml

URDF_DIR = os.path.join(os.path.dirname(__file__), "..", "..", "urdf")


@pytest.mark.parametrize("name", ["kid_humanoid", "teen_humanoid", "cad_humanoid"])
def test_inertia_and_gravity_match_pybullet(name):
    robot = load_robot_yaml(os.path.join(URDF_DIR, name + ".yaml"))
    path = os.path.join(URDF_DIR, name + ".urdf")
    dyn = LegDynamics.from_urdf(open(path).read(), robot)
    cid = pybullet.connect(pybullet.DIRECT)
    try:
        body = pybullet.loadURDF(path, useFixedBase=True, flags=pybullet.URDF_USE_INERTIA_FROM_FILE,
                                 physicsClientId=cid)
        n = pybullet.getNumJoints(body, physicsClientId=cid)
        infos = [pybullet.getJointInfo(body, i, physicsClientId=cid) for i in range(n)]
        movable = [i for i in range(n) if infos[i][2] != pybullet.JOINT_FIXED]
        names = [infos[i][1].decode() for i in movable]
        rng = np.random.default_rng(3)
        for side in ("left", "right"):
            index = [names.index(j) for j in robot.legs[side].joints]
            for _ in range(4):
                q = rng.uniform(-0.5, 0.5, 6)
                q[3] = 0.2 + abs(q[3])          # the knee bent forward, as it is in a kick
                pos = [0.0] * len(movable)
                for k, i in enumerate(index):
                    pos[i] = float(q[k])
                M = np.array(pybullet.calculateMassMatrix(body, pos, physicsClientId=cid))
                pybullet.setGravity(0, 0, -9.81, physicsClientId=cid)
                tau_g = np.array(pybullet.calculateInverseDynamics(body, pos, [0.0] * len(pos), [0.0] * len(pos),
                                                                   physicsClientId=cid))
                effort = dyn.efforts[side]
                no_gravity = dyn.accelerations(side, q[None], gravity=(0.0, 0.0, 0.0))[0]
                np.testing.assert_allclose(no_gravity, effort / np.diag(M)[index], rtol=1e-6)
                with_gravity = dyn.accelerations(side, q[None])[0]
                expected = np.maximum(effort - np.abs(tau_g[index]), 0.0) / np.diag(M)[index]
                np.testing.assert_allclose(with_gravity, expected, rtol=1e-6, atol=1e-6)
    finally:
        pybullet.disconnect(cid)


def test_a_stretched_leg_speeds_up_slower_at_the_hip():
    robot = load_robot_yaml(os.path.join(URDF_DIR, "kid_humanoid.yaml"))
    dyn = LegDynamics.from_urdf(open(os.path.join(URDF_DIR, "kid_humanoid.urdf")).read(), robot)
    bent = dyn.accelerations("left", [[0, 0, -1.0, 2.0, -1.0, 0]], gravity=(0.0, 0.0, 0.0))[0]
    straight = dyn.accelerations("left", [[0, 0, -0.2, 0.1, -0.1, 0]], gravity=(0.0, 0.0, 0.0))[0]
    assert straight[2] < bent[2]          # hip pitch: the foot further from the axis
