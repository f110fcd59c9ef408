"""A foot's plate -- its collision box, sole_length x sole_width, from the sole plane up to sole_height --
in its sole frame: its centre, corners and faces, for every check and plan that needs the foot's shape.

The sole frame (the frame of every foot pose, the IK's and the trunk's) lies on the plate's bottom, but
not necessarily at its centre: a REP 120 sole frame under the ankle has the plate reaching ahead of it
and outward. The YAML's sole.centre_x (ahead) and sole.centre_y (outward: +y of the left sole frame, -y
of the right one) give the plate's centre in the sole frame; 0, 0 is a plate centred on it.
"""
import math
from dataclasses import dataclass

import numpy as np

OUTWARD = {"left": 1.0, "right": -1.0}   # the sign of a sole frame's y that points away from the other foot


@dataclass(frozen=True)
class FootPlate:
    x: float              # the plate's centre in the sole frame (m)
    y: float
    half_length: float
    half_width: float
    height: float         # the plate's top above the sole plane

    @classmethod
    def of(cls, robot, side: str) -> "FootPlate":
        """The plate of that foot ("left" or "right") of a RobotConfig."""
        # + 0.0: a centred right plate's y is 0.0, not -0.0 (a -0.0 moved the centred robots' plans in
        # their last bits)
        return cls(robot.sole_centre_x, OUTWARD[side] * robot.sole_centre_y + 0.0, robot.sole_length / 2,
                   robot.sole_width / 2, robot.sole_height)

    @property
    def centre(self) -> np.ndarray:
        return np.array([self.x, self.y])

    def corners(self):
        """The bottom's corners (x, y), FL FR BL BR (FootPressure's order)."""
        return self.inset(self.half_length, self.half_width)

    def inset(self, x: float, y: float):
        """Points at (+-x, +-y) from the plate's centre, FL FR BL BR (the pressure sensors at cleat_x, cleat_y)."""
        return [(self.x + x, self.y + y), (self.x + x, self.y - y), (self.x - x, self.y + y), (self.x - x, self.y - y)]

    def face_point(self, face: str, kick_yaw: float, along: float = 0.0):
        """The middle of a face's bottom edge moved `along` it: the toe's ("front") or, for "side", the
        side facing the kick direction (kicking to the left, yaw > 0, pushes with the left side)."""
        if face == "front":
            return (self.x + self.half_length, self.y + along)
        return (self.x + along, self.y + math.copysign(self.half_width, kick_yaw))

    def lowest(self, feet):
        """The lowest point's height of the plate's bottom at each sole pose (N, 4, 4): its lowest corner."""
        feet = np.asarray(feet)
        return (feet[:, 2, 3] + feet[:, 2, 0] * self.x + feet[:, 2, 1] * self.y
                - np.abs(feet[:, 2, 0]) * self.half_length - np.abs(feet[:, 2, 1]) * self.half_width)
