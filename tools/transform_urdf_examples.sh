#!/bin/bash
# Session 11's robots A (the kid renamed, thigh 1.1, shank 0.93, feet 1.1 x 1.05, masses changed; IMU "mpu6050_board")
# and B (the CAD humanoid renamed, 0.82 of its size, shanks and feet 0.74, masses 0.58; IMU "gyro_link" declared
# for Gazebo): bash tools/transform_urdf_examples.sh DIR  -> DIR/A/robot.urdf, DIR/B/robot.urdf (from the package root)
set -e
out=${1:?DIR}
mkdir -p "$out/A" "$out/B"
python3 tools/transform_urdf.py urdf/kid_humanoid.urdf "$out/A/robot.urdf" --name nimbus_kid \
 --rename '^base_link$=trunk_root' --rename '^base_link_to_torso$=root_to_chassis' --rename '^torso$=chassis' \
 --rename '^imu_joint$=mpu_mount' --rename '^imu_link$=mpu6050_board' \
 --rename '^HeadPan$=neck_yaw_jnt' --rename '^HeadTilt$=neck_pitch_jnt' --rename '^neck$=neck_servo' --rename '^head$=skull' --rename '^camera=cam' \
 --rename '^([LR])ShoulderPitch$=\1_arm_j1' --rename '^([LR])ShoulderRoll$=\1_arm_j2' --rename '^([LR])Elbow$=\1_arm_j3' \
 --rename '^([lr])_shoulder$=\1_arm_l1' --rename '^([lr])_upper_arm$=\1_arm_l2' --rename '^([lr])_lower_arm$=\1_arm_l3' \
 --rename '^([LR])HipYaw$=\1_leg_j1' --rename '^([LR])HipRoll$=\1_leg_j2' --rename '^([LR])HipPitch$=\1_leg_j3' --rename '^([LR])Knee$=\1_leg_j4' --rename '^([LR])AnklePitch$=\1_leg_j5' --rename '^([LR])AnkleRoll$=\1_leg_j6' \
 --rename '^([lr])_hip_1$=\1_leg_l1' --rename '^([lr])_hip_2$=\1_leg_l2' --rename '^([lr])_upper_leg$=\1_femur' --rename '^([lr])_lower_leg$=\1_tibia' --rename '^([lr])_ankle$=\1_leg_l5' --rename '^([lr])_foot$=\1_leg_l6' \
 --rename '^([lr])_sole_joint$=\1_contact_mount' --rename '^([lr])_sole$=\1_ground_contact' --rename '^([lr])_toe(_joint)?$=\1_tip\2' --rename '^([lr])_cleat_(..)(_joint)?$=\1_loadcell_\2\3' \
 --rename '^l_(.*)$=\1_L' --rename '^r_(.*)$=\1_R' --rename '^L_(.*)$=\1_L' --rename '^R_(.*)$=\1_R' \
 --scale-link '_upper_leg$=1,1,1.1' --scale-link '_lower_leg$=1,1,0.93' --scale-link '_foot$=1.1,1.05,1' --scale-link '_sole$=1.1,1.05,1' \
 --mass 'torso=1.15' --mass '_upper_leg|_lower_leg=0.85' --mass '_foot$=1.2'
python3 tools/transform_urdf.py urdf/cad_humanoid.urdf "$out/B/robot.urdf" --name hexa_kid --gazebo-imu torso_imu \
 --rename '^body_link$=Pelvis' --rename '^torso_imu_joint$=gyro_fix' --rename '^torso_imu$=gyro_link' \
 --rename '^head_(\d)_(link|joint)$=Neck\1\2' \
 --rename '^arm_left_(\d)_joint$=LArm\1' --rename '^arm_right_(\d)_joint$=RArm\1' --rename '^arm_left_(\d)_link$=LArmLink\1' --rename '^arm_right_(\d)_link$=RArmLink\1' \
 --rename '^leg_left_1_joint$=LHipZ' --rename '^leg_left_2_joint$=LHipX' --rename '^leg_left_3_joint$=LHipY' --rename '^leg_left_4_joint$=LKneeY' --rename '^leg_left_5_joint$=LFootY' --rename '^leg_left_6_joint$=LFootX' \
 --rename '^leg_right_1_joint$=RHipZ' --rename '^leg_right_2_joint$=RHipX' --rename '^leg_right_3_joint$=RHipY' --rename '^leg_right_4_joint$=RKneeY' --rename '^leg_right_5_joint$=RFootY' --rename '^leg_right_6_joint$=RFootX' \
 --rename '^leg_left_(\d)_link$=LLeg\1' --rename '^leg_right_(\d)_link$=RLeg\1' \
 --rename '^left_foot(_joint)?$=LFootPlate\1' --rename '^right_foot(_joint)?$=RFootPlate\1' --rename '^left_sole(_joint)?$=LGround\1' --rename '^right_sole(_joint)?$=RGround\1' \
 --scale-link '_foot$=0.74,0.74,0.74' --scale-link '_4_link$=0.74,0.74,0.74' --scale-link '.*=0.82,0.82,0.82' \
 --mass '_foot$=0.46' --mass '.*=0.58'
