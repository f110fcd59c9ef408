"""KidSim: a pybullet simulation of the kid-size humanoid, a flat field and a KidSize ball.

Plain Python + pybullet + numpy (no ROS imports); scripts/sim_node wraps it for ROS.

- Servos: pybullet POSITION_CONTROL with force = the URDF effort limit, maxVelocity = the URDF velocity
  limit and Dynamixel-like (compliant, lagging) gains.
- Foot pressure: the normal force of every contact between a foot's links and the ground, shared among
  the YAML's four sensor positions (bilinearly over the sole), in newtons: any URDF's feet, with or
  without cleat shapes.
- IMU: orientation, angular velocity and proper acceleration (with gravity: +9.81 on z upright) of the
  imu link, with seeded gaussian noise.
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
from dynamic_kick.pressure import centre_of_pressure
from dynamic_kick.robot_config import DEFAULT_URDF, GRAVITY, load_robot_yaml
from dynamic_kick.sim_urdf import ROOT_MASS, heaviest_link, links_with_mass, massless_root, prepare_urdf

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

# Servo model (pybullet's velocity-level position motor): v_des = kp * (q_goal - q) / dt + kd * (0 - v),
# clamped to the servo's velocity limit, with at most the servo's effort limit.
POSITION_GAIN = 0.1       # -> first-order lag of dt / kp = 20 ms at 500 Hz
VELOCITY_GAIN = 1.0

# IMU noise (standard deviations), roughly an MPU-6500 at 500 Hz.
GYRO_NOISE = 0.005        # rad/s
ACCEL_NOISE = 0.05        # m/s^2
ORIENTATION_NOISE = 0.002  # rad (small random rotation)
_NOISE_SCALE = np.array([GYRO_NOISE] * 3 + [ACCEL_NOISE] * 3 + [ORIENTATION_NOISE] * 3 + [1.0] * 8)


class _Client:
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


class KidSim:
    def __init__(self, urdf_path=DEFAULT_URDF, robot=None, gui=False, time_step=1.0 / 500,
                 ground_friction=1.0, imu_noise=True, seed=0, torso_mass_offset=None,
                 position_gain=POSITION_GAIN, velocity_gain=VELOCITY_GAIN, solver_iterations=20,
                 torso_link=None, realism="ideal"):
        self.robot_config = robot if robot is not None else load_robot_yaml()
        if not isinstance(realism, faults_model.FaultRanges) and realism not in faults_model.LEVELS:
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
        self._tmp_urdf = prepare_urdf(urdf_path, self.torso_link, torso_mass_offset)
        self._urdf_path = self._tmp_urdf
        self._cid = pybullet.connect(pybullet.GUI if gui else pybullet.DIRECT)
        if self._cid < 0:
            raise RuntimeError("could not connect to pybullet")
        self._gui = gui
        self._p = _Client(self._cid)
        if gui:
            self._p.configureDebugVisualizer(pybullet.COV_ENABLE_GUI, 0)
        self._steps = 0
        self._resets = 0
        self._build_world()  # joint tables; reset() rebuilds for determinism
        self.reset()

    # ------------------------------------------------------------------ world
    def _build_world(self):
        p = self._p
        p.resetSimulation()
        p.setGravity(0, 0, -GRAVITY)
        p.setPhysicsEngineParameter(fixedTimeStep=self.time_step, numSubSteps=0,
                                    numSolverIterations=self.solver_iterations,
                                    deterministicOverlappingPairs=1)
        # Ground: an infinite plane, drawn as a large green slab.
        col = p.createCollisionShape(pybullet.GEOM_PLANE)
        vis = p.createVisualShape(pybullet.GEOM_BOX, halfExtents=[5, 5, 0.0005],
                                  visualFramePosition=[0, 0, -0.0005], rgbaColor=[0.2, 0.55, 0.2, 1])
        self.ground = p.createMultiBody(0, col, vis)
        f = self.faults
        friction = f.ground_friction or self.ground_friction
        ground = dict(lateralFriction=friction, restitution=0.0)
        if f.ground_stiffness > 0:      # artificial grass gives: a soft contact
            ground.update(contactStiffness=f.ground_stiffness, contactDamping=f.ground_damping)
        p.changeDynamics(self.ground, -1, **ground)
        # Robot.
        flags = (pybullet.URDF_USE_INERTIA_FROM_FILE | pybullet.URDF_USE_SELF_COLLISION
                 | pybullet.URDF_USE_SELF_COLLISION_EXCLUDE_PARENT)
        self.body = p.loadURDF(self._urdf_path, [0, 0, 1], flags=flags)
        if self._root_massless:
            p.changeDynamics(self.body, -1, mass=ROOT_MASS, localInertiaDiagonal=[1e-7] * 3)
        p.changeDynamics(self.body, -1, linearDamping=0.0, angularDamping=0.0)
        # Ball: a hollow sphere.
        bcol = p.createCollisionShape(pybullet.GEOM_SPHERE, radius=BALL_RADIUS)
        bvis = p.createVisualShape(pybullet.GEOM_SPHERE, radius=BALL_RADIUS, rgbaColor=[1, 0.45, 0.05, 1])
        self.ball = p.createMultiBody(BALL_MASS, bcol, bvis, [1, 0, BALL_RADIUS])
        inertia = 2.0 / 3.0 * BALL_MASS * BALL_RADIUS ** 2
        # Bullet combines rolling friction as ball.rolling * ground.lateral: divide the ground out.
        rolling = BALL_ROLLING_FRICTION * (f.ball_deceleration / BALL_ROLLING_DECEL if f.ball_deceleration else 1.0)
        p.changeDynamics(self.ball, -1, localInertiaDiagonal=[inertia] * 3,
                         rollingFriction=rolling / max(friction, 1e-6),
                         spinningFriction=0.001, lateralFriction=BALL_LATERAL_FRICTION,
                         restitution=BALL_RESTITUTION, linearDamping=0.0, angularDamping=0.0)
        self._index_robot()

    def _index_robot(self):
        # Built in locals and assigned at the end: validate_joint_goals may read the limits from
        # another thread (sim_node's subscriber) while reset() rebuilds the world.
        p = self._p
        names, idx, limits, effort, vlim = [], [], {}, {}, {}
        link_index = {p.getBodyInfo(self.body)[0].decode(): -1}
        for i in range(p.getNumJoints(self.body)):
            info = p.getJointInfo(self.body, i)
            link_index[info[12].decode()] = i
            if info[2] == pybullet.JOINT_REVOLUTE:
                name = info[1].decode()
                names.append(name)
                idx.append(i)
                limits[name] = (info[8], info[9])
                effort[name] = info[10]
                vlim[name] = info[11]
        self.joint_names, self._joint_idx, self.link_index = names, idx, link_index
        self.limits, self.effort, self.velocity_limit = limits, effort, vlim  # name -> (lower, upper)
        self._name_to_idx = dict(zip(self.joint_names, self._joint_idx))
        parent = {i: p.getJointInfo(self.body, i)[16] for i in range(p.getNumJoints(self.body))}
        cfg = self.robot_config
        # the foot: every link below the leg's last joint (the ankle roll); whichever of them touches
        # the ground loads the foot's pressure sensors
        self._foot_of_link = {}
        for foot, side in enumerate(("left", "right")):
            for i in self._subtree(parent, self._name_to_idx[cfg.legs[side].joints[-1]]):
                self._foot_of_link[i] = foot
        self._imu_idx = self.link_index[cfg.imu_frame]
        self._torso_idx = self.link_index.get(self.torso_link, -1)
        self._sole_idx = {side: self.link_index[cfg.legs[side].sole] for side in ("left", "right")}
        self._cleat_xy = np.array(cfg.cleat_positions())
        self._link_name = {v: k for k, v in self.link_index.items()}
        self._leg_links = {side: self._subtree(parent, self._name_to_idx[cfg.legs[side].joints[0]])
                           for side in ("left", "right")}
        for i in range(p.getNumJoints(self.body)):
            # point contacts of small cleats have no torsional friction: without anchors the standing
            # robot slowly spins in place
            p.changeDynamics(self.body, i, frictionAnchor=1)

    @staticmethod
    def _subtree(parent, root):
        links, grew = {root}, True
        while grew:
            grew = False
            for child, par in parent.items():
                if par in links and child not in links:
                    links.add(child)
                    grew = True
        return links

    def _exclude_standing_contacts(self):
        """Pairs of links in contact in the standing pose collide by construction (a hip bracket inside
        its thigh): they are excluded, as the IK library's self-collision check excludes them."""
        p = self._p
        self.excluded_pairs = []
        for a, b in sorted({(min(c[3], c[4]), max(c[3], c[4]))
                            for c in p.getClosestPoints(self.body, self.body, 0.0)}):
            if a != b:
                p.setCollisionFilterPair(self.body, self.body, a, b, 0)
                self.excluded_pairs.append((self._link_name.get(a, str(a)), self._link_name.get(b, str(b))))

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
                self._urdf_path = prepare_urdf(self._source_urdf, self.torso_link, self._torso_mass_offset,
                                               faults)
                if old_tmp != self._tmp_urdf and os.path.exists(old_tmp):
                    os.unlink(old_tmp)
            self.faults = faults
            self._build_world()
        self._resets += 1
        self._rng = np.random.default_rng(run_seed)
        self._command_line = faults_model.DelayLine(faults.command_delay, self.time_step)
        self._state_line = faults_model.DelayLine(faults.state_delay, self.time_step)
        self._targets = {}
        self._noise_step = -1
        self._noise_of_tick()
        p = self._p
        x, y, yaw = (float(v) for v in robot_pose)
        q = quat_from_yaw(yaw)
        p.resetBasePositionAndOrientation(self.body, [0, 0, 1.0], q)
        p.resetBaseVelocity(self.body, [0, 0, 0], [0, 0, 0])
        standing = self.robot_config.standing_joints
        self._goals = {n: float(standing.get(n, 0.0)) for n in self.joint_names}
        for n, i in zip(self.joint_names, self._joint_idx):
            p.resetJointState(self.body, i, self._goals[n], 0.0)
        # Shift the base so that the soles' midpoint is at (x, y) and the lowest cleat on the ground.
        soles = [np.array(p.getLinkState(self.body, i, computeForwardKinematics=1)[4])
                 for i in self._sole_idx.values()]
        mid = 0.5 * (soles[0] + soles[1])
        zmin = min(sole[2] for sole in soles)     # the sole frames lie on the feet's contact plane
        base = np.array([0, 0, 1.0]) + np.array([x - mid[0], y - mid[1], 0.0002 - zmin])
        p.resetBasePositionAndOrientation(self.body, base.tolist(), q)
        self._applied = {}
        self._joint_cache_step = None
        self._apply_goals(self._goals)
        self._exclude_standing_contacts()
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
        self._cache_step = -1
        self._joint_cache_step = None
        st = p.getLinkState(self.body, self._imu_idx, computeLinkVelocity=1, computeForwardKinematics=1)
        self._imu_link = st
        self._imu_vel = np.array(st[6])
        self._imu_acc = np.zeros(3)

    # ------------------------------------------------------------------ commands
    def validate_joint_goals(self, names, positions):
        """An error string when the goals are unusable (unknown joint, NaN/inf, outside the URDF limits,
        mismatched lengths), else None."""
        if len(names) != len(positions):
            return "joint_goals has %d names but %d positions" % (len(names), len(positions))
        for n, v in zip(names, positions):
            if n not in self.limits:
                return "unknown joint %r" % (n,)
            try:
                v = float(v)
            except (TypeError, ValueError):
                return "joint %s: position %r is not a number" % (n, v)
            if not math.isfinite(v):
                return "joint %s: position %r is not finite" % (n, v)
            lo, hi = self.limits[n]
            if v < lo - 1e-6 or v > hi + 1e-6:
                return "joint %s: position %.4f outside its limits [%.4f, %.4f]" % (n, v, lo, hi)
        return None

    def set_joint_goals(self, goals):
        """goals: dict joint name -> position (rad), any subset. Raises ValueError (and changes nothing)
        when validate_joint_goals refuses them."""
        names = list(goals.keys())
        err = self.validate_joint_goals(names, [goals[n] for n in names])
        if err:
            raise ValueError(err)
        for n in names:
            self._goals[n] = float(goals[n])
        if not self.faults.command_delay:
            self._apply_goals(self._goals)

    def joint_goals(self):
        return dict(self._goals)

    def _apply_goals(self, goals):
        """Drive the servos to the goals (the robot's encoders read a joint's angle plus its zero
        offset, so the motor aims at goal - offset; gear play stops it short). The first time after a
        reset every servo gets its velocity limit (pybullet keeps it); later only the changed targets
        go to pybullet, in one call."""
        p, f = self._p, self.faults
        gain = self.position_gain / f.compliance
        first = not self._applied
        changed = []
        for n, i in zip(self.joint_names, self._joint_idx):
            g = goals[n] - f.joint_offset.get(n, 0.0)
            if f.backlash:
                g = faults_model.backlash_target(g, self._targets.get(n, g), f.backlash)
                self._targets[n] = g
            if self._applied.get(n) == g:
                continue
            self._applied[n] = g
            changed.append((i, g, self.effort[n]))
            if first:
                p.setJointMotorControl2(self.body, i, pybullet.POSITION_CONTROL, targetPosition=g,
                                        targetVelocity=0.0, force=self.effort[n],
                                        maxVelocity=self.velocity_limit[n],
                                        positionGain=gain, velocityGain=self.velocity_gain)
        if changed and not first and not f.torque_speed:   # torque_speed sends every servo each tick
            idx, targets, forces = zip(*changed)
            k = len(idx)
            p.setJointMotorControlArray(self.body, idx, pybullet.POSITION_CONTROL, targetPositions=targets,
                                        targetVelocities=[0.0] * k, forces=forces,
                                        positionGains=[gain] * k, velocityGains=[self.velocity_gain] * k)

    def _servo_torque_at_speed(self):
        """A DC motor's torque falls with its speed: stall torque at rest, none at the no-load speed
        (the URDF's velocity limit). Every servo in one call."""
        p, f = self._p, self.faults
        gain = self.position_gain / f.compliance
        names = self.joint_names
        _pos, vel = self._joint_state_now()[:2]
        forces = [self.effort[n] * max(0.05, 1.0 - abs(v) / max(self.velocity_limit[n], 1e-6))
                  for n, v in zip(names, vel)]
        k = len(names)
        p.setJointMotorControlArray(self.body, self._joint_idx, pybullet.POSITION_CONTROL,
                                    targetPositions=[self._applied[n] for n in names],
                                    targetVelocities=[0.0] * k, forces=forces,
                                    positionGains=[gain] * k, velocityGains=[self.velocity_gain] * k)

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
        if self.faults.command_delay:   # the goals reach the servos command_delay late
            self._command_line.push(dict(self._goals))
            self._apply_goals(self._command_line.pop())
        if self.faults.torque_speed:
            self._servo_torque_at_speed()
        if self._push is not None:
            force, until = self._push
            if self.time < until - 1e-9:
                com = p.getLinkState(self.body, self._torso_idx)[0] if self._torso_idx >= 0 else \
                    p.getBasePositionAndOrientation(self.body)[0]
                p.applyExternalForce(self.body, self._torso_idx, force, com, pybullet.WORLD_FRAME)
            else:
                self._push = None
        p.stepSimulation()
        self._steps += 1
        self._noise_of_tick()    # every tick, read or not: the noise is a function of the tick
        st = p.getLinkState(self.body, self._imu_idx, computeLinkVelocity=1, computeForwardKinematics=1)
        v = np.array(st[6])
        self._imu_acc = (v - self._imu_vel) / self.time_step
        self._imu_vel = v
        self._imu_link = st
        if self.faults.state_delay:
            self._state_line.push(self._joint_state_now())

    # ------------------------------------------------------------------ sensors
    def _joint_state_now(self):
        """(positions, velocities, efforts) of the joints at this tick: read from pybullet once a tick
        (the servo model and the joint-state reading share it)."""
        if self._joint_cache_step != self._steps:
            states = self._p.getJointStates(self.body, self._joint_idx)
            self._joint_cache = ([s[0] for s in states], [s[1] for s in states], [s[3] for s in states])
            self._joint_cache_step = self._steps
        return self._joint_cache

    def joint_states(self):
        """(names, positions, velocities, efforts) of the joints, in URDF order, as the robot reads them:
        state_delay old and with the encoders' zero offsets."""
        states = self._state_line.pop() if self.faults.state_delay else None
        pos, vel, eff = states or self._joint_state_now()
        offsets = self.faults.joint_offset
        if offsets:
            pos = [q + offsets.get(n, 0.0) for n, q in zip(self.joint_names, pos)]
        return list(self.joint_names), list(pos), list(vel), list(eff)

    def _pressure(self):
        if self._cache_step != self._steps:
            f = [[0.0] * 4, [0.0] * 4]
            soles = {}
            cx, cy = self.robot_config.cleat_x, self.robot_config.cleat_y
            for c in self._p.getContactPoints(self.body, self.ground):
                foot = self._foot_of_link.get(c[3])
                load = c[9]
                if foot is None or load <= 0.0:
                    continue
                if foot not in soles:
                    st = self._p.getLinkState(self.body, self._sole_idx[("left", "right")[foot]],
                                              computeForwardKinematics=1)
                    soles[foot] = (np.array(st[4]), quat_to_matrix(st[5]).T)
                origin, Rt = soles[foot]
                x, y = (Rt @ (np.array(c[5]) - origin))[:2].tolist()     # the contact in the sole frame
                # shared bilinearly among the four sensors (see _sensor_weights)
                u = min(max((x + cx) / (2 * cx), 0.0), 1.0)
                v = min(max((y + cy) / (2 * cy), 0.0), 1.0)
                row = f[foot]
                row[0] += load * (u * v)
                row[1] += load * (u * (1 - v))
                row[2] += load * ((1 - u) * v)
                row[3] += load * ((1 - u) * (1 - v))
            f = np.array(f)
            if not self.faults.ideal:    # the cells' gain, bias, noise and dead ones
                f = faults_model.pressure_reading(f.ravel(), self.faults, self._noise_of_tick()[9:17]).reshape(2, 4)
            self._cache_f = f
            self._cache_step = self._steps
        return self._cache_f

    def _sensor_weights(self, x, y):
        """A load at (x, y) of the sole shared among the four sensors (FL, FR, BL, BR at (+-cleat_x,
        +-cleat_y)) bilinearly, as a foot plate resting on four strain gauges shares it; a load outside
        their rectangle goes to its nearest edge. (_pressure inlines it.)"""
        cx, cy = self.robot_config.cleat_x, self.robot_config.cleat_y
        u = min(max((x + cx) / (2 * cx), 0.0), 1.0)      # 1 at the front sensors
        v = min(max((y + cy) / (2 * cy), 0.0), 1.0)      # 1 at the left sensors
        return np.array([u * v, u * (1 - v), (1 - u) * v, (1 - u) * (1 - v)])

    def foot_pressure(self):
        """(left[4], right[4]) cleat loads in N, cleat order FL, FR, BL, BR."""
        f = self._pressure()
        return f[0].tolist(), f[1].tolist()

    def cop(self, side):
        """Centre of pressure (x, y) in that sole frame, or None when the foot carries < 5 N."""
        xy = centre_of_pressure(self._pressure()[0 if side == "left" else 1], self._cleat_xy)
        return None if xy is None else (float(xy[0]), float(xy[1]))

    def imu(self):
        """(orientation xyzw of the imu link in the world, angular velocity in the imu frame (rad/s),
        linear acceleration including gravity in the imu frame (m/s^2))."""
        st = self._imu_link      # read once a tick by step() (and by reset())
        q = st[5]
        R = quat_to_matrix(q)
        gyro = R.T @ np.array(st[7])
        acc = R.T @ (self._imu_acc + np.array([0.0, 0.0, GRAVITY]))
        if self.imu_noise:
            noise = self._noise_of_tick()[:9] * self.faults.imu_noise_scale
            gyro = gyro + noise[0:3] + self.faults.gyro_bias
            acc = acc + noise[3:6]
            rv = noise[6:9]
            ang = float(np.linalg.norm(rv))
            if ang > 0:
                ax = rv / ang
                dq = (*(ax * math.sin(ang / 2)), math.cos(ang / 2))
                q = self._p.multiplyTransforms([0, 0, 0], q, [0, 0, 0], dq)[1]
        return tuple(q), tuple(gyro.tolist()), tuple(acc.tolist())

    def _noise_of_tick(self):
        """This tick's sensor noise, drawn once per tick, so that the run does not depend on how often
        the readings are asked for (a ROS node publishes every tick, an in-process run reads only
        while it kicks): IMU gyro, accelerometer and orientation (9 numbers, scaled), then 8 standard
        normal numbers for the pressure cells."""
        if self._noise_step != self._steps:
            # one draw of 17 standard normal numbers, scaled: the same numbers as four draws of 3, 3, 3
            # and 8 (numpy's normal(0, s) is s times the stream's standard normal)
            self._noise = self._rng.standard_normal(17) * _NOISE_SCALE
            self._noise_step = self._steps
        return self._noise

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
        pos, q = self._p.getBasePositionAndOrientation(self.body)
        lin, ang = self._p.getBaseVelocity(self.body)
        return (tuple(pos), tuple(q)), (tuple(lin), tuple(ang))

    def torso_tilt(self):
        """Angle (rad) between base_link's z axis and the world's z axis."""
        _, (x, y, z, w) = self._p.getBasePositionAndOrientation(self.body)
        zz = 1.0 - 2.0 * (x * x + y * y) / (x * x + y * y + z * z + w * w)    # R[2, 2]
        return math.acos(max(-1.0, min(1.0, zz)))

    def link_pose(self, name):
        """(position, quaternion xyzw) of a URDF link frame in the world."""
        i = self.link_index[name]
        if i < 0:
            return self._p.getBasePositionAndOrientation(self.body)
        st = self._p.getLinkState(self.body, i, computeForwardKinematics=1)
        return tuple(st[4]), tuple(st[5])

    def base_footprint(self):
        """(x, y, yaw) of base_footprint in the world: midway between the soles, yaw of base_link."""
        a = self.link_pose(self.robot_config.legs["left"].sole)[0]
        b = self.link_pose(self.robot_config.legs["right"].sole)[0]
        _, q = self._p.getBasePositionAndOrientation(self.body)
        R = quat_to_matrix(q)
        return 0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), math.atan2(R[1, 0], R[0, 0])

    def leg_contacts(self):
        """The contacts between the two legs at this tick, as (left link, right link) name pairs."""
        left, right = self._leg_links["left"], self._leg_links["right"]
        out = set()
        for c in self._p.getContactPoints(self.body, self.body):
            a, b = c[3], c[4]
            if a in right and b in left:
                a, b = b, a
            if a in left and b in right:
                out.add((self._link_name[a], self._link_name[b]))
        return sorted(out)

    def ball_contacts(self):
        """Names of the robot links touching the ball now."""
        return sorted({self._link_name.get(c[3], str(c[3]))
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
