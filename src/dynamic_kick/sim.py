"""KidSim: a pybullet simulation of the kid-size humanoid, a flat field and a KidSize ball.

Plain Python + pybullet + numpy (no ROS imports); scripts/sim_node wraps it for ROS. Its parts:
sim_world (the field, the robot and the ball, the robot's model as the simulation indexes it),
sim_servos (the joint goals and the servo model), sim_sensors (joint states, foot pressure, IMU),
sim_urdf (the URDF copy pybullet loads), realism (a real robot's faults). This module: the run —
reset, the tick, the true state of robot and ball, pictures.

- The robot pybullet simulates: the URDF's links, those on fixed joints (soles, toes, cleats, IMU,
  camera) merged into their parents (the same masses, inertias and collision shapes in fewer links: a
  cheaper step; their frames from their parents'; `merge_fixed_links`, sim_urdf.merge_fixed_links).
- Servos: pybullet POSITION_CONTROL with force = the URDF effort limit, maxVelocity = the URDF velocity
  limit and Dynamixel-like (compliant, lagging) gains.
- Self-collision always on: every pair of the robot's links collides except parent/child pairs and
  pairs already in contact in the standing pose (computed from the URDF at load, like the IK library's
  rule); `leg_contacts()` lists the contacts between the two legs at this tick.
- Realism (dynamic_kick.realism): "ideal" (none), "robot" (one typical Dynamixel kid-size robot) or
  "randomized" (drawn at every reset from its seed): servo delays, gear play, torque falling with
  speed, softer servos; link masses, centres of mass and joint zeros off the URDF's; pressure cells
  with gain, bias, noise and dead cells; IMU noise and gyro bias; a soft ground with its own friction
  and ball deceleration. `faults` holds the reset's values.
- Deterministic: each reset() rebuilds the pybullet world, so the same command sequence after a reset
  gives the same trajectory; the noise comes from a seeded RNG; nothing depends on wall-clock time.
"""
import math
import os

import numpy as np
import pybullet

from dynamic_kick import realism as faults_model
from dynamic_kick.robot_config import DEFAULT_URDF, GRAVITY, load_robot_yaml  # noqa: F401 (GRAVITY: re-exported)
from dynamic_kick.sim_sensors import ACCEL_NOISE, GYRO_NOISE, ORIENTATION_NOISE, SensorMixin  # noqa: F401
from dynamic_kick.sim_servos import POSITION_GAIN, VELOCITY_GAIN, ServoMixin
from dynamic_kick.sim_urdf import heaviest_link, links_with_mass, massless_root, prepare_urdf
from dynamic_kick.sim_world import (BALL_RADIUS, Client, RobotModel, build_world,  # noqa: F401
                                    exclude_standing_contacts, quat_from_yaw, quat_to_matrix)


class KidSim(SensorMixin, ServoMixin):
    # the links on fixed joints (soles, toes, cleats, IMU, camera) merged into their parents in the URDF
    # copy pybullet loads (sim_urdf.merge_fixed_links): the same masses, inertias and collision shapes
    # in fewer links, a cheaper step; the frames are computed from their parents. The default of
    # KidSim(merge_fixed_links=None); sim_benchmark --links all measures without.
    MERGE_FIXED_LINKS = True

    def __init__(self, urdf_path=DEFAULT_URDF, robot=None, gui=False, time_step=1.0 / 500,
                 ground_friction=1.0, imu_noise=True, seed=0, torso_mass_offset=None,
                 position_gain=POSITION_GAIN, velocity_gain=VELOCITY_GAIN, solver_iterations=20,
                 torso_link=None, realism="ideal", merge_fixed_links=None):
        self.robot_config = robot if robot is not None else load_robot_yaml()
        if not isinstance(realism, (faults_model.FaultRanges, faults_model.FaultSelection)) \
                and realism not in faults_model.LEVELS:
            raise ValueError("realism %r is not one of %s" % (realism, ", ".join(faults_model.LEVELS)))
        self.realism = realism
        self.faults = faults_model.Faults()
        self.time_step = float(time_step)
        self.ground_friction = float(ground_friction)
        self.imu_noise = bool(imu_noise)
        self.seed = int(seed)
        self.position_gain = float(position_gain)
        self.velocity_gain = float(velocity_gain)
        self.solver_iterations = int(solver_iterations)
        # the torso (pushes, the extra mass of the disturbance benchmarks): the YAML's, else the
        # heaviest link
        self.torso_link = torso_link or self.robot_config.torso or heaviest_link(urdf_path)
        self._source_urdf, self._torso_mass_offset = urdf_path, torso_mass_offset
        self._root_massless = massless_root(urdf_path)
        self._massive_links = links_with_mass(urdf_path)
        self.merge_fixed_links = bool(self.MERGE_FIXED_LINKS if merge_fixed_links is None else merge_fixed_links)
        self._tmp_urdf, self._merged = prepare_urdf(urdf_path, self.torso_link, torso_mass_offset,
                                                    merge=self.merge_fixed_links)
        self._urdf_path = self._tmp_urdf
        self._cid = pybullet.connect(pybullet.GUI if gui else pybullet.DIRECT)
        if self._cid < 0:
            raise RuntimeError("could not connect to pybullet")
        self._gui = gui
        self._p = Client(self._cid)
        if gui:
            self._p.configureDebugVisualizer(pybullet.COV_ENABLE_GUI, 0)
        self._steps = 0
        self._resets = 0
        self._build_world()  # joint tables; reset() rebuilds for determinism
        self.reset()

    # ------------------------------------------------------------------ world
    def _build_world(self):
        self.ground, self.body, self.ball = build_world(
            self._p, self._urdf_path, self.faults, self.time_step, self.solver_iterations,
            self.ground_friction, self._root_massless)
        # one world's tables, assigned together: validate_joint_goals may read the limits from another
        # thread (sim_node's subscriber) while reset() rebuilds the world
        model = RobotModel(self._p, self.body, self.robot_config, self.torso_link, self._merged)
        self._model = model
        self.joint_names, self._joint_idx, self.link_index = model.joint_names, model.joint_idx, model.link_index
        self.limits, self.effort, self.velocity_limit = model.limits, model.effort, model.velocity_limit

    def close(self):
        if self._cid is not None and self._cid >= 0:
            try:
                pybullet.disconnect(physicsClientId=self._cid)
            except pybullet.error:
                pass
            self._cid = -1
        for path in {self._tmp_urdf, getattr(self, "_urdf_path", None)}:
            if path and os.path.exists(path):
                os.unlink(path)
        self._tmp_urdf = None

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass

    # ------------------------------------------------------------------ reset
    def reset(self, robot_pose=(0.0, 0.0, 0.0), ball_position=(0.2, 0.0), ball_velocity=(0.0, 0.0),
              seed=None):
        """Robot standing in its default pose with soles flat on the ground, base_footprint (midway
        between the soles, x forward) at robot_pose = (x, y, yaw) in the world; the ball resting on the
        ground at ball_position and rolling with ball_velocity, both in the base_footprint frame."""
        # an explicit seed makes this run's noise (and a randomized robot's faults) that seed's alone
        # (two runs, in-process and over ROS, can be compared); else the stream goes on from the
        # constructor's seed
        run_seed = [self.seed, self._resets + 1] if seed is None else [int(seed)]
        faults = faults_model.faults_for(self.realism, int(np.random.default_rng(run_seed).integers(2 ** 31)),
                                         self._massive_links, self.joint_names)
        if faults != self.faults or self._resets > 0:
            if faults.link_mass or faults.link_com or self.faults.link_mass or self.faults.link_com:
                old_tmp = self._urdf_path
                self._urdf_path, self._merged = prepare_urdf(self._source_urdf, self.torso_link,
                                                             self._torso_mass_offset, faults,
                                                             merge=self.merge_fixed_links)
                if old_tmp != self._tmp_urdf and os.path.exists(old_tmp):
                    os.unlink(old_tmp)
            self.faults = faults
            self._build_world()
        self._resets += 1
        self._faults_ideal = faults.ideal
        self._servo_tables()
        self._rng = np.random.default_rng(run_seed)
        self._command_line = faults_model.DelayLine(faults.command_delay, self.time_step)
        self._state_line = faults_model.DelayLine(faults.state_delay, self.time_step)
        self._targets = {}
        self._noise_step = -1
        self._noise_of_tick()
        p = self._p
        x, y, yaw = (float(v) for v in robot_pose)
        q = quat_from_yaw(yaw)
        self._model.reset_root(p, self.body, [0, 0, 1.0], q)
        p.resetBaseVelocity(self.body, [0, 0, 0], [0, 0, 0])
        standing = self.robot_config.standing_joints
        self._goals = {n: float(standing.get(n, 0.0)) for n in self.joint_names}
        for n, i in zip(self.joint_names, self._joint_idx):
            p.resetJointState(self.body, i, self._goals[n], 0.0)
        # Shift the base so that the soles' midpoint is at (x, y) and the lowest cleat on the ground.
        soles = [np.array(self.link_pose(self.robot_config.legs[side].sole)[0]) for side in ("left", "right")]
        mid = 0.5 * (soles[0] + soles[1])
        zmin = min(sole[2] for sole in soles)     # the sole frames lie on the feet's contact plane
        base = np.array([0, 0, 1.0]) + np.array([x - mid[0], y - mid[1], 0.0002 - zmin])
        self._model.reset_root(p, self.body, base.tolist(), q)
        self._applied = {}
        self._joint_cache_step = None
        self._apply_goals(self._goals)
        self.excluded_pairs = exclude_standing_contacts(p, self.body, self._model.link_name)
        # Ball.
        c, s = math.cos(yaw), math.sin(yaw)
        bx, by = float(ball_position[0]), float(ball_position[1])
        vx, vy = float(ball_velocity[0]), float(ball_velocity[1])
        wx, wy = c * vx - s * vy, s * vx + c * vy
        p.resetBasePositionAndOrientation(self.ball, [x + c * bx - s * by, y + s * bx + c * by,
                                                      BALL_RADIUS], [0, 0, 0, 1])
        # Rolling without slipping: omega = z x v / r.
        p.resetBaseVelocity(self.ball, [wx, wy, 0.0], [-wy / BALL_RADIUS, wx / BALL_RADIUS, 0.0])
        self._push = None
        self._reset_step = self._steps
        self._cache_step = -1
        self._joint_cache_step = None
        orientation, rate, self._imu_vel = self._imu_state()
        self._imu_link = (orientation, rate)
        self._imu_acc = np.zeros(3)

    def push(self, force_xyz, duration):
        """Apply an external force (world frame, N) at the torso's centre of mass for `duration` s."""
        self._push = (list(map(float, force_xyz)), self.time + float(duration))

    # ------------------------------------------------------------------ stepping
    @property
    def time(self):
        return self._steps * self.time_step

    @property
    def steps(self):
        return self._steps

    def step(self):
        p = self._p
        self._servos_before_step()
        if self._push is not None:
            force, until = self._push
            if self.time < until - 1e-9:
                com = p.getLinkState(self.body, self._model.torso_idx)[0] if self._model.torso_idx >= 0 else \
                    p.getBasePositionAndOrientation(self.body)[0]
                p.applyExternalForce(self.body, self._model.torso_idx, force, com, pybullet.WORLD_FRAME)
            else:
                self._push = None
        p.stepSimulation()
        self._steps += 1
        self._noise_of_tick()    # every tick, read or not: the noise is a function of the tick
        orientation, rate, v = self._imu_state()
        self._imu_acc = (v - self._imu_vel) / self.time_step
        self._imu_vel = v
        self._imu_link = (orientation, rate)
        if self.faults.state_delay:
            self._state_line.push(self._joint_state_now())

    # ------------------------------------------------------------------ the true state
    def ball_state(self):
        """(position xyz, velocity xyz) of the ball in the world."""
        pos, _ = self._p.getBasePositionAndOrientation(self.ball)
        vel, _ = self._p.getBaseVelocity(self.ball)
        return tuple(pos), tuple(vel)

    def roll_ball(self, velocity):
        """Set the ball rolling (without slipping) from where it is with velocity (vx, vy) in the
        robot's base_footprint frame."""
        _x, _y, yaw = self.base_footprint()
        c, s = math.cos(yaw), math.sin(yaw)
        wx, wy = c * float(velocity[0]) - s * float(velocity[1]), s * float(velocity[0]) + c * float(velocity[1])
        self._p.resetBaseVelocity(self.ball, [wx, wy, 0.0], [-wy / BALL_RADIUS, wx / BALL_RADIUS, 0.0])

    def robot_state(self):
        """((position, quaternion xyzw), (linear, angular velocity)) of base_link in the world."""
        pos, q = self._model.root_pose(self._p, self.body)
        lin, ang = self._model.root_velocity(self._p, self.body)
        return (tuple(pos), tuple(q)), (tuple(lin), tuple(ang))

    def torso_tilt(self):
        """Angle (rad) between base_link's z axis and the world's z axis."""
        _, (x, y, z, w) = self._model.root_pose(self._p, self.body)
        zz = 1.0 - 2.0 * (x * x + y * y) / (x * x + y * y + z * z + w * w)    # R[2, 2]
        return math.acos(max(-1.0, min(1.0, zz)))

    def link_pose(self, name):
        """(position, quaternion xyzw) of a URDF link frame in the world (a frame merged into its
        parent, merge_fixed_links: from the parent's)."""
        i, offset = self._model.carrier(name)
        if i < 0:
            pose = self._model.root_pose(self._p, self.body)
        else:
            st = self._p.getLinkState(self.body, i, computeForwardKinematics=1)
            pose = (tuple(st[4]), tuple(st[5]))
        if offset is not None:
            pose = self._p.multiplyTransforms(pose[0], pose[1], *offset)
        return tuple(pose[0]), tuple(pose[1])

    def _imu_state(self):
        """(orientation, angular velocity, linear velocity (an array)) of the IMU frame in the world, now."""
        m = self._model
        if m.imu_idx < 0:     # no IMU link: the root's frame (base_link) is the IMU's
            _pos, orientation = m.root_pose(self._p, self.body)
            v, w = m.root_velocity(self._p, self.body)
            return orientation, w, np.array(v)
        st = self._p.getLinkState(self.body, m.imu_idx, computeLinkVelocity=1, computeForwardKinematics=1)
        if m.imu_offset is None:
            return st[5], st[7], np.array(st[6])
        # merged into its parent: the parent's state (its velocity is its centre of mass's) at the frame
        pos, orientation = self._p.multiplyTransforms(st[4], st[5], *m.imu_offset)
        (wx, wy, wz), (vx, vy, vz) = st[7], st[6]
        rx, ry, rz = pos[0] - st[0][0], pos[1] - st[0][1], pos[2] - st[0][2]
        return orientation, st[7], np.array((vx + wy * rz - wz * ry, vy + wz * rx - wx * rz, vz + wx * ry - wy * rx))

    def base_footprint(self):
        """(x, y, yaw) of base_footprint in the world: midway between the soles, yaw of base_link."""
        a = self.link_pose(self.robot_config.legs["left"].sole)[0]
        b = self.link_pose(self.robot_config.legs["right"].sole)[0]
        _, q = self._model.root_pose(self._p, self.body)
        R = quat_to_matrix(q)
        return 0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), math.atan2(R[1, 0], R[0, 0])

    def leg_contacts(self):
        """The contacts between the two legs at this tick, as (left link, right link) name pairs."""
        left, right = self._model.leg_links["left"], self._model.leg_links["right"]
        out = set()
        for c in self._p.getContactPoints(self.body, self.body):
            a, b = c[3], c[4]
            if a in right and b in left:
                a, b = b, a
            if a in left and b in right:
                out.add((self._model.link_name[a], self._model.link_name[b]))
        return sorted(out)

    def ball_contacts(self):
        """Names of the robot links touching the ball now."""
        return sorted({self._model.link_name.get(c[3], str(c[3]))
                       for c in self._p.getContactPoints(self.body, self.ball)})

    def total_mass(self):
        """Summed simulated mass of the robot (kg)."""
        p = self._p
        return sum(p.getDynamicsInfo(self.body, i)[0] for i in range(-1, p.getNumJoints(self.body)))

    # ------------------------------------------------------------------ pictures
    def render(self, path, width=640, height=480, distance=None, yaw=40.0, pitch=-15.0, target=None):
        """Save a PNG from a camera looking at the robot and the ball (ER_TINY_RENDERER, headless)."""
        p = self._p
        rpos = np.array(p.getBasePositionAndOrientation(self.body)[0])
        bpos = np.array(p.getBasePositionAndOrientation(self.ball)[0])
        if target is None:
            target = [(rpos[0] + bpos[0]) / 2, (rpos[1] + bpos[1]) / 2, 0.7 * self.robot_config.trunk_height]
        if distance is None:
            distance = 3.1 * self.robot_config.trunk_height + 0.5 * float(np.linalg.norm(rpos[:2] - bpos[:2]))
        view = p.computeViewMatrixFromYawPitchRoll(target, distance, yaw, pitch, 0, 2)
        proj = p.computeProjectionMatrixFOV(50, width / height, 0.05, 20)
        img = p.getCameraImage(width, height, view, proj, renderer=pybullet.ER_TINY_RENDERER,
                               shadow=1, lightDirection=[1, 1, 3])
        rgb = np.reshape(np.array(img[2], dtype=np.uint8), (height, width, 4))[:, :, :3]
        try:
            from PIL import Image
            Image.fromarray(rgb).save(path)
        except ImportError:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
            plt.imsave(path, rgb)
        return path


def add_links_argument(parser):
    """--links merged|all for a benchmark script: the simulated robot's links on fixed joints merged into
    their parents (KidSim's default) or every URDF link; apply it with use_links_argument."""
    parser.add_argument("--links", choices=("merged", "all"), default=None,
                        help="the simulated robot's links on fixed joints merged into their parents "
                             "(the default) or all of the URDF's (the step before session 6)")


def use_links_argument(args):
    """KidSim's default as --links says, for every world built from now on (also in the worker processes
    forked later)."""
    if getattr(args, "links", None):
        KidSim.MERGE_FIXED_LINKS = args.links == "merged"
