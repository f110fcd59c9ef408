# The kid-size humanoid of kid_humanoid.urdf: its frames, leg joints, default standing pose and kick
# defaults. Another humanoid with 6-DoF legs works by swapping this file and the URDF.
frames:
  base_link: base_link            # REP 120 trunk frame (the URDF root, massless)
  base_footprint: base_footprint  # published by base_footprint_publisher, not in the URDF
  imu: imu_link

# Leg joints from hip to ankle: hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll.
legs:
  left:
    sole: l_sole
    toe: l_toe
    joints: [LHipYaw, LHipRoll, LHipPitch, LKnee, LAnklePitch, LAnkleRoll]
    # strain gauges, in FootPressure order: front-left, front-right, back-left, back-right
    cleats: [l_cleat_fl, l_cleat_fr, l_cleat_bl, l_cleat_br]
  right:
    sole: r_sole
    toe: r_toe
    joints: [RHipYaw, RHipRoll, RHipPitch, RKnee, RAnklePitch, RAnkleRoll]
    cleats: [r_cleat_fl, r_cleat_fr, r_cleat_bl, r_cleat_br]

# The sole: the plate's size, its centre in the sole frame, and where its four cleats sit, (+-cleat_x,
# +-cleat_y) from that centre.
sole:
  length: 0.18
  width: 0.106
  height: 0.016     # top of the foot plate above the sole plane
  centre_x: 0.0     # the plate's centre ahead of the sole frame ...
  centre_y: 0.0     # ... and outward of it (the left foot's +y, the right's -y)
  cleat_x: 0.085
  cleat_y: 0.045

# Default standing pose: soles 0.16 m apart (hips 0.11 m apart, so each leg rolls out by 0.081 rad),
# base_link 0.42 m above the soles, trunk upright. Joints not listed stand at 0.
standing:
  trunk_height: 0.42
  foot_distance: 0.16
  joints:
    LHipRoll: 0.0807
    LHipPitch: -0.4179
    LKnee: 0.8331
    LAnklePitch: -0.4153
    LAnkleRoll: -0.0807
    RHipRoll: -0.0807
    RHipPitch: -0.4179
    RKnee: 0.8331
    RAnklePitch: -0.4153
    RAnkleRoll: 0.0807
    LShoulderRoll: 0.15
    RShoulderRoll: -0.15
    LElbow: -0.6
    RElbow: -0.6

# Kick defaults: every engine and stabilizer parameter (cfg/DynamicKick.cfg documents each one);
# dynamic_reconfigure starts from these.
kick:
  engine_rate: 500
  foot_rise: 0.05
  max_foot_rise: 0.08     # the lifted foot may rise this high to pass over the support foot's toe
  max_foot_tilt: 0.2      # rad the kicking foot may tilt about its contact face's normal (more reach)
  max_run_up_turn: 0.6    # rad the run-up to the ball may turn from the kick direction
  max_trunk_drop: 0.03    # m the trunk may go below trunk_height for a kick out of reach otherwise
  max_trunk_turn: 0.3     # rad the support hip's yaw may turn the pelvis for such a kick
  foot_distance: 0.16
  windup_distance: 0.13
  follow_through: 0.03
  corridor_width: 0.20
  trunk_height: 0.39
  trunk_pitch: 0.0
  trunk_speed: 0.2
  foot_speed: 0.6
  min_phase_time: 0.08
  settle_time: 0.2
  servo_lag: 0.02
  kick_speed_gain: 1.0
  max_kick_speed: 1.5
  max_foot_speed: 2.0
  ball_deceleration: 0.3   # m/s^2 a rolling ball slows down on the field (the simulation's grass)
  ball_roll_gain: 0.46     # a kicked ball rolls on at 0.46 x its kick speed + 0.24 m/s once it stops sliding
  ball_roll_offset: 0.24   # (lying-ball kicks at 0.5..1.4 m/s in the simulation, rolled to a stop)
  kick_height: 0.058
  contact_radius: 0.07
  contact_margin: 0.04
  min_leg_distance: 0.01  # the legs (URDF collision geometry) keep this far apart in every planned pose
  joint_zero_error: 0.026  # rad a servo's zero may be off (its calibration): plans keeping 3 standard deviations of what such errors do to the legs' distance are preferred
  ground_clearance: 0.0132  # 0.035 x leg length: the swinging foot's plate keeps this far above the ground
  joint_limit_margin: 0.05
  fall_tilt: 0.6
  stabilizer: closed_loop
  stabilizing_point_x: 0.0
  stabilizing_point_y: 0.0
  com_rate: 1.5
  cop_x_p: 0.02
  cop_x_i: 0.05
  cop_x_d: 0.0
  cop_y_p: 0.02
  cop_y_i: 0.05
  cop_y_d: 0.0
  pid_limit: 0.03
  cop_filter_hz: 2.0
  pressure_timeout: 0.05
  use_imu: true
  imu_angle_gain: 0.05
  imu_rate_gain: 0.005
  imu_ankle_gain: 0.6
  imu_ankle_damping: 0.05
  feedback_ramp: 0.05
  capture_abort: true
  capture_margin: 0.021
  capture_time: 0.02
  capture_filter_hz: 10.0
  support_yaw: true
  max_support_yaw: 0.15
  support_yaw_filter_hz: 5.0
  support_yaw_lead: 0.03
  flatten_rate: 2.33    # rad/s per m of CoP error: both feet down, the support foot turns until its CoP lies where the CoM is
  flatten_limit: 0.105  # rad: both legs' hip and ankle roll zeros 1.5 deg off
