"""The ball, a sphere of ball_radius on the ground: how near the flying foot's plate comes to it, how
far it reaches at a height, and how a foot that stands next to it rises without pushing it."""
import math

import numpy as np

from .geometry import pose_matrices, pose_matrix


def foot_ball_gap(feet, ball, robot, params, side):
    """Distance (m) from the ball (a sphere of ball_radius on the ground at ball (x, y)) to the flying
    foot's plate (side's FootPlate: sole_length x sole_width, from the sole up to sole_height) at each
    sole pose (N, 4, 4)."""
    feet = np.asarray(feet)
    plate = robot.plate(side)
    centre = np.array([ball[0], ball[1], params.ball_radius])
    half = np.array([plate.half_length, plate.half_width, plate.height / 2])
    local = np.einsum("nji,nj->ni", feet[:, :3, :3], centre[None, :] - feet[:, :3, 3])
    local -= np.array([plate.x, plate.y, half[2]])
    outside = np.maximum(np.abs(local) - half, 0.0)
    return np.linalg.norm(outside, axis=1) - params.ball_radius


_RAISED = {}        # raised_pose's last answers by their exact inputs (the search's path stage and the
RAISED_KEPT = 8     # plan it builds ask for the same raise): a pure function, so the same bits


def raised_pose(here, rise, ball, robot, params, side):
    """The foot lifted to `rise` above where it is, moved back along its own axis as far as it takes
    for the straight way up to keep ball_clearance from the ball (a ball just in front of the toe would
    be pushed by the rising foot; a foot standing nearer than that must not come nearer)."""
    here = np.array(here, float)
    key = (here.tobytes(), float(rise), np.asarray(ball[:2], float).tobytes(), robot.plate(side),
           params.ball_radius, params.ball_clearance)
    raised = _RAISED.get(key)
    if raised is None:          # (planners in two threads: each keeps its own answer)
        raised = _raised_pose(here, rise, ball, robot, params, side)
        if len(_RAISED) >= RAISED_KEPT:
            _RAISED.clear()
        _RAISED[key] = raised
    return raised.copy()


def _raised_pose(here, rise, ball, robot, params, side):
    raised = here.copy()
    raised[2] = rise
    back = -np.array([math.cos(raised[5]), math.sin(raised[5])])
    u = np.linspace(0.0, 1.0, 9)[1:]
    limit = None
    for _ in range(30):
        way = pose_matrices(here[None, :] + u[:, None] * (raised - here)[None, :])
        gap = foot_ball_gap(way, ball, robot, params, side)
        if limit is None:
            start = float(foot_ball_gap(pose_matrix(here)[None], ball, robot, params, side)[0])
            limit = min(params.ball_clearance, start - 0.002)
        if gap.min() >= limit:
            break
        raised[:2] += back * max(limit - gap.min(), 0.0) + back * 2e-3
    return raised


def ball_reach(sole_z, ball_radius, sole_height):
    """How far from its centre, horizontally, the ball reaches at the height of a foot plate whose sole
    is sole_z above the ground (the ball is round: less far near the ground). sole_z may be an array."""
    R = ball_radius
    h = np.minimum(np.asarray(sole_z) + sole_height, R)
    return np.sqrt(np.maximum(R * R - (R - h) ** 2, 0.0))
