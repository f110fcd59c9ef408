"""The pybullet world of KidSim: the field, the robot loaded from its URDF copy, the ball, and the robot's
model as the simulation indexes it (`RobotModel`: joints, their limits, the links of each foot and leg,
the IMU, soles and torso). Built anew at every reset (sim.KidSim), so a run does not depend on the last.
Plain Python + pybullet + numpy."""
import math

import numpy as np
import pybullet

from dynamic_kick.robot_config import GRAVITY
from dynamic_kick.sim_urdf import ROOT_MASS

BALL_RADIUS = 0.07
BALL_MASS = 0.205
# Rolling resistance of the ball on the artificial grass: deceleration ~0.3 m/s^2 (B-Human's model).
# Bullet limits the rolling-friction torque to mu_r * N (mu_r in metres); for a hollow ball
# (I = 2/3 m r^2) rolling without slipping a = mu_r * g / (r * 5/3). The value below is tuned by
# test_sim.py::test_ball_rolling_deceleration.
BALL_ROLLING_DECEL = 0.3
BALL_ROLLING_FRICTION = BALL_ROLLING_DECEL * BALL_RADIUS * (5.0 / 3.0) / GRAVITY
BALL_LATERAL_FRICTION = 0.5
BALL_RESTITUTION = 0.5


class Client:
    """pybullet functions bound to one physics client (cached; cheaper than BulletClient)."""

    def __init__(self, cid):
        self._cid = cid

    def __getattr__(self, name):
        attr = getattr(pybullet, name)
        if callable(attr):
            cid = self._cid

            def bound(*args, _f=attr, **kwargs):
                return _f(*args, physicsClientId=cid, **kwargs)
            attr = bound
        setattr(self, name, attr)
        return attr


def quat_from_yaw(yaw):
    return (0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))


def quat_to_matrix(q):
    return np.array(pybullet.getMatrixFromQuaternion(q)).reshape(3, 3)


def build_world(p, urdf_path, faults, time_step, solver_iterations, ground_friction, root_massless):
    """Empty the client's world and build the field, the robot and the ball in it: (ground, body, ball).
    The faults' ground (friction, a soft contact) and ball deceleration apply."""
    p.resetSimulation()
    p.setGravity(0, 0, -GRAVITY)
    p.setPhysicsEngineParameter(fixedTimeStep=time_step, numSubSteps=0, numSolverIterations=solver_iterations,
                                deterministicOverlappingPairs=1)
    # Ground: an infinite plane, drawn as a large green slab.
    col = p.createCollisionShape(pybullet.GEOM_PLANE)
    vis = p.createVisualShape(pybullet.GEOM_BOX, halfExtents=[5, 5, 0.0005],
                              visualFramePosition=[0, 0, -0.0005], rgbaColor=[0.2, 0.55, 0.2, 1])
    ground = p.createMultiBody(0, col, vis)
    friction = faults.ground_friction or ground_friction
    params = dict(lateralFriction=friction, restitution=0.0)
    if faults.ground_stiffness > 0:      # artificial grass gives: a soft contact
        params.update(contactStiffness=faults.ground_stiffness, contactDamping=faults.ground_damping)
    p.changeDynamics(ground, -1, **params)
    # Robot.
    flags = (pybullet.URDF_USE_INERTIA_FROM_FILE | pybullet.URDF_USE_SELF_COLLISION
             | pybullet.URDF_USE_SELF_COLLISION_EXCLUDE_PARENT)
    body = p.loadURDF(urdf_path, [0, 0, 1], flags=flags)
    if root_massless:
        p.changeDynamics(body, -1, mass=ROOT_MASS, localInertiaDiagonal=[1e-7] * 3)
    p.changeDynamics(body, -1, linearDamping=0.0, angularDamping=0.0)
    # Ball: a hollow sphere.
    bcol = p.createCollisionShape(pybullet.GEOM_SPHERE, radius=BALL_RADIUS)
    bvis = p.createVisualShape(pybullet.GEOM_SPHERE, radius=BALL_RADIUS, rgbaColor=[1, 0.45, 0.05, 1])
    ball = p.createMultiBody(BALL_MASS, bcol, bvis, [1, 0, BALL_RADIUS])
    inertia = 2.0 / 3.0 * BALL_MASS * BALL_RADIUS ** 2
    # Bullet combines rolling friction as ball.rolling * ground.lateral: divide the ground out.
    rolling = BALL_ROLLING_FRICTION * (faults.ball_deceleration / BALL_ROLLING_DECEL
                                       if faults.ball_deceleration else 1.0)
    p.changeDynamics(ball, -1, localInertiaDiagonal=[inertia] * 3, rollingFriction=rolling / max(friction, 1e-6),
                     spinningFriction=0.001, lateralFriction=BALL_LATERAL_FRICTION,
                     restitution=BALL_RESTITUTION, linearDamping=0.0, angularDamping=0.0)
    return ground, body, ball


def _subtree(parent, root):
    links, grew = {root}, True
    while grew:
        grew = False
        for child, par in parent.items():
            if par in links and child not in links:
                links.add(child)
                grew = True
    return links


class RobotModel:
    """The loaded robot as the simulation indexes it (one per world; built whole, then assigned, so a
    reader on another thread — sim_node's goal subscriber — sees one world's tables or the other's).

    joint_names, joint_idx: the revolute joints in URDF order; limits (name -> (lower, upper)), effort,
    velocity_limit: the URDF's; link_index: link name -> pybullet index (the root -1), link_name the
    reverse; foot_of_link: every link below a leg's last joint (the ankle roll) -> 0 left, 1 right
    (whichever touches the ground loads that foot's pressure sensors); leg_links: side -> the links from
    the hip down; imu_idx, torso_idx, sole_idx (side -> index; imu_offset, sole_offset: the frame in
    that link where it was merged into it, else None); cleat_xy: side -> the YAML's sensor positions."""

    def __init__(self, p, body, cfg, torso_link, merged=None):
        names, idx, limits, effort, vlim = [], [], {}, {}, {}
        info = p.getDynamicsInfo(body, -1)
        self._inertial_in_root = (tuple(info[3]), tuple(info[4]))      # pybullet's base in the root link
        self._root_from_inertial = p.invertTransform(*self._inertial_in_root)
        link_index = {p.getBodyInfo(body)[0].decode(): -1}
        for i in range(p.getNumJoints(body)):
            info = p.getJointInfo(body, i)
            link_index[info[12].decode()] = i
            if info[2] == pybullet.JOINT_REVOLUTE:
                name = info[1].decode()
                names.append(name)
                idx.append(i)
                limits[name] = (info[8], info[9])
                effort[name] = info[10]
                vlim[name] = info[11]
        self.joint_names, self.joint_idx, self.link_index = names, idx, link_index
        self.limits, self.effort, self.velocity_limit = limits, effort, vlim
        self.name_to_idx = dict(zip(names, idx))
        parent = {i: p.getJointInfo(body, i)[16] for i in range(p.getNumJoints(body))}
        self.foot_of_link = {}
        for foot, side in enumerate(("left", "right")):
            for i in _subtree(parent, self.name_to_idx[cfg.legs[side].joints[-1]]):
                self.foot_of_link[i] = foot
        # frames merged into another link (sim_urdf.merge_fixed_links): name -> (that link's index, the
        # frame's position and quaternion in it)
        self.frames = {}
        for name, (carrier, T) in (merged or {}).items():
            self.frames[name] = (link_index[carrier], tuple(T[:3, 3].tolist()), matrix_to_quat(T[:3, :3]))
        self.imu_idx, self.imu_offset = self.carrier(cfg.imu_frame)
        self.torso_idx = link_index.get(torso_link, -1)
        self.sole_idx, self.sole_offset = {}, {}
        for side in ("left", "right"):
            self.sole_idx[side], self.sole_offset[side] = self.carrier(cfg.legs[side].sole)
        self.cleat_xy = {side: np.array(cfg.cleat_positions(side)) for side in ("left", "right")}
        # the sensors' rectangle's centre (the plate's) in each sole frame, once: the pressure runs every tick
        self.plate_centre = {side: tuple(cfg.plate(side).centre.tolist()) for side in ("left", "right")}
        self.link_name = {v: k for k, v in link_index.items()}
        self.leg_links = {side: _subtree(parent, self.name_to_idx[cfg.legs[side].joints[0]])
                          for side in ("left", "right")}
        for i in range(p.getNumJoints(body)):
            # point contacts of small cleats have no torsional friction: without anchors the standing
            # robot slowly spins in place
            p.changeDynamics(body, i, frictionAnchor=1)

    def root_pose(self, p, body):
        """(position, quaternion) of the URDF's root link frame in the world: pybullet's base is the root's
        inertial frame (its centre of mass, turned to the principal axes of a tensor with off-diagonal
        terms), not the link frame."""
        pos, q = p.getBasePositionAndOrientation(body)
        return p.multiplyTransforms(pos, q, *self._root_from_inertial)

    def reset_root(self, p, body, position, orientation):
        """Put the URDF's root link frame at (position, quaternion) in the world."""
        p.resetBasePositionAndOrientation(body, *p.multiplyTransforms(position, orientation, *self._inertial_in_root))

    def root_velocity(self, p, body):
        """(linear velocity of the root link frame's origin, angular velocity) in the world."""
        (vx, vy, vz), w = p.getBaseVelocity(body)
        com = p.getBasePositionAndOrientation(body)[0]
        r = np.array(self.root_pose(p, body)[0]) - np.array(com)
        return tuple((np.array([vx, vy, vz]) + np.cross(w, r)).tolist()), tuple(w)

    def carrier(self, name):
        """(the index of the link whose state gives frame `name`, the frame's (position, quaternion) in
        it, or None where the frame is that link's own)."""
        if name in self.frames:
            i, pos, quat = self.frames[name]
            return i, (pos, quat)
        return self.link_index[name], None


def matrix_to_quat(R):
    """A rotation matrix's quaternion (x, y, z, w)."""
    w = 0.5 * math.sqrt(max(0.0, 1.0 + R[0, 0] + R[1, 1] + R[2, 2]))
    x = 0.5 * math.copysign(math.sqrt(max(0.0, 1.0 + R[0, 0] - R[1, 1] - R[2, 2])), R[2, 1] - R[1, 2])
    y = 0.5 * math.copysign(math.sqrt(max(0.0, 1.0 - R[0, 0] + R[1, 1] - R[2, 2])), R[0, 2] - R[2, 0])
    z = 0.5 * math.copysign(math.sqrt(max(0.0, 1.0 - R[0, 0] - R[1, 1] + R[2, 2])), R[1, 0] - R[0, 1])
    return (float(x), float(y), float(z), float(w))


def exclude_standing_contacts(p, body, link_name):
    """Pairs of links in contact in the standing pose collide by construction (a hip bracket inside its
    thigh): they are excluded, as the IK library's self-collision check excludes them. Returns their
    names."""
    excluded = []
    for a, b in sorted({(min(c[3], c[4]), max(c[3], c[4])) for c in p.getClosestPoints(body, body, 0.0)}):
        if a != b:
            p.setCollisionFilterPair(body, body, a, b, 0)
            excluded.append((link_name.get(a, str(a)), link_name.get(b, str(b))))
    return excluded
