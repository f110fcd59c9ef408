"""The kick engine's parameters (the dynamic_reconfigure `engine` group; defaults from the robot YAML's
`kick:` section)."""
from dataclasses import dataclass, fields
from typing import Tuple


@dataclass
class KickParams:
    foot_rise: float = 0.05
    max_foot_rise: float = 0.08          # the lifted foot may rise up to this on its way to the ball
    max_foot_tilt: float = 0.2           # rad the kicking foot may tilt about its contact face's normal
    max_foot_turn: float = 1.05          # rad the foot may turn to kick with its other face (the 45
                                         # degree rule's face first; near 45 deg both are as easy)
    max_run_up_turn: float = 0.6         # rad the run-up to the ball may turn from the kick direction
                                         # (a kick-ready point off Eq. (2)'s line: clear of the support
                                         # leg, nearer the hip); the contact stays along the direction
    max_trunk_drop: float = 0.03         # m the trunk may go below trunk_height for a kick the legs
                                         # cannot reach otherwise (the search's last pass)
    max_trunk_turn: float = 0.3          # rad the support leg's hip yaw may turn the pelvis in that pass
                                         # (the flying leg's hip forward: the thighs pass each other)
    max_trunk_lean: float = 0.2          # rad the trunk may roll toward the support foot in single support
                                         # where the support leg's joints need it (trunk_lean.py); 0: upright
    max_com_shift: float = 0.5           # of the way from the stabilizing point to the support sole's edge,
                                         # toward the ball, the CoM may be held over in single support for a
                                         # kick the flying leg cannot reach otherwise (the search's late
                                         # passes: com_shift.py); 0: never
    max_swing_turn: float = 0.1          # rad the foot may turn about its contact point through the
                                         # constant-speed stretch, either side of square at the contact's
                                         # middle, for a kick the servos' speed limits stop otherwise (the
                                         # search's last retries: contact_swing.py); 0: never
    com_margin: float = 0.25             # of the cleats' half extents: in the kick's poses (the trunk held
                                         # as through the kick) the planned CoM keeps this far inside the
                                         # support foot's cleats, room for the stabilizer to put the centre
                                         # of pressure past it (com_shift.com_verdict); 0: no check
    foot_distance: float = 0.16
    windup_distance: float = 0.13
    follow_through: float = 0.03
    corridor_width: float = 0.20
    trunk_height: float = 0.39
    trunk_pitch: float = 0.0
    trunk_speed: float = 0.2
    foot_speed: float = 0.6
    min_phase_time: float = 0.08
    settle_time: float = 0.2
    servo_lag: float = 0.02              # s the servos follow a joint goal late (their position loop's lag
                                         # and the bus): the goals are the plan's this far ahead, so the legs
                                         # move on the plan's time and the foot meets the ball when planned
    kick_speed_gain: float = 1.0
    max_kick_speed: float = 1.5          # the fastest ball the robot's servos manage (simulation)
    max_foot_speed: float = 2.0          # the leg servos' limit at the foot
    stabilizing_point_x: float = 0.0
    stabilizing_point_y: float = 0.0
    kick_height: float = 0.058           # sole height while kicking: the toe's face meets the ball's equator
    ball_radius: float = 0.07
    contact_radius: float = 0.07         # ball centre to the foot's edge at contact, horizontally
    contact_margin: float = 0.04         # the foot runs at constant speed this far either side of contact
    min_leg_distance: float = 0.01       # the legs keep this far apart (m; the URDF's collision geometry)
    joint_zero_error: float = 0.026      # rad a servo's zero may be off (its calibration): a plan is preferred whose
                                         # legs keep 3 standard deviations of what such errors do to their
                                         # distance (zero_errors.py); 0: off
    ball_clearance: float = 0.01         # the lifted foot keeps this far from the ball until the kick
    ground_clearance: float = 0.0132     # the swinging foot's plate keeps this far above the ground
    servo_speed_fraction: float = 0.9    # joints may move at most this fraction of their speed limit
    min_contact_speed_fraction: float = 0.8  # reject kicks whose foot the servos slow more at contact
    min_torque_pace: float = 0.6         # reject kicks whose run-up needs more than 1/this^2 the acceleration
                                         # the leg joints' torque gives (URDF effort, inertia, gravity)
    fall_tilt: float = 0.6               # torso tilt (rad) at which a running kick is given up as fallen
    joint_limit_margin: float = 0.05     # planned joints keep this far from their limits (rad): room
                                         # for the stabilizer's corrections
    # lower_foot ends on the flying foot's load (touchdown.py), within these bounds
    touchdown_load: float = 0.15         # of the robot's weight on the flying foot's cells: it is down
    touchdown_depth: float = 0.015       # m the foot may go on down past the plan's end
    touchdown_speed: float = 0.05        # m/s it goes on down at
    touchdown_wait: float = 0.1          # s it waits at that depth for a load before the trunk goes back
    ball_deceleration: float = 0.3       # m/s^2 a rolling ball slows down on the field (ball_motion.py)
    ball_roll_gain: float = 0.46         # a kicked ball rolls on at ball_roll_gain x its kick speed
    ball_roll_offset: float = 0.24       # + this (m/s) once it stops sliding (kick_distance; measured)
    kickable_x: Tuple[float, float] = (-0.05, 0.40)
    kickable_y: float = 0.30

    @classmethod
    def from_dict(cls, values):
        names = {f.name for f in fields(cls)}
        kwargs = {k: (tuple(v) if isinstance(v, list) else v) for k, v in values.items() if k in names}
        return cls(**kwargs)
