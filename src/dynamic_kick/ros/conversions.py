"""numpy poses <-> geometry_msgs."""
import numpy as np
from geometry_msgs.msg import Point, Pose, Quaternion

from ..geometry import matrix_rpy, quaternion_from_rpy, rpy_matrix


def pose_msg(T) -> Pose:
    q = quaternion_from_rpy(*matrix_rpy(T[:3, :3]))
    return Pose(position=Point(*T[:3, 3]), orientation=Quaternion(*q))


def pose_matrix_of(msg: Pose) -> np.ndarray:
    x, y, z, w = msg.orientation.x, msg.orientation.y, msg.orientation.z, msg.orientation.w
    T = np.eye(4)
    T[:3, :3] = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                          [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                          [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    T[:3, 3] = [msg.position.x, msg.position.y, msg.position.z]
    return T


def point_msg(xyz) -> Point:
    xyz = list(xyz) + [0.0] * (3 - len(xyz))
    return Point(float(xyz[0]), float(xyz[1]), float(xyz[2]))


__all__ = ["pose_msg", "pose_matrix_of", "point_msg", "rpy_matrix"]


def check_request(samples, sole_of, min_leg_distance=0.01):
    """A CheckTrajectory request for planned samples (the flat format: 12 numbers per pose).
    sole_of: side -> the sole's frame name; min_leg_distance (m): how far apart the legs must stay
    (Kinematics.min_leg_distance's default; negative: IK only)."""
    from ..srv import CheckTrajectoryRequest
    t0 = samples[0].t if samples else 0.0
    return CheckTrajectoryRequest(
        support_frames=[sole_of[s.support] for s in samples],
        times=[s.t - t0 for s in samples],
        trunk=np.array([s.trunk[:3] for s in samples]).ravel().tolist(),
        flying_foot=np.array([s.flying_foot[:3] for s in samples]).ravel().tolist(),
        min_leg_distance=float(min_leg_distance))
