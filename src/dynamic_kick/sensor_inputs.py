"""The robot's sensor readings as the kick uses them: joint states merged by name, foot pressure and the
IMU, each checked as it comes. Plain Python, no ROS.

A value that is not finite, out of range (a leg joint beyond its URDF limits by JOINT_RANGE_MARGIN, a
foot load beyond the robot's weight times MAX_LOAD_FACTOR, an IMU quaternion whose norm is off by more
than QUATERNION_NORM_TOLERANCE or a rate above MAX_ANGULAR_RATE) or older than the last one of its
source (out of order) is dropped and counted, never used. Each joint keeps its own stamp (a robot may
publish its joints from several sources: one per servo bus, a head controller).
"""
import math
from collections import Counter
from typing import Callable, Dict, List, Optional, Sequence

from .controller import Sensors
from .robot_config import GRAVITY

JOINT_RANGE_MARGIN = 0.2          # rad beyond a leg joint's URDF limits: no servo reads that
MAX_LOAD_FACTOR = 4.0             # a foot sensor's load beyond +-(this x the robot's weight) is no load
QUATERNION_NORM_TOLERANCE = 0.1   # an IMU orientation whose norm is further from 1 is no orientation
MAX_ANGULAR_RATE = 35.0           # rad/s (2000 deg/s, the usual gyro's full scale)


def names_of(names, most=4):
    return ", ".join(names[:most]) + (" and %d more" % (len(names) - most) if len(names) > most else "")


class SensorInputs:
    def __init__(self, robot, kinematics, kicking: Callable[[], bool] = lambda: False):
        """kicking: whether a kick runs now (its dropped readings are counted apart, for its result)."""
        self.kicking = kicking
        self.leg_joints = [n for leg in robot.legs.values() for n in leg.joints]
        names, low, high = (getattr(kinematics, a, None) for a in ("joint_names", "lower_limits", "upper_limits"))
        self.joint_range = ({n: (lo - JOINT_RANGE_MARGIN, hi + JOINT_RANGE_MARGIN)
                             for n, lo, hi in zip(names, low, high)} if names is not None and low is not None
                            else {})
        self.imu_mount = getattr(kinematics, "imu_mount", None)    # the IMU frame turned in base_link
        self.imu_frame = robot.imu_frame or robot.base_link       # the frame the mount is for
        self.imu_frames_seen = set()          # frame_ids of imu/data that are not imu_frame (warned once each)
        mass = kinematics.total_mass() if hasattr(kinematics, "total_mass") else None
        self.max_load = MAX_LOAD_FACTOR * mass * GRAVITY if mass else float("inf")
        self.joints: Dict[str, float] = {}
        self.joint_stamps: Dict[str, float] = {}
        self.joints_stamp: Optional[float] = None   # the newest joint reading's
        self.pressure = None            # {"left": [4], "right": [4]}
        self.pressure_stamp: Optional[float] = None
        self.imu_orientation = self.imu_rates = None
        self.imu_stamp: Optional[float] = None
        self.dropped = Counter()                # (source, kind) -> readings dropped since the start
        self.kick_dropped = Counter()           # the same, during the running kick

    def _drop(self, source, kind, what=""):
        self.dropped[(source, kind)] += 1
        if self.kicking():
            self.kick_dropped[(source, kind)] += 1
        return "%s: %s%s reading dropped (%d so far)" % (source, kind, what, self.dropped[(source, kind)])

    def on_joints(self, names: Sequence[str], positions: Sequence[float], stamp: float) -> Optional[str]:
        """Merge one joint-state reading (a robot may publish its joints from several sources, each
        joint keeps its own stamp). A joint whose value is not finite or out of range, or older than
        that joint's last reading, keeps its last value; returns a warning then, else None."""
        problems = []
        for name, value in zip(names, positions):
            value = float(value)
            last = self.joint_stamps.get(name)
            if not math.isfinite(value):
                problems.append(self._drop("joint_states", "not finite", " %s" % name))
            elif name in self.joint_range and not self.joint_range[name][0] <= value <= self.joint_range[name][1]:
                problems.append(self._drop("joint_states", "out of range",
                                           " %s %.2f rad" % (name, value)))
            elif last is not None and stamp < last:
                problems.append(self._drop("joint_states", "out of order", " %s" % name))
            else:
                self.joints[name] = value
                self.joint_stamps[name] = stamp
                if self.joints_stamp is None or stamp > self.joints_stamp:
                    self.joints_stamp = stamp
        return "; ".join(problems) if problems else None

    def on_pressure(self, left: Sequence[float], right: Sequence[float], stamp: float) -> Optional[str]:
        """A foot-pressure reading (4 loads per foot, FootPressure order). One with a value that is not
        finite or out of range, or older than the last, is dropped: the pressure then ages, and the
        stabilizer drops the CoP loop."""
        values = [float(v) for v in list(left) + list(right)]
        if len(values) != 8:
            return self._drop("foot_pressure", "malformed", " (%d loads, not 4 per foot)" % len(values))
        if not all(math.isfinite(v) for v in values):
            return self._drop("foot_pressure", "not finite")
        if any(abs(v) > self.max_load for v in values):
            return self._drop("foot_pressure", "out of range", " (a load beyond %.0f N)" % self.max_load)
        if self.pressure_stamp is not None and stamp < self.pressure_stamp:
            return self._drop("foot_pressure", "out of order")
        self.pressure = {"left": values[:4], "right": values[4:]}
        self.pressure_stamp = stamp
        return None

    def on_imu(self, orientation: Sequence[float], angular_velocity: Sequence[float],
               stamp: float, frame: str = "") -> Optional[str]:
        """An IMU reading: orientation (x, y, z, w) in the world, angular velocity in the IMU frame (the
        readings kept are base_link's: a turned IMU frame is turned back, imu_mount.py). frame: the
        reading's frame_id; one that is not the robot YAML's IMU frame gets a warning (once a frame): the
        reading is turned by the YAML's frame's mount, which may not be the board's."""
        frame = frame.lstrip("/")
        if frame and frame != self.imu_frame and frame not in self.imu_frames_seen:
            self.imu_frames_seen.add(frame)
            warning = self.on_imu(orientation, angular_velocity, stamp)
            return "imu/data comes in the frame %s, the robot YAML's frames.imu is %s: its readings are taken as " \
                   "that frame's (its mount in base_link from the URDF); set frames.imu: %s if that is the IMU " \
                   "board's link%s" % (frame, self.imu_frame, frame, "; " + warning if warning else "")
        values = [float(v) for v in list(orientation) + list(angular_velocity)]
        if len(values) != 7 or not all(math.isfinite(v) for v in values):
            return self._drop("imu/data", "not finite")
        norm = math.sqrt(sum(v * v for v in values[:4]))
        if abs(norm - 1.0) > QUATERNION_NORM_TOLERANCE:
            return self._drop("imu/data", "out of range", " (orientation norm %.2f)" % norm)
        if any(abs(v) > MAX_ANGULAR_RATE for v in values[4:]):
            return self._drop("imu/data", "out of range", " (angular velocity above %.0f rad/s)"
                              % MAX_ANGULAR_RATE)
        if self.imu_stamp is not None and stamp < self.imu_stamp:
            return self._drop("imu/data", "out of order")
        self.imu_orientation = tuple(v / norm for v in values[:4])
        self.imu_rates = tuple(values[4:])
        if self.imu_mount is not None:
            self.imu_orientation, self.imu_rates = self.imu_mount.trunk(self.imu_orientation, self.imu_rates)
        self.imu_stamp = stamp
        return None

    def missing_leg_joints(self) -> List[str]:
        return [n for n in self.leg_joints if n not in self.joints]

    def stale_leg_joints(self, t: float, age: float) -> List[str]:
        """The leg joints whose last good reading is older than `age` at time t."""
        return [n for n in self.leg_joints if n not in self.joint_stamps or t - self.joint_stamps[n] > age]

    def sensors(self, t: float, imu: bool = True) -> Sensors:
        return Sensors(t=t, joints=dict(self.joints), pressure=self.pressure,
                       pressure_stamp=self.pressure_stamp,
                       imu_orientation=self.imu_orientation if imu else None,
                       imu_angular_velocity=self.imu_rates if imu else None)

    def problem(self, t: float, timeout: float) -> Optional[str]:
        """Why a kick cannot go on at time t (no good leg joints or IMU for `timeout` s), or None."""
        stale = self.stale_leg_joints(t, timeout)
        if stale:
            return "no good joint_states of %s for %.2f s" % (names_of(stale), timeout)
        if self.imu_stamp is None or t - self.imu_stamp > timeout:
            return "no good imu/data for %.2f s" % timeout
        return None
