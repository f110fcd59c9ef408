"""Small rigid-body helpers on 4x4 homogeneous matrices (numpy), poses as (x, y, z, roll, pitch, yaw)."""
import math

import numpy as np


def rpy_matrix(roll, pitch, yaw):
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch),
                              math.cos(yaw), math.sin(yaw))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def matrix_rpy(R):
    pitch = math.asin(max(-1.0, min(1.0, -R[2, 0])))
    return math.atan2(R[2, 1], R[2, 2]), pitch, math.atan2(R[1, 0], R[0, 0])


def pose_matrix(pose6):
    # Python floats (an array's tolist, else float() each), math's cos and sin, one array from a flat
    # tuple: the control loop builds two of these per step, a plan's search some sixty
    x, y, z, roll, pitch, yaw = (pose6[:6].tolist() if isinstance(pose6, np.ndarray) and pose6.dtype == float
                                 else map(float, pose6[:6]))
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch),
                              math.cos(yaw), math.sin(yaw))
    return np.array((cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr, x,
                     sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr, y,
                     -sp, cp * sr, cp * cr, z,
                     0.0, 0.0, 0.0, 1.0)).reshape(4, 4)


def pose_matrices(poses) -> np.ndarray:
    """(N, 4, 4) matrices of (N, 6) poses: pose_matrix for many poses at once."""
    poses = np.asarray(poses, float)
    cr, sr = np.cos(poses[:, 3]), np.sin(poses[:, 3])
    cp, sp = np.cos(poses[:, 4]), np.sin(poses[:, 4])
    cy, sy = np.cos(poses[:, 5]), np.sin(poses[:, 5])
    T = np.zeros((len(poses), 4, 4))
    T[:, 0, 0], T[:, 0, 1], T[:, 0, 2] = cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr
    T[:, 1, 0], T[:, 1, 1], T[:, 1, 2] = sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr
    T[:, 2, 0], T[:, 2, 1], T[:, 2, 2] = -sp, cp * sr, cp * cr
    T[:, :3, 3] = poses[:, :3]
    T[:, 3, 3] = 1.0
    return T


def matrix_pose(T):
    return np.array(list(T[:3, 3]) + list(matrix_rpy(T[:3, :3])))


def inverse(T):
    Ti = np.eye(4)
    Ti[:3, :3] = T[:3, :3].T
    Ti[:3, 3] = -T[:3, :3].T @ T[:3, 3]
    return Ti


def tilt_of_quaternion(x, y, z, w):
    """Angle (rad) between the rotated z axis and the vertical."""
    return math.acos(max(-1.0, min(1.0, 1.0 - 2.0 * (x * x + y * y))))


def quaternion_matrix(q):
    """The 3x3 rotation of a unit quaternion (x, y, z, w)."""
    x, y, z, w = (float(v) for v in q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def yaw_of_quaternion(x, y, z, w):
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def quaternion_from_rpy(roll, pitch, yaw):
    """(x, y, z, w)"""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy)


def wrap_angle(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def footprint_from_soles(left_in_base, right_in_base):
    """base_footprint in base_link (REP 120): midway between the soles, on their plane, x along their
    mean heading."""
    mid = 0.5 * (left_in_base[:3, 3] + right_in_base[:3, 3])
    yaw_l = math.atan2(left_in_base[1, 0], left_in_base[0, 0])
    yaw_r = math.atan2(right_in_base[1, 0], right_in_base[0, 0])
    yaw = yaw_r + 0.5 * wrap_angle(yaw_l - yaw_r)
    return pose_matrix([mid[0], mid[1], mid[2], 0.0, 0.0, yaw])


def rectangle_corners(T, length, width):
    """The 2D corners of a sole of length x width placed by pose T (its origin at the sole's centre)."""
    hl, hw = length / 2, width / 2
    local = np.array([[hl, hw, 0, 1], [hl, -hw, 0, 1], [-hl, -hw, 0, 1], [-hl, hw, 0, 1]]).T
    return (T @ local)[:2].T


def rectangles_overlap(a, b):
    """Separating-axis test for two convex 2D polygons given as corner arrays."""
    for poly in (a, b):
        for i in range(len(poly)):
            edge = poly[(i + 1) % len(poly)] - poly[i]
            axis = np.array([-edge[1], edge[0]])
            pa, pb = a @ axis, b @ axis
            if pa.max() < pb.min() or pb.max() < pa.min():
                return False
    return True


def distance_to_rectangle(point_xy, T, length, width, centre=(0.0, 0.0)):
    """Distance from a point to a rectangle (length along x, width along y, its centre at `centre` of
    the frame) at the pose T (4x4), in the plane; 0 inside."""
    local = inverse(T) @ np.array([point_xy[0], point_xy[1], 0.0, 1.0])
    dx = max(abs(local[0] - centre[0]) - length / 2.0, 0.0)
    dy = max(abs(local[1] - centre[1]) - width / 2.0, 0.0)
    return float(np.hypot(dx, dy))
