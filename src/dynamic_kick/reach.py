"""How far a leg reaches, from the robot's own forward kinematics: the hip's centre in base_link, the
ankle's centre in the sole frame and the span hip-to-ankle that the knee allows (its joint range less
the planning margin). A bound, computed once per robot, that lets the search drop candidate kicks no
leg can reach before it spends any inverse kinematics on them."""
from dataclasses import dataclass
from typing import Dict

import numpy as np


def _circle_centre(a, b, c):
    """Centre of the circle through three points in 3D."""
    ab, ac = b - a, c - a
    n = np.cross(ab, ac)
    nn = float(np.dot(n, n))
    if nn < 1e-18:
        raise ValueError("the points are on a line")
    return a + (np.dot(ac, ac) * np.cross(n, ab) + np.dot(ab, ab) * np.cross(ac, n)) / (2.0 * nn)


def _axis_line(points):
    """(point, unit direction) of the axis about which three points turned (their circle's axis)."""
    a, b, c = points
    n = np.cross(b - a, c - a)
    return _circle_centre(a, b, c), n / np.linalg.norm(n)


def _closest_point(l1, l2):
    """The point midway between two lines at their closest approach."""
    (p, u), (q, v) = l1, l2
    w = p - q
    a, b, c, d, e = u @ u, u @ v, v @ v, u @ w, v @ w
    den = a * c - b * b
    if abs(den) < 1e-12:
        return p
    s, t = (b * e - c * d) / den, (a * e - b * d) / den
    return 0.5 * ((p + s * u) + (q + t * v))


@dataclass
class LegReach:
    hip: Dict[str, np.ndarray]     # the hip's centre in base_link, per side
    ankle: Dict[str, np.ndarray]   # the ankle's centre in the sole frame, per side
    span_max: float                # hip to ankle (m), the knee as straight as the planning allows
    span_min: float
    # hip to ankle (m) beyond which no joint angles put the sole within the IK's tolerances (the knee's
    # whole turn, as the C++ closed form bounds it, plus the tolerances at the ankle); inf when the
    # leg's axes do not meet at the hip and the ankle (the points would move with the joints)
    beyond: float = float("inf")

    @classmethod
    def from_kinematics(cls, kinematics, robot, margin=0.05, turn=0.3):
        """From forward kinematics (kinematics.soles_in_base(joints) -> left, right soles in base_link):
        the hip is where the axes of the two hip joints after the yaw meet, the ankle where the two
        ankle axes meet (each axis found from the sole turning about it), the span from the knee's range
        (margin rad inside its limits)."""
        hip, ankle, spans, beyond = {}, {}, [], []
        lower = dict(zip(kinematics.joint_names, kinematics.lower_limits))
        upper = dict(zip(kinematics.joint_names, kinematics.upper_limits))
        for side in ("left", "right"):
            joints = robot.legs[side].joints
            index = 0 if side == "left" else 1

            def sole(q):
                return np.asarray(kinematics.soles_in_base(q)[index])

            def turned_points(joint, local=np.zeros(3)):
                out = []
                for angle in (-turn, 0.0, turn):
                    T = sole({joint: angle})
                    out.append(T[:3, :3] @ local + T[:3, 3])
                return out
            hip[side] = _closest_point(_axis_line(turned_points(joints[1])), _axis_line(turned_points(joints[2])))
            # the ankle: the sole frame's origin turns about the ankle axes; express the centre in the sole
            ankle_base = _closest_point(_axis_line(turned_points(joints[4])), _axis_line(turned_points(joints[5])))
            T0 = sole({})
            ankle[side] = T0[:3, :3].T @ (ankle_base - T0[:3, 3])
            knee = joints[3]
            for angle in np.linspace(lower[knee] + margin, upper[knee] - margin, 25):
                T = sole({knee: angle})
                spans.append(float(np.linalg.norm(T[:3, :3] @ ankle[side] + T[:3, 3] - hip[side])))
            beyond.append(cls._beyond(kinematics, sole, turned_points, joints, hip[side], ankle_base,
                                      ankle[side], kinematics.ik.position_tolerance,
                                      kinematics.ik.orientation_tolerance))
        return cls(hip=hip, ankle=ankle, span_max=max(spans), span_min=min(spans), beyond=max(beyond))

    @staticmethod
    def _beyond(kinematics, sole, turned_points, joints, hip, ankle_base, ankle_in_sole,
                position_tolerance, orientation_tolerance, numerics=2e-3):
        """The hip-to-ankle distance no pose of the leg reaches within the IK's tolerances (the robot
        model's LegIK's): the knee turned all the way round (the largest distance
        between the hip and the ankle as the knee turns, C++ LegIK's reach_max) plus the position
        tolerance and what the orientation tolerance moves the ankle, and `numerics` for the axes found
        from the forward kinematics; inf unless the hip yaw's axis passes through the hip, and the hip's
        and the ankle's axes meet (else those points move with the other joints)."""
        def gap(line, point):
            (c, u) = line
            d = point - c
            return float(np.linalg.norm(d - u * (u @ d)))
        off = np.array([0.13, 0.07, 0.05])      # a point of the sole's frame off the axes
        lines = [_axis_line(turned_points(j, off)) for j in joints[:3] + joints[4:6]]
        if max([gap(l, hip) for l in lines[:3]] + [gap(l, ankle_base) for l in lines[3:]]) > 1e-6:
            return float("inf")
        c3, w3 = _axis_line([p for p in turned_points(joints[3], ankle_in_sole)])
        u, v = ankle_base - c3, hip - c3
        nu, nv = np.linalg.norm(u - w3 * (w3 @ u)), np.linalg.norm(v - w3 * (w3 @ v))
        axial = float(w3 @ (ankle_base - hip))
        return float(np.hypot(nu + nv, axial) + position_tolerance
                     + orientation_tolerance * np.linalg.norm(ankle_in_sole) + numerics)

    def hip_ankle(self, side, trunk, feet):
        """Hip-to-ankle distances of the `side` leg for the trunk (4x4, base_link in the support frame)
        and flying sole poses (N, 4, 4), all in the support sole's frame."""
        hip = trunk[:3, :3] @ self.hip[side] + trunk[:3, 3]
        return np.linalg.norm(self.ankles(side, feet) - hip, axis=1)

    def ankles(self, side, feet):
        """The `side` ankle's centre for sole poses (..., 4, 4), in their frame: (..., 3)."""
        feet = np.asarray(feet)
        return np.einsum("...ij,j->...i", feet[..., :3, :3], self.ankle[side]) + feet[..., :3, 3]
