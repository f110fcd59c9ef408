# Animation baseline (paper Sect. 2.1): fixed leg joint keyframes, played back whatever the goal.
# Recorded by scripts/record_animation_kick from a dynamic kick of the ball at (0.26, -0.12) m, straight, 1.0 m/s.
kicking_foot: right
tuned_for:
  ball_x: 0.25625000000000003
  ball_y: -0.115
  kick_yaw: 0.0
  kick_speed: 1.032
keyframes:
- t: 0.0
  joints:
    left_hip_yaw: -8.0e-05
    left_hip_roll: 0.07681
    left_hip_pitch: -0.42215
    left_knee: 0.84441
    left_ankle_pitch: -0.42161
    left_ankle_roll: -0.07683
    right_hip_yaw: 4.0e-05
    right_hip_roll: -0.07679
    right_hip_pitch: -0.42209
    right_knee: 0.84431
    right_ankle_pitch: -0.42167
    right_ankle_roll: 0.0768
- t: 1.646
  joints:
    left_hip_yaw: 0.00013
    left_hip_roll: -0.26865
    left_hip_pitch: -0.59671
    left_knee: 1.10604
    left_ankle_pitch: -0.50887
    left_ankle_roll: 0.27474
    right_hip_yaw: 0.00019
    right_hip_roll: -0.41832
    right_hip_pitch: -0.49032
    right_knee: 0.89822
    right_ankle_pitch: -0.4075
    right_ankle_roll: 0.42442
- t: 1.886
  joints:
    left_hip_yaw: 0.00092
    left_hip_roll: -0.26941
    left_hip_pitch: -0.59031
    left_knee: 1.1065
    left_ankle_pitch: -0.51278
    left_ankle_roll: 0.27319
    right_hip_yaw: 0.00146
    right_hip_roll: -0.41951
    right_hip_pitch: -0.48604
    right_knee: 0.90273
    right_ankle_pitch: -0.41319
    right_ankle_roll: 0.42331
- t: 2.222
  joints:
    left_hip_yaw: 0.00179
    left_hip_roll: -0.2731
    left_hip_pitch: -0.59312
    left_knee: 1.10331
    left_ankle_pitch: -0.50354
    left_ankle_roll: 0.27224
    right_hip_yaw: 0.0035
    right_hip_roll: -0.50265
    right_hip_pitch: -0.74169
    right_knee: 1.39123
    right_ankle_pitch: -0.64233
    right_ankle_roll: 0.50181
- t: 2.374
  joints:
    left_hip_yaw: 0.00085
    left_hip_roll: -0.27275
    left_hip_pitch: -0.58424
    left_knee: 1.1047
    left_ankle_pitch: -0.51732
    left_ankle_roll: 0.27446
    right_hip_yaw: 0.0016
    right_hip_roll: -0.48255
    right_hip_pitch: -0.58455
    right_knee: 1.29558
    right_ankle_pitch: -0.70762
    right_ankle_roll: 0.48425
- t: 2.434
  joints:
    left_hip_yaw: -0.00077
    left_hip_roll: -0.27238
    left_hip_pitch: -0.59336
    left_knee: 1.10429
    left_ankle_pitch: -0.51377
    left_ankle_roll: 0.27533
    right_hip_yaw: -0.00142
    right_hip_roll: -0.48198
    right_hip_pitch: -0.66893
    right_knee: 1.29825
    right_ankle_pitch: -0.6324
    right_ankle_roll: 0.48493
- t: 2.548
  joints:
    left_hip_yaw: 0.00055
    left_hip_roll: -0.27979
    left_hip_pitch: -0.58792
    left_knee: 1.09892
    left_ankle_pitch: -0.50896
    left_ankle_roll: 0.27669
    right_hip_yaw: 0.00105
    right_hip_roll: -0.49024
    right_hip_pitch: -0.88555
    right_knee: 1.16605
    right_ankle_pitch: -0.27829
    right_ankle_roll: 0.48714
- t: 2.636
  joints:
    left_hip_yaw: 0.00051
    left_hip_roll: -0.27408
    left_hip_pitch: -0.59406
    left_knee: 1.1032
    left_ankle_pitch: -0.50725
    left_ankle_roll: 0.27251
    right_hip_yaw: 0.00097
    right_hip_roll: -0.48438
    right_hip_pitch: -0.93126
    right_knee: 1.03899
    right_ankle_pitch: -0.10568
    right_ankle_roll: 0.48281
- t: 3.204
  joints:
    left_hip_yaw: 0.00124
    left_hip_roll: -0.27444
    left_hip_pitch: -0.6113
    left_knee: 1.09924
    left_ankle_pitch: -0.48331
    left_ankle_roll: 0.27161
    right_hip_yaw: 0.00245
    right_hip_roll: -0.50431
    right_hip_pitch: -0.76337
    right_knee: 1.38968
    right_ankle_pitch: -0.62122
    right_ankle_roll: 0.50148
- t: 3.54
  joints:
    left_hip_yaw: 0.00124
    left_hip_roll: -0.27157
    left_hip_pitch: -0.5974
    left_knee: 1.10413
    left_ankle_pitch: -0.50211
    left_ankle_roll: 0.27173
    right_hip_yaw: 0.00205
    right_hip_roll: -0.43135
    right_hip_pitch: -0.53514
    right_knee: 0.98359
    right_ankle_pitch: -0.44354
    right_ankle_roll: 0.4315
- t: 5.188
  joints:
    left_hip_yaw: -1.0e-05
    left_hip_roll: 0.07328
    left_hip_pitch: -0.4263
    left_knee: 0.85109
    left_ankle_pitch: -0.42471
    left_ankle_roll: -0.07355
    right_hip_yaw: 1.0e-05
    right_hip_roll: -0.08057
    right_hip_pitch: -0.4258
    right_knee: 0.85009
    right_ankle_pitch: -0.42421
    right_ankle_roll: 0.08029
