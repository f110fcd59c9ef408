"""The robot YAML's kick section: every engine and stabilizer default scaled from the robot's proportions
(leg length, sole size, stance, ball radius, the servos' speed at the foot), each with its source."""
import math
from dataclasses import dataclass, fields
from typing import List, Optional, Tuple

from ..robot_config import GRAVITY
from .facts import RobotFacts
from .stance import KICK_CROUCH, SERVO_SPEED_FRACTION, kick_height, kick_trunk_height, plate_centre
from .values import num as _num

SERVO_LAG = 0.02    # s: the simulated servos' first-order lag (sim_servos: time step / position gain, 2 ms / 0.1)

JOINT_ZERO_ERROR = math.radians(1.5)   # rad: how far a servo's zero may be off (a team's calibration)


@dataclass
class Entry:
    key: str
    value: object
    comment: str


# rad: the maker's bound of the trunk's lean over the support foot (trunk_lean.py), a third of fall_tilt
MAX_TRUNK_LEAN = 0.2


def kick_entries(facts: RobotFacts, stance: float, ball_radius: float, v_servo: float, servo_joint: str,
                 pose_ahead: float = 0.0, top_speed: Optional[Tuple[float, str]] = None,
                 max_trunk_lean: float = MAX_TRUNK_LEAN) -> List[Entry]:
    """The kick section: every engine and stabilizer default, scaled from the robot, with its source.
    v_servo: servo_foot_speed's m/s, limited by servo_joint, with the flying sole pose_ahead m ahead;
    top_speed: (max_kick_speed, its comment) instead of the rule's (kick_speed.top_straight_speed);
    max_trunk_lean: the bound of the trunk's lean over the support foot (0: always upright)."""
    L, foot = facts.leg_length, facts.legs["left"].foot
    S = foot.length
    T = math.sqrt(L / GRAVITY)     # the leg's pendulum time: the robot's natural time scale
    face = foot.box_centre[2]
    e = []

    def add(key, value, comment):
        e.append(Entry(key, value, comment))
    add("engine_rate", 500, "Hz: the control rate on a robot")
    add("foot_rise", _num(0.13 * L), "0.13 x leg length %.3f m" % L)
    add("max_foot_rise", _num(0.21 * L), "0.21 x leg length: the highest the lifted foot may go")
    add("max_foot_tilt", 0.2, "rad the kicking foot may tilt about its contact face's normal")
    add("max_foot_turn", 1.05, "rad the foot may turn to kick with the other face than the 45 degree rule's")
    add("max_run_up_turn", 0.6, "rad the run-up to the ball may turn from the kick direction")
    add("max_trunk_drop", _num(0.08 * L), "0.08 x leg length: the trunk may go this far below trunk_height "
        "for a kick out of reach otherwise")
    add("max_trunk_turn", 0.3, "rad the support hip's yaw may turn the pelvis for such a kick")
    lean_bound = " (11 deg, a third of fall_tilt)" if max_trunk_lean == MAX_TRUNK_LEAN else ""
    add("max_trunk_lean", max_trunk_lean, "rad the trunk may roll toward the support foot where the support leg's "
        "hip and ankle roll cannot carry it upright" + lean_bound)
    add("foot_distance", _num(stance), "the standing stance (below)")
    add("windup_distance", _num(ball_radius + S / 3), "contact radius %.3f + a third of the sole length %.3f m"
        % (ball_radius, S))
    add("follow_through", _num(S / 6), "a sixth of the sole length")
    add("corridor_width", _num(1.25 * stance), "1.25 x the stance")
    add("trunk_height", _num(kick_trunk_height(facts)), "base_link above the support sole: hips %.2f x leg "
        "length above it (%.3f m hip drop + %.2f x %.3f m)" % (KICK_CROUCH, facts.hip_drop, KICK_CROUCH, L))
    add("trunk_pitch", 0.0, "rad: upright")
    add("trunk_speed", _num(0.165 * v_servo, 3), "0.165 x the servos' foot speed at the kick pose %.3f m/s" % v_servo)
    add("foot_speed", _num(0.5 * v_servo, 3), "0.5 x the servos' foot speed at the kick pose")
    add("min_phase_time", _num(0.4 * T, 3), "s: 0.4 x the leg's pendulum time sqrt(L/g) = %.3f s" % T)
    add("settle_time", _num(1.0 * T, 3), "s: the leg's pendulum time sqrt(L/g)")
    add("servo_lag", SERVO_LAG, "s the servos follow a joint goal late: the simulation's (time step / position gain); "
        "measure yours (a goal step's 63 % rise time plus the bus's delay)")
    add("kick_speed_gain", 1.0, "ball speed per foot speed at contact (measure it: kick_benchmark's v got/asked)")
    if top_speed is None:
        add("max_kick_speed", _num(1.25 * v_servo, 2), "m/s: 1.25 x the servos' foot speed at the kick pose (the "
            "kick also turns the foot and moves the trunk); the straight kicks in front of each foot plan at it")
    else:
        add("max_kick_speed", *top_speed)
    add("max_foot_speed", _num(1.65 * v_servo, 3), "m/s: 1.65 x %.3f m/s, the flying foot's forward speed at the kick "
        "pose%s with no joint above %g of its URDF <limit velocity> (%s limits it)"
        % (v_servo, " (the sole %.3f m ahead: the IK reaches it there)" % pose_ahead if pose_ahead else "",
           SERVO_SPEED_FRACTION, servo_joint))
    add("ball_deceleration", 0.3, "m/s^2 a rolling ball slows down on the field (the simulation's grass; measure "
        "it on yours)")
    add("ball_roll_gain", 0.46, "a kicked ball rolls on at ball_roll_gain x its kick speed + ball_roll_offset (the "
        "kid humanoid's kicks in the simulation; measure yours: kick_benchmark --rolling's rolled/asked)")
    add("ball_roll_offset", 0.24, "m/s")
    add("kick_height", _num(kick_height(facts, ball_radius)), "ball radius %.3f - height %.4f m of the foot box's centre above the "
        "sole: the toe's face meets the ball's equator" % (ball_radius, face))
    add("ball_radius", _num(ball_radius), "m: the ball (--ball-radius)")
    add("contact_radius", _num(ball_radius), "the ball radius: the foot's edge meets the ball's equator")
    add("contact_margin", _num(0.22 * S), "0.22 x the sole length: constant foot speed this far either side of the "
        "contact")
    add("min_leg_distance", 0.01, "m the legs' collision geometry keeps apart")
    add("joint_zero_error", _num(JOINT_ZERO_ERROR, 3), "rad a servo's zero may be off (%.1f deg, a team's calibration): the plans whose legs keep 3 standard deviations of what such errors do to their distance are preferred; measure yours" % math.degrees(JOINT_ZERO_ERROR))
    add("ball_clearance", 0.01, "m the lifted foot keeps from the ball before the kick")
    add("ground_clearance", _num(0.035 * L), "0.035 x leg length: the swinging foot's plate keeps this far above "
        "the ground (a 2 degree error of the leg, at the foot)")
    add("servo_speed_fraction", SERVO_SPEED_FRACTION, "of each joint's URDF velocity limit the plans may use")
    add("min_contact_speed_fraction", 0.8, "a kick whose foot the servos slow below this at contact is not planned")
    add("joint_limit_margin", 0.05, "rad from the URDF's joint limits")
    add("fall_tilt", 0.6, "rad of torso tilt: the kick is given up as fallen")
    cx = plate_centre(facts)[0]     # the ball's x counts from base_footprint, between the sole frames
    add("kickable_x", [_num(cx - 0.28 * S), _num(1.06 * L)], "m: from 0.28 sole lengths behind the sole centre%s to "
        "1.06 leg lengths ahead" % (" (%.3f m ahead of the sole frames)" % cx if abs(cx) >= 5e-4 else ""))
    add("kickable_y", _num(0.8 * L), "m either side: 0.8 x leg length")
    add("stabilizer", "closed_loop", "none, open_loop or closed_loop")
    add("stabilizing_point_x", 0.0, "m: CoM target from the support foot plate's centre")
    add("stabilizing_point_y", 0.0, "m")
    add("com_rate", 1.5, "1/s: open loop, the CoM error decays at this rate")
    for axis in ("x", "y"):
        add("cop_%s_p" % axis, 0.02, "CoP PID %s: m of trunk per m of CoP error" % axis)
        add("cop_%s_i" % axis, 0.05, "")
        add("cop_%s_d" % axis, 0.0, "")
    add("pid_limit", _num(0.08 * L), "m: 0.08 x leg length")
    add("max_com_offset", _num(0.16 * L), "m: 0.16 x leg length, the open loop's largest trunk shift")
    add("cop_filter_hz", _num(0.4 / T, 2), "Hz: 0.4 / the leg's pendulum time")
    add("pressure_timeout", 0.05, "s")
    add("use_imu", True, "")
    add("imu_angle_gain", _num(0.13 * L), "m/rad: 0.13 x leg length")
    add("imu_rate_gain", _num(0.013 * L), "m s/rad: 0.013 x leg length")
    add("imu_ankle_gain", 0.6, "fraction of the measured lean the support ankle turns back")
    add("imu_ankle_damping", _num(0.25 * T, 3), "s: 0.25 x the leg's pendulum time sqrt(L/g)")
    add("feedback_ramp", 0.05, "s")
    add("capture_abort", True, "closed loop: the capture point past the support sole gives the kick up, foot down")
    add("capture_margin", _num(0.2 * foot.width, 3), "m past the sole's edge: 0.2 x the sole's width %.3f m" % foot.width)
    add("capture_time", _num(0.1 * T, 3), "s: 0.1 x the leg's pendulum time sqrt(L/g)")
    add("capture_filter_hz", _num(2.0 / T, 1), "Hz: 2 / the leg's pendulum time")
    add("support_yaw", True, "the flying foot turned back by the support foot's turn on the ground")
    add("max_support_yaw", 0.15, "rad: the largest turn taken back")
    add("support_yaw_filter_hz", 5.0, "Hz: the IMU's orientation below this, its gyro above")
    add("support_yaw_lead", 0.03, "s: the turn taken back this far ahead (the servos' delay)")
    # joint zeros off by JOINT_ZERO_ERROR in the hip and ankle roll stand a sole 2 x that tilted (sole_flattening.py)
    tilt = 2 * JOINT_ZERO_ERROR
    add("flatten_rate", _num(tilt / (foot.sensor_y * 2.5 * T), 3), "rad/s per m of CoP error: a CoP on the cleats' "
        "line (%.3f m out) turns the support foot by %.1f deg (hip and ankle roll zeros %.1f deg off) in 2.5 x the leg's "
        "pendulum time" % (foot.sensor_y, math.degrees(tilt), math.degrees(JOINT_ZERO_ERROR)))
    add("flatten_limit", _num(2 * tilt, 3), "rad: both legs' hip and ankle roll zeros %.1f deg off"
        % math.degrees(JOINT_ZERO_ERROR))
    return e


def known_kick_keys():
    """The kick parameters the package knows (the engine's and the stabilizer's, and the control rate)."""
    from ..kick_params import KickParams
    from ..stabilizer import StabilizerParams
    return {f.name for cls in (KickParams, StabilizerParams) for f in fields(cls)} | {"engine_rate"}
