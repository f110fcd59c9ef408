"""Checks every robot of the package passes in simulation (the robots' own test modules call them)."""
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from dynamic_kick.geometry import pose_matrix
from dynamic_kick.robot_config import PACKAGE_ROOT


class StandingKinematics:
    """A stand-in kinematics for the controller: the soles where the standing robot (a RobotConfig) has
    them, the CoM just above base_link, whatever the joints."""

    def __init__(self, config):
        self.half, self.height = config.foot_distance / 2, config.trunk_height

    def soles_in_base(self, joints):
        return (pose_matrix([0, self.half, -self.height, 0, 0, 0]),
                pose_matrix([0, -self.half, -self.height, 0, 0, 0]))

    def sole_in_base(self, side, joints):
        return self.soles_in_base(joints)[0 if side == "left" else 1]

    def com_in_support(self, support, joints, sole=None):
        return np.array([0.0, -self.half if support == "left" else self.half, 1.07 * self.height])


def assert_stands_with_its_weight_on_the_feet(sim, config, mass):
    """Standing 3 s after a reset: both feet carry the robot's weight (within 2 %), each foot's centre of
    pressure inside its sole, the torso within 3 deg of upright."""
    from dynamic_kick.sim import GRAVITY
    sim.reset()
    loads, tilt = [], 0.0
    for k in range(int(round(3.0 / sim.time_step))):
        sim.step()
        if sim.time > 1.0 and k % 10 == 0:
            left, right = sim.foot_pressure()
            loads.append(sum(left) + sum(right))
            tilt = max(tilt, sim.torso_tilt())
            for side in ("left", "right"):
                cop = sim.cop(side)
                assert cop is not None, "the %s foot carries no load" % side
                assert abs(cop[0]) <= config.sole_length / 2 and abs(cop[1]) <= config.sole_width / 2
    mg = mass * GRAVITY
    assert np.all(np.abs(np.array(loads) - mg) < 0.02 * mg), (min(loads), max(loads), mg)
    assert tilt < math.radians(3)


def assert_masses_agree(sim, config, urdf_xml, mass):
    """The URDF, pybullet and the IK library's CoM model count the same mass; returns the Kinematics."""
    import pytest
    from dynamic_kick.kinematics import Kinematics
    kin = Kinematics(config, urdf_xml)
    assert sim.total_mass() == pytest.approx(mass, rel=1e-6)
    assert kin.total_mass() == pytest.approx(mass, rel=1e-9)
    return kin


def in_process(robot, kin):
    """The engine as the controller builds it in-process, and the standing robot's soles and CoM bias."""
    from dynamic_kick.engine import KickEngine
    e = KickEngine(robot, reachability=kin.check, com_model=kin.com_for_poses, servos=kin)
    joints = dict(robot.standing_joints)
    left, right = kin.soles_in_base(joints)
    bias = kin.com_in_support("left", joints)[:2] - np.linalg.inv(left)[:2, 3]
    return e, left, right, bias


def assert_kicked_as_asked(result, goal):
    """A simulated kick (evaluation.Worker.run's result) did what was asked: kicked, the ball hit, the
    robot up (torso within 20 deg), the ball within 15 deg and 20 % of the goal's direction and speed,
    the legs never touching."""
    r = result
    assert r["status"] == "kicked", r["reason"]
    assert r["ball_hit"] and not r["fell"] and r["max_tilt"] < 20.0
    assert r["direction_error"] <= 15.0, r["direction_error"]
    assert abs(r["ball_speed"] / goal[3] - 1.0) <= 0.2, r["ball_speed"]
    assert r["leg_contacts"] == 0, r["leg_contact_links"]


def assert_outcome_as_asked(o, goal):
    """A simulated kick (sim_kick.run_kick's KickOutcome) of a KickGoal did what was asked: kicked, the
    ball hit, the robot up, the legs never touching, the ball within 15 deg and 20 % of the goal's
    direction and speed."""
    assert o.status == "kicked" and not o.fell and o.ball_hit, (o.status, o.reason, o.fell)
    assert o.leg_contacts == 0
    assert o.direction_error <= 15.0
    assert abs(o.ball_speed / goal.kick_speed - 1.0) <= 0.2, (o.ball_speed, goal.kick_speed)


def assert_generator_output_is_committed(generator):
    """urdf/<generator> --check: the committed URDF is the generator's output."""
    r = subprocess.run([sys.executable, os.path.join(PACKAGE_ROOT, "urdf", generator), "--check"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr


def assert_check_urdf_passes(urdf, root):
    """ROS's check_urdf parses the URDF and finds its root link."""
    r = subprocess.run(["check_urdf", urdf], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "Successfully Parsed XML" in r.stdout
    assert "root Link: %s" % root in r.stdout


def sim_fixture(urdf, config):
    """A module-scoped pytest fixture: the robot's simulation (IMU noise off), closed after the module."""
    @pytest.fixture(scope="module")
    def sim():
        pytest.importorskip("pybullet")
        from dynamic_kick.sim import KidSim
        s = KidSim(urdf, robot=config, imu_noise=False)
        yield s
        s.close()
    return sim
