"""The flying foot swung through the contact: a kick the servos' speed limits stop (a joint, mostly the
knee, at its limit through the constant-speed stretch: the foot would meet the ball slower than
min_contact_speed_fraction of the speed planned) is tried again with the foot turning about the vertical
through its contact point while it runs through the stretch.

The contact point runs as before, straight along the kick direction at the kick's speed, and the
contact face is square to the kick direction at the contact's middle; what changes is how the leg
makes that motion: a turn of the foot about its contact point moves the ankle sideways, so the leg's
length (the knee) and its swing (the hip pitch) change less for the same speed of the point that
meets the ball. The swing rate (rad/s) is the one of a few, up to max_swing_turn of the face's turn at
the stretch's ends, whose largest joint speed against its limit over the stretch is least (the robot
model's IK); the face then meets a ball a little off the plan's place (the stretch's ends) at most
max_swing_turn off square. The run-up brings the foot's turn up to the swing rate from rest as it
brings the foot to speed (the same quintic), the follow-through brings it to rest.

The geometry here (KickGeometry.kick_poses and KickKeyframes take it from the geometry's swing); the
search's retries with it: swing_retries.py.
"""
import math

import numpy as np


def swung(pose, point, angle):
    """The sole pose (6-vector) turned by `angle` (rad) about the vertical through `point` (x, y in the
    support sole frame): roll-pitch-yaw turn about the frame's z is a change of yaw."""
    out = np.array(pose, float)
    c, s = math.cos(angle), math.sin(angle)
    r = out[:2] - np.asarray(point, float)
    out[:2] = np.asarray(point, float) + np.array([c * r[0] - s * r[1], s * r[0] + c * r[1]])
    out[5] += angle
    return out


def swing_angles(swing, times):
    """The foot's turn (rad) at the kick's four poses for a swing rate (rad/s) through the stretch and
    the kick phase's (accelerate, constant speed, stop) times: zero at the stretch's middle, the rate
    through the stretch, reached from rest over the run-up and brought to rest in the follow-through
    (each a quintic from or to rest: half the rate times the time)."""
    accelerate, stretch, stop = times
    return {"ready": -swing * (stretch + accelerate) / 2, "contact_in": -swing * stretch / 2,
            "contact_out": swing * stretch / 2, "end": swing * (stretch + stop) / 2}


def stretch_points(geometry, params, ready_point=None):
    """Where the contact point is at the kick's four poses (x, y in the support sole frame); at the
    kick-ready pose `ready_point` (default: the geometry's own)."""
    p, d = params, geometry.direction
    return {"ready": geometry.ready_point if ready_point is None else ready_point, "contact_in": geometry.contact_point - p.contact_margin * d,
            "contact_out": geometry.contact_point + p.contact_margin * d,
            "end": geometry.contact_point + (p.contact_margin + p.follow_through) * d}


def swing_poses(geometry, poses, params, times, ready_point=None):
    """The kick's poses (KickGeometry.kick_poses' dict) with the foot turned about its contact point as
    the geometry's swing has it, for the kick phase's times (keyframes.kick_times); the same dict for
    no swing. ready_point: the contact point at the kick-ready pose (default: the geometry's)."""
    if not geometry.swing:
        return poses
    points = stretch_points(geometry, params, ready_point)
    angles = swing_angles(geometry.swing, times)
    return {name: swung(pose, points[name], angles[name]) for name, pose in poses.items()}


def stretch_velocities(geometry, poses, params):
    """The sole's velocity (6-vector: x, y, z, roll, pitch, yaw rates) entering and leaving the
    constant-speed stretch: the contact point's along the kick direction, plus the swing's turn about
    it (the same vector twice for no swing)."""
    v = np.concatenate([geometry.foot_velocity * geometry.direction, [0.0, 0.0, 0.0, 0.0]])
    if not geometry.swing:
        return v, v
    points = stretch_points(geometry, params)
    ends = []
    for name in ("contact_in", "contact_out"):
        r = np.asarray(poses[name], float)[:2] - points[name]
        w = v.copy()
        w[:2] += geometry.swing * np.array([-r[1], r[0]])
        w[5] = geometry.swing
        ends.append(w)
    return ends[0], ends[1]
