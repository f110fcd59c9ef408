"""The robot's poses for its YAML, from the IK (dynamic_kick.kinematics.Kinematics, the C++ library's
binding): the standing pose (the hips a crouch ratio of the leg length above the soles, the soles at a
stance derived from the hip distance and the sole's width) and the kick pose, where the servos' speed
limits give the flying foot's speed."""
import math

import numpy as np

from ..robot_config import Leg, RobotConfig
from .facts import RobotFacts
from .urdf_tree import RobotYamlError
from .values import num

STANDING_CROUCH = 0.92     # standing: hip pitch axis this fraction of the leg length above the soles
KICK_CROUCH = 0.84         # kicking: lower, the support knee bent more (reach for the flying foot)
SERVO_SPEED_FRACTION = 0.9   # KickParams.servo_speed_fraction: the plans use this much of each joint's limit


def soles_off_the_boxes(facts: RobotFacts) -> float:
    """m by which the feet's boxes lie further apart than the sole frames (a sole frame under the ankle of
    a foot that reaches outward)."""
    return facts.legs["left"].foot.box_centre[1] - facts.legs["right"].foot.box_centre[1]


def plate_centre(facts: RobotFacts):
    """(ahead, outward) m of the feet's boxes' centre in their sole frames (the YAML's sole.centre_x,
    centre_y): the mean of the two feet, the right foot's y mirrored."""
    lc, rc = facts.legs["left"].foot.box_centre, facts.legs["right"].foot.box_centre
    return (lc[0] + rc[0]) / 2, (lc[1] - rc[1]) / 2


def standing_stance(facts: RobotFacts) -> float:
    """m between the sole frames standing: the feet's boxes the hip distance plus half the sole's width
    apart (at least 1.25 widths), less soles_off_the_boxes."""
    foot = facts.legs["left"].foot
    return max(facts.hip_distance + foot.width / 2, 1.25 * foot.width) - soles_off_the_boxes(facts)


def hip_stance(facts: RobotFacts) -> float:
    """m between the sole frames with the feet's boxes under the hips (at least 1.25 widths apart): the
    maker's narrower stance where standing_stance's plans no straight kick (writer.make_robot_yaml)."""
    return max(facts.hip_distance, 1.25 * facts.legs["left"].foot.width) - soles_off_the_boxes(facts)


def standing_trunk_height(facts: RobotFacts) -> float:
    return facts.hip_drop + STANDING_CROUCH * facts.leg_length


def kick_trunk_height(facts: RobotFacts) -> float:
    return facts.hip_drop + KICK_CROUCH * facts.leg_length


def kick_height(facts: RobotFacts, ball_radius: float) -> float:
    """The sole's height when the foot box's middle meets the ball's equator."""
    return ball_radius - facts.legs["left"].foot.box_centre[2]


def standing_config(facts: RobotFacts, stance: float, trunk_height: float) -> RobotConfig:
    legs = {s: Leg(side=s, sole=lg.foot.sole, toe=lg.foot.toe, joints=list(lg.joints), cleats=list(lg.foot.sensors))
            for s, lg in facts.legs.items()}
    foot = facts.legs["left"].foot
    cx, cy = (num(v) for v in plate_centre(facts))
    return RobotConfig(base_link=facts.base_link, base_footprint=facts.footprint, imu_frame=facts.imu, legs=legs,
                       sole_length=foot.length, sole_width=foot.width, sole_height=foot.height,
                       cleat_x=foot.sensor_x, cleat_y=foot.sensor_y, trunk_height=trunk_height,
                       foot_distance=stance, standing_joints={}, torso=facts.torso, sole_centre_x=cx,
                       sole_centre_y=cy)


def standing_pose(facts: RobotFacts, urdf_xml: str, stance: float, trunk_height: float):
    """(joint angles, CoM (x, y, z) relative to the soles' midpoint, total mass from the IK library):
    both soles flat at +-stance/2, base_link trunk_height above them and upright."""
    from ..kinematics import IKError, Kinematics
    kin = Kinematics(standing_config(facts, stance, trunk_height), urdf_xml)
    trunk, flying = np.eye(4), np.eye(4)
    trunk[:3, 3] = (0.0, -stance / 2, trunk_height)      # base_link in the left sole's frame
    flying[1, 3] = -stance
    try:
        joints = kin.solve("left", trunk, flying)
    except IKError as e:
        raise RobotYamlError("the IK cannot stand the robot with base_link %.3f m above soles %.3f m apart: %s"
                             % (trunk_height, stance, e)) from None
    com, mass = kin.ik.centre_of_mass(joints)
    return joints, np.array(com) - np.array([0.0, 0.0, -trunk_height]), mass


class KickPoseUnreachable(RobotYamlError):
    """The flying leg cannot hold its sole level beside the support foot at the stance (servo_foot_speed)."""


KICK_POSE_AHEAD = (0.0, 0.25, 0.5)   # sole lengths: where the kick pose's flying sole is tried, in turn


def servo_foot_speed(facts: RobotFacts, urdf_xml: str, stance: float, trunk_height: float, kick_height: float):
    """(m/s, joint, m ahead): how fast the servos move the flying foot forward at the kick pose -- support
    foot flat under an upright trunk at trunk_height, the flying sole level beside it (stance) at
    kick_height -- with no joint above SERVO_SPEED_FRACTION of its URDF velocity limit; the joint that
    limits it; and how far ahead of the support sole the flying sole is. That is 0 unless the IK cannot
    reach it there: a small robot's leg may have to fold beyond its ankle's range to lift the foot to a
    big ball's equator right beside the other, and the foot meets the ball ahead anyway
    (KICK_POSE_AHEAD)."""
    from ..kinematics import IKError, Kinematics
    kin = Kinematics(standing_config(facts, stance, trunk_height), urdf_xml)
    limits = dict(zip(kin.joint_names, kin.speed_limits))
    trunk = np.eye(4)
    trunk[2, 3] = trunk_height

    def flying_joints(x):
        flying = np.eye(4)
        flying[:3, 3] = (x, -stance, kick_height)
        return kin.solve("left", trunk, flying)
    h, first_error = 1e-4, None
    for ahead in (f * facts.legs["left"].foot.length for f in KICK_POSE_AHEAD):
        try:
            a, b = flying_joints(ahead - h), flying_joints(ahead + h)
            break
        except IKError as e:
            first_error = first_error or e
    else:
        raise KickPoseUnreachable("the IK cannot reach the kick pose (trunk %.3f m up, flying sole %.3f m up, %.3f m "
                             "aside, up to %.2f sole lengths ahead): %s"
                             % (trunk_height, kick_height, stance, KICK_POSE_AHEAD[-1], first_error)) from None
    best, joint = math.inf, ""
    for name in facts.legs["right"].joints:
        rate = abs(b[name] - a[name]) / (2 * h)          # rad per m of foot travel
        if rate > 1e-6 and SERVO_SPEED_FRACTION * limits[name] / rate < best:
            best, joint = SERVO_SPEED_FRACTION * limits[name] / rate, name
    if not math.isfinite(best):
        raise RobotYamlError("the right leg's joints have no <limit velocity=...>: the servos' speed scales the "
                             "kick's speeds")
    return best, joint, ahead
