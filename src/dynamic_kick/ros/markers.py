"""rviz markers of what the kick plans (ball, direction, kick-ready point, foot and trunk splines,
support polygon, the contact point, a rolling ball's predicted path) and measures (centre of mass,
centre of pressure, stabilizer target)."""
import math

import numpy as np
from geometry_msgs.msg import Point, Vector3
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from .conversions import point_msg

NS = "dynamic_kick"


def _marker(frame, stamp, mid, mtype, rgba, scale):
    m = Marker()
    m.header.frame_id, m.header.stamp = frame, stamp
    m.ns, m.id, m.type, m.action = NS, mid, mtype, Marker.ADD
    m.pose.orientation.w = 1.0
    # re-transformed at every rviz frame: the markers stay on the support sole although the fixed
    # frame base_footprint (midway between the soles) moves while the flying foot swings
    m.frame_locked = True
    m.color = ColorRGBA(*rgba)
    m.scale = Vector3(*scale)
    return m


def plan_markers(plan, frame, stamp, robot, contact_radius=0.07):
    """Everything the plan decided, in the support sole frame. contact_radius: the ball's centre to the
    foot's edge at contact (the engine's parameter)."""
    out = MarkerArray()
    r = plan.goal
    ball = _marker(frame, stamp, 0, Marker.SPHERE, (1.0, 0.5, 0.0, 0.8), (0.14, 0.14, 0.14))
    ball.pose.position = point_msg([plan.ball[0], plan.ball[1], 0.07])
    out.markers.append(ball)
    arrow = _marker(frame, stamp, 1, Marker.ARROW, (0.1, 0.4, 1.0, 1.0), (0.01, 0.02, 0.02))
    tip = plan.ball + 0.25 * plan.direction
    arrow.points = [point_msg([plan.ball[0], plan.ball[1], 0.07]), point_msg([tip[0], tip[1], 0.07])]
    out.markers.append(arrow)
    ready = _marker(frame, stamp, 2, Marker.CUBE, (1.0, 0.0, 0.0, 1.0), (0.02, 0.02, 0.02))
    ready.pose.position = point_msg([plan.kick_ready_point[0], plan.kick_ready_point[1], 0.012])
    out.markers.append(ready)
    for mid, spline, rgba in ((3, plan.foot, (0.0, 0.9, 0.2, 1.0)), (4, plan.trunk, (0.8, 0.2, 0.9, 1.0))):
        line = _marker(frame, stamp, mid, Marker.LINE_STRIP, rgba, (0.006, 0, 0))
        # sampled at once (numpy): made in the goal thread as the kick starts, beside the control loop
        line.points = [Point(x, y, z) for x, y, z in
                       spline.sample_array(np.linspace(plan.start_time, plan.end_time, 120))[:, :3].tolist()]
        out.markers.append(line)
    poly = _marker(frame, stamp, 5, Marker.LINE_STRIP, (1.0, 1.0, 0.0, 1.0), (0.003, 0, 0))
    fl, fr, bl, br = robot.plate(plan.support).corners()       # the support foot's plate, in its sole frame
    poly.points = [Point(x, y, 0.001) for x, y in (fl, fr, br, bl, fl)]
    out.markers.append(poly)
    text = _marker(frame, stamp, 6, Marker.TEXT_VIEW_FACING, (1, 1, 1, 1), (0, 0, 0.03))
    text.pose.position = point_msg([plan.ball[0], plan.ball[1], 0.2])
    text.text = "%s foot, %.1f m/s, %.0f deg" % (plan.kicking_foot, r.kick_speed, math.degrees(r.kick_yaw))
    if r.kick_distance > 0:
        text.text = "%s foot, %.1f m, %.0f deg" % (plan.kicking_foot, r.kick_distance, math.degrees(r.kick_yaw))
    out.markers.append(text)
    # where the foot meets the ball (the ball's surface, at its equator)
    contact = plan.ball - contact_radius * plan.direction
    point = _marker(frame, stamp, 7, Marker.SPHERE, (1.0, 1.0, 0.2, 1.0), (0.025, 0.025, 0.025))
    point.pose.position = point_msg([contact[0], contact[1], 0.07])
    out.markers.append(point)
    # a rolling ball: its predicted path from the goal until the contact (orange line, the ball's place
    # now as a small sphere), in the support sole's frame like the rest
    path = _marker(frame, stamp, 8, Marker.LINE_STRIP, (1.0, 0.6, 0.1, 1.0), (0.008, 0, 0))
    now = _marker(frame, stamp, 9, Marker.SPHERE, (1.0, 0.5, 0.0, 0.4), (0.14, 0.14, 0.14))
    motion = plan.ball_motion
    if motion is None or plan.footprint is None:
        path.action = now.action = Marker.DELETE
    else:
        def in_support(xy):
            p = plan.footprint @ np.array([xy[0], xy[1], 0.0, 1.0])
            return point_msg([p[0], p[1], 0.07])
        path.points = [in_support(xy) for xy in motion.path(plan.t_contact, 40)]
        now.pose.position = in_support(motion.position_at(motion.t0))
    out.markers += [path, now]
    return out



def live_markers(cmd, frame, stamp):
    """What the stabilizer sees and wants, projected on the ground of the support sole."""
    out = MarkerArray()
    for mid, xy, rgba in ((10, cmd.com, (0.0, 1.0, 1.0, 1.0)), (11, cmd.cop, (1.0, 0.0, 1.0, 1.0)),
                          (12, cmd.stabilizer_target, (1.0, 1.0, 1.0, 1.0))):
        m = _marker(frame, stamp, mid, Marker.SPHERE, rgba, (0.02, 0.02, 0.02))
        if xy is None:
            m.action = Marker.DELETE
        else:
            m.pose.position = point_msg([xy[0], xy[1], 0.002])
        out.markers.append(m)
    return out


def clear_markers():
    m = Marker()
    m.ns, m.action = NS, Marker.DELETEALL
    return MarkerArray(markers=[m])
