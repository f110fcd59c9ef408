# Animation baseline (paper Sect. 2.1): fixed leg joint keyframes, played back whatever the goal.
# Recorded by scripts/record_animation_kick from a dynamic kick of the ball at (0.20, -0.08) m, straight, 1.2 m/s.
kicking_foot: right
tuned_for:
  ball_x: 0.2
  ball_y: -0.08
  kick_yaw: 0.0
  kick_speed: 1.2
keyframes:
- t: 0.0
  joints:
    LHipYaw: -0.00027
    LHipRoll: 0.08066
    LHipPitch: -0.41792
    LKnee: 0.83393
    LAnklePitch: -0.41791
    LAnkleRoll: -0.08074
    RHipYaw: -0.00017
    RHipRoll: -0.08066
    RHipPitch: -0.41828
    RKnee: 0.8335
    RAnklePitch: -0.4169
    RAnkleRoll: 0.08097
- t: 0.976
  joints:
    LHipYaw: -0.0
    LHipRoll: -0.27691
    LHipPitch: -0.59316
    LKnee: 1.08414
    LAnklePitch: -0.49098
    LAnkleRoll: 0.27691
    RHipYaw: 0.00049
    RHipRoll: -0.43377
    RHipPitch: -0.48037
    RKnee: 0.86388
    RAnklePitch: -0.38326
    RAnkleRoll: 0.43417
- t: 1.176
  joints:
    LHipYaw: -0.0
    LHipRoll: -0.27506
    LHipPitch: -0.59454
    LKnee: 1.08578
    LAnklePitch: -0.49124
    LAnkleRoll: 0.27506
    RHipYaw: 0.00049
    RHipRoll: -0.43212
    RHipPitch: -0.4825
    RKnee: 0.86707
    RAnklePitch: -0.38431
    RAnkleRoll: 0.43253
- t: 1.334
  joints:
    LHipYaw: 0.0
    LHipRoll: -0.27385
    LHipPitch: -0.60497
    LKnee: 1.08492
    LAnklePitch: -0.47995
    LAnkleRoll: 0.27385
    RHipYaw: 0.00052
    RHipRoll: -0.51079
    RHipPitch: -0.75235
    RKnee: 1.36459
    RAnklePitch: -0.61197
    RAnkleRoll: 0.51119
- t: 1.414
  joints:
    LHipYaw: -0.0
    LHipRoll: -0.27551
    LHipPitch: -0.59573
    LKnee: 1.0851
    LAnklePitch: -0.48937
    LAnkleRoll: 0.27551
    RHipYaw: 0.00019
    RHipRoll: -0.52783
    RHipPitch: -0.69861
    RKnee: 1.43102
    RAnklePitch: -0.73241
    RAnkleRoll: 0.52783
- t: 1.454
  joints:
    LHipYaw: -0.0
    LHipRoll: -0.27564
    LHipPitch: -0.59552
    LKnee: 1.08501
    LAnklePitch: -0.48949
    LAnkleRoll: 0.27564
    RHipYaw: 0.00019
    RHipRoll: -0.52795
    RHipPitch: -0.77849
    RKnee: 1.42677
    RAnklePitch: -0.64829
    RAnkleRoll: 0.52795
- t: 1.52
  joints:
    LHipYaw: -0.0
    LHipRoll: -0.27558
    LHipPitch: -0.59728
    LKnee: 1.08474
    LAnklePitch: -0.48747
    LAnkleRoll: 0.27558
    RHipYaw: 0.00019
    RHipRoll: -0.52789
    RHipPitch: -0.99417
    RKnee: 1.26757
    RAnklePitch: -0.2734
    RAnkleRoll: 0.52789
- t: 1.57
  joints:
    LHipYaw: 0.0
    LHipRoll: -0.2754
    LHipPitch: -0.60036
    LKnee: 1.08431
    LAnklePitch: -0.48395
    LAnkleRoll: 0.2754
    RHipYaw: 0.00019
    RHipRoll: -0.52771
    RHipPitch: -1.03134
    RKnee: 1.1405
    RAnklePitch: -0.10916
    RAnkleRoll: 0.52771
- t: 1.914
  joints:
    LHipYaw: 0.0
    LHipRoll: -0.27246
    LHipPitch: -0.61846
    LKnee: 1.08294
    LAnklePitch: -0.46448
    LAnkleRoll: 0.27246
    RHipYaw: 0.0
    RHipRoll: -0.50954
    RHipPitch: -0.76715
    RKnee: 1.36345
    RAnklePitch: -0.5963
    RAnkleRoll: 0.50954
- t: 2.072
  joints:
    LHipYaw: -0.0
    LHipRoll: -0.27389
    LHipPitch: -0.6071
    LKnee: 1.08439
    LAnklePitch: -0.4773
    LAnkleRoll: 0.27389
    RHipYaw: -0.0
    RHipRoll: -0.43127
    RHipPitch: -0.49427
    RKnee: 0.86666
    RAnklePitch: -0.37239
    RAnkleRoll: 0.43127
- t: 3.046
  joints:
    LHipYaw: -0.0
    LHipRoll: 0.08076
    LHipPitch: -0.41832
    LKnee: 0.834
    LAnklePitch: -0.41568
    LAnkleRoll: -0.08076
    RHipYaw: 0.0
    RHipRoll: -0.08074
    RHipPitch: -0.41833
    RKnee: 0.83401
    RAnklePitch: -0.41568
    RAnkleRoll: 0.08074
