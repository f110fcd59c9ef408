"""How fast the trunk may shift over the support foot and back: the ZMP's room at the support foot.

A rest-to-rest quintic over d in T peaks at 10 / sqrt(3) d / T^2 of acceleration; the linear inverted
pendulum's ZMP (the CoM less z / g times its acceleration) then runs that times z / g past the CoM. Where
the CoM stops over the support foot (trunk_to_support) or starts from it (trunk_back), the ZMP runs past
the stabilizing point toward the support foot's outer edge. It must stay `zmp_margin` inside the edge
of the foot's contact region (the plate and the pressure cleats' rectangle, the smaller): the margin is
the CoM the model does not know — a robot whose joint zeros are off stands with its support sole tilted
(the other foot holds it), and the sole goes flat, rolling the robot outward, just as the trunk stops
over it; its masses and centres of mass are not the URDF's. A shift that stops harder than that room
allows tips such a robot over the sole's edge before the foot has lifted. Plain Python.
"""
import math

import numpy as np

from .robot_config import GRAVITY

QUINTIC_PEAK = 10.0 / math.sqrt(3.0)     # a rest-to-rest quintic's peak acceleration, x d / T^2


def stabilizing_target(robot, params, support):
    """The CoM's target (x, y) in the support sole frame: the stabilizing point from the support foot
    plate's centre."""
    return robot.plate(support).centre + np.array([params.stabilizing_point_x, params.stabilizing_point_y])


def edge_distance(robot, support, point, direction):
    """How far from point (x, y, support sole frame) along the unit direction the support foot's contact
    region ends: the plate, within it the cleats' rectangle (both about the plate's centre)."""
    plate = robot.plate(support)
    hx, hy = min(plate.half_length, robot.cleat_x), min(plate.half_width, robot.cleat_y)
    rel = np.asarray(point, float) - plate.centre
    out = math.inf
    for r, u, h in ((rel[0], direction[0], hx), (rel[1], direction[1], hy)):
        if abs(u) > 1e-9:
            out = min(out, (h - r * math.copysign(1.0, u)) / abs(u))
    return max(out, 0.0)


def shift_time(robot, params, support, start_xy, end_xy, height, stops_over_support=True):
    """The shortest rest-to-rest time (s) for a trunk shift from start_xy to end_xy (support sole frame)
    at `height` (the CoM's, or base_link's: higher is safer) that keeps the ZMP zmp_margin inside the
    support foot's edge where the shift stops over it (trunk_to_support) or, stops_over_support False,
    starts from it (trunk_back). The room is at least a quarter of the edge's distance: a margin that
    takes the whole foot is the YAML's mistake, not a reason to stand still. 0 with zmp_margin 0."""
    if params.zmp_margin <= 0.0:
        return 0.0
    move = np.asarray(end_xy, float) - np.asarray(start_xy, float)
    d = float(np.linalg.norm(move))
    if d < 1e-6:
        return 0.0
    # the ZMP runs ahead of the move as it stops, behind it as it starts: toward the foot's outer edge
    direction = move / d if stops_over_support else -move / d
    edge = edge_distance(robot, support, stabilizing_target(robot, params, support), direction)
    room = max(edge - params.zmp_margin, 0.25 * edge, 1e-3)
    return math.sqrt(QUINTIC_PEAK * d * max(height, 0.0) / (GRAVITY * room))
