"""KidSim's sensors as the robot reads them: the joint states (state_delay old, with the encoders'
zero offsets), the foot pressure cells, the centre of pressure and the IMU, each with the realism
model's faults (dynamic_kick.realism) and seeded noise drawn once per tick.

- Foot pressure: the normal force of every contact between a foot's links and the ground, shared among
  the YAML's four sensor positions (bilinearly over the sole), in newtons: any URDF's feet, with or
  without cleat shapes.
- IMU: orientation, angular velocity and proper acceleration (with gravity: +9.81 on z upright) of the
  imu link, with seeded gaussian noise; the gyro's bias (realism) also turns the orientation's yaw
  (integrated since the reset, as an IMU without a compass drifts).

A mixin of sim.KidSim: it uses the sim's pybullet client `_p`, `body`, `ground`, `faults`, `_model`
(sim_world.RobotModel), `robot_config`, the tick counter `_steps` (`_reset_step`: its value at the last reset), the run's RNG `_rng`, and the IMU
frame's state that KidSim.step reads once a tick (`_imu_link`: orientation and angular velocity, `_imu_acc`); `_faults_ideal` (whether the reset's faults are none)."""
import math

import numpy as np

from dynamic_kick import realism as faults_model
from dynamic_kick.pressure import centre_of_pressure
from dynamic_kick.robot_config import GRAVITY
from dynamic_kick.sim_world import quat_to_matrix

# IMU noise (standard deviations), roughly an MPU-6500 at 500 Hz.
GYRO_NOISE = 0.005        # rad/s
ACCEL_NOISE = 0.05        # m/s^2
ORIENTATION_NOISE = 0.002  # rad (small random rotation)
_UP = np.array([0.0, 0.0, GRAVITY])
_NOISE_SCALE = np.array([GYRO_NOISE] * 3 + [ACCEL_NOISE] * 3 + [ORIENTATION_NOISE] * 3 + [1.0] * 8)


class SensorMixin:
    def _joint_state_now(self):
        """(positions, velocities, efforts) of the joints at this tick: read from pybullet once a tick
        (the servo model and the joint-state reading share it)."""
        if self._joint_cache_step != self._steps:
            pos, vel, _reaction, eff = zip(*self._p.getJointStates(self.body, self._joint_idx))
            self._joint_cache = (pos, vel, eff)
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
        """The 8 cells' readings of this tick (left FL FR BL BR, right ...), computed once a tick: each
        foot's contacts with the ground moved into its sole's frame in one matrix product."""
        if self._cache_step != self._steps:
            p, model = self._p, self._model
            foot_of_link = model.foot_of_link
            by_foot = ([], [])
            for c in p.getContactPoints(self.body, self.ground):
                foot = foot_of_link.get(c[3])
                if foot is not None and c[9] > 0.0:
                    by_foot[foot].append(c)
            cx, cy = self.robot_config.cleat_x, self.robot_config.cleat_y
            f = [[0.0] * 4, [0.0] * 4]
            for foot, contacts in enumerate(by_foot):
                if not contacts:
                    continue
                # after a step pybullet's link frames are the step's (its forward kinematics again
                # would give the same numbers); after a reset they are recomputed
                side = ("left", "right")[foot]
                st = p.getLinkState(self.body, model.sole_idx[side],
                                    computeForwardKinematics=int(self._steps == self._reset_step))
                origin, orientation = st[4], st[5]
                if model.sole_offset[side] is not None:     # the sole merged into the foot
                    origin, orientation = p.multiplyTransforms(origin, orientation, *model.sole_offset[side])
                # the contacts in the sole frame: R^T (c - origin) for each, as rows
                xy = ((np.array([c[5] for c in contacts]) - np.array(origin)) @ quat_to_matrix(orientation))[:, :2].tolist()
                row = f[foot]
                px, py = model.plate_centre[side]        # the sensors' rectangle's centre
                for c, (x, y) in zip(contacts, xy):
                    load = c[9]
                    # shared bilinearly among the four sensors (see _sensor_weights)
                    u = min(max((x - px + cx) / (2 * cx), 0.0), 1.0)
                    v = min(max((y - py + cy) / (2 * cy), 0.0), 1.0)
                    row[0] += load * (u * v)
                    row[1] += load * (u * (1 - v))
                    row[2] += load * ((1 - u) * v)
                    row[3] += load * ((1 - u) * (1 - v))
            f = np.array(f)
            if not self._faults_ideal:    # the cells' gain, bias, noise and dead ones
                f = faults_model.pressure_reading(f.ravel(), self.faults, self._noise_of_tick()[9:17]).reshape(2, 4)
            self._cache_f = f
            self._cache_step = self._steps
        return self._cache_f

    def _sensor_weights(self, x, y, side):
        """A load at (x, y) of that sole shared among the four sensors (FL, FR, BL, BR at (+-cleat_x,
        +-cleat_y) from the plate's centre) bilinearly, as a foot plate resting on four strain gauges
        shares it; a load outside their rectangle goes to its nearest edge. (_pressure inlines it.)"""
        cx, cy = self.robot_config.cleat_x, self.robot_config.cleat_y
        px, py = self._model.plate_centre[side]
        u = min(max((x - px + cx) / (2 * cx), 0.0), 1.0)      # 1 at the front sensors
        v = min(max((y - py + cy) / (2 * cy), 0.0), 1.0)      # 1 at the left sensors
        return np.array([u * v, u * (1 - v), (1 - u) * v, (1 - u) * (1 - v)])

    def foot_pressure(self):
        """(left[4], right[4]) cleat loads in N, cleat order FL, FR, BL, BR."""
        f = self._pressure()
        return f[0].tolist(), f[1].tolist()

    def cop(self, side):
        """Centre of pressure (x, y) in that sole frame, or None when the foot carries < 5 N."""
        xy = centre_of_pressure(self._pressure()[0 if side == "left" else 1], self._model.cleat_xy[side])
        return None if xy is None else (float(xy[0]), float(xy[1]))

    def imu(self):
        """(orientation xyzw of the imu link in the world, angular velocity in the imu frame (rad/s),
        linear acceleration including gravity in the imu frame (m/s^2))."""
        q, rate = self._imu_link      # read once a tick by step() (and by reset())
        # the world's angular velocity and proper acceleration in the imu frame (R^T w, as rows)
        gyro, acc = np.array([rate, self._imu_acc + _UP]) @ quat_to_matrix(q)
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
            # an IMU without a compass integrates its gyro's bias into its yaw (gravity holds roll and
            # pitch): the orientation turns about the vertical by the bias's vertical part since the reset
            drift = float((quat_to_matrix(q) @ self.faults.gyro_bias)[2]) * (self._steps - self._reset_step) * self.time_step
            if drift:
                q = self._p.multiplyTransforms([0, 0, 0], (0.0, 0.0, math.sin(drift / 2), math.cos(drift / 2)),
                                               [0, 0, 0], q)[1]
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
