"""How the IMU sits in the trunk: an IMU reports its own frame's orientation in the world and its angular
velocity in its own frame (REP 145), and a board is often mounted turned (upside down, a quarter turn
about the vertical). The kick balances the trunk (base_link), so each reading is turned into base_link's
orientation and rates with the fixed rotation of the IMU frame in base_link, from the URDF. Plain Python
(numpy; no ROS)."""
import math
from typing import Optional, Sequence, Tuple

import numpy as np

from .geometry import matrix_rpy, quaternion_from_rpy

IDENTITY_TOLERANCE = 1e-6   # rad: a mount turned less than this is no turn (the readings pass unchanged)


def _multiply(a, b):
    """Quaternion product a * b, (x, y, z, w)."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


class ImuMount:
    def __init__(self, rotation: np.ndarray):
        """rotation: the IMU frame's axes in base_link (3x3)."""
        self.rotation = np.asarray(rotation, float)
        x, y, z, w = quaternion_from_rpy(*matrix_rpy(self.rotation))
        self._inverse = (-x, -y, -z, w)

    @classmethod
    def from_urdf(cls, urdf_xml: str, robot) -> Optional["ImuMount"]:
        """The mount of robot.imu_frame in robot.base_link, or None where the IMU frame is base_link's
        own orientation (or no IMU frame is named). Raises ValueError when a movable joint lies between
        them: the kick's IMU feedback is the trunk's."""
        from .robot_yaml.urdf_tree import UrdfTree
        imu, base = robot.imu_frame, robot.base_link
        if not imu or imu == base:
            return None
        tree = UrdfTree(urdf_xml)
        for name in (imu, base):
            if name not in tree.links:
                raise ValueError("no link %r in the URDF (the robot YAML's frames)" % name)
        up_imu, up_base = tree.path(imu), tree.path(base)
        moving = [j.name for j in up_imu + up_base if j.movable and (j in up_imu) != (j in up_base)]
        if moving:
            raise ValueError("the IMU frame %s is not fixed to %s (the joints %s move between them): the kick "
                             "balances the trunk on the IMU, so the IMU must sit in the trunk"
                             % (imu, base, ", ".join(moving)))
        R = tree.pose(base)[:3, :3].T @ tree.pose(imu)[:3, :3]
        angle = math.acos(max(-1.0, min(1.0, (np.trace(R) - 1.0) / 2.0)))
        return cls(R) if angle > IDENTITY_TOLERANCE else None

    def trunk(self, orientation: Sequence[float], rates: Sequence[float]) -> Tuple[tuple, tuple]:
        """An IMU reading (orientation (x, y, z, w) of the IMU frame in the world, angular velocity in the
        IMU frame) as base_link's: its orientation in the world and its angular velocity in base_link."""
        return _multiply(tuple(orientation), self._inverse), tuple((self.rotation @ np.asarray(rates, float)).tolist())
