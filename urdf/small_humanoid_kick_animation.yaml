# Animation baseline (paper Sect. 2.1): fixed leg joint keyframes, played back whatever the goal.
# Recorded by scripts/record_animation_kick from a dynamic kick of the ball at (0.16, -0.05) m, straight, 0.6 m/s.
kicking_foot: right
tuned_for:
  ball_x: 0.1625
  ball_y: -0.0535
  kick_yaw: 0.0
  kick_speed: 0.576
keyframes:
- t: 0.0
  joints:
    l_hip_yaw: 0.00038
    l_hip_roll: -0.0821
    l_hip_pitch: 0.42322
    l_knee: -0.84707
    l_ank_pitch: -0.42284
    l_ank_roll: -0.08293
    r_hip_yaw: 0.00018
    r_hip_roll: 0.0823
    r_hip_pitch: -0.42302
    r_knee: 0.84669
    r_ank_pitch: 0.42183
    r_ank_roll: 0.07994
- t: 1.308
  joints:
    l_hip_yaw: -0.00229
    l_hip_roll: 0.24438
    l_hip_pitch: 0.56265
    l_knee: -1.13383
    l_ank_pitch: -0.56229
    l_ank_roll: 0.26106
    r_hip_yaw: -0.00417
    r_hip_roll: 0.40415
    r_hip_pitch: -0.44707
    r_knee: 0.90416
    r_ank_pitch: 0.44682
    r_ank_roll: 0.41931
- t: 1.468
  joints:
    l_hip_yaw: -0.00136
    l_hip_roll: 0.25401
    l_hip_pitch: 0.56421
    l_knee: -1.12731
    l_ank_pitch: -0.55787
    l_ank_roll: 0.26298
    r_hip_yaw: -0.00261
    r_hip_roll: 0.41448
    r_hip_pitch: -0.45289
    r_knee: 0.90598
    r_ank_pitch: 0.44667
    r_ank_roll: 0.42193
- t: 1.68
  joints:
    l_hip_yaw: -0.00332
    l_hip_roll: 0.27421
    l_hip_pitch: 0.54637
    l_knee: -1.11255
    l_ank_pitch: -0.55374
    l_ank_roll: 0.26999
    r_hip_yaw: -0.00718
    r_hip_roll: 0.51657
    r_hip_pitch: -0.68494
    r_knee: 1.39201
    r_ank_pitch: 0.69237
    r_ank_roll: 0.51085
- t: 1.902
  joints:
    l_hip_yaw: -0.00224
    l_hip_roll: 0.28087
    l_hip_pitch: 0.54935
    l_knee: -1.1073
    l_ank_pitch: -0.54965
    l_ank_roll: 0.27359
    r_hip_yaw: -0.00588
    r_hip_roll: 0.64129
    r_hip_pitch: -0.81605
    r_knee: 1.74775
    r_ank_pitch: 0.92174
    r_ank_roll: 0.63403
- t: 1.95
  joints:
    l_hip_yaw: -0.00297
    l_hip_roll: 0.27814
    l_hip_pitch: 0.54695
    l_knee: -1.10939
    l_ank_pitch: -0.5514
    l_ank_roll: 0.27238
    r_hip_yaw: -0.00779
    r_hip_roll: 0.63809
    r_hip_pitch: -0.90001
    r_knee: 1.74966
    r_ank_pitch: 0.83644
    r_ank_roll: 0.63236
- t: 2.042
  joints:
    l_hip_yaw: -0.0024
    l_hip_roll: 0.27151
    l_hip_pitch: 0.55157
    l_knee: -1.11444
    l_ank_pitch: -0.55386
    l_ank_roll: 0.26969
    r_hip_yaw: -0.0063
    r_hip_roll: 0.63031
    r_hip_pitch: -1.18843
    r_knee: 1.61143
    r_ank_pitch: 0.41226
    r_ank_roll: 0.62852
- t: 2.112
  joints:
    l_hip_yaw: -0.00186
    l_hip_roll: 0.26573
    l_hip_pitch: 0.56288
    l_knee: -1.11837
    l_ank_pitch: -0.54846
    l_ank_roll: 0.26847
    r_hip_yaw: -0.00488
    r_hip_roll: 0.62344
    r_hip_pitch: -1.2546
    r_knee: 1.48224
    r_ank_pitch: 0.21929
    r_ank_roll: 0.62618
- t: 2.668
  joints:
    l_hip_yaw: -0.00369
    l_hip_roll: 0.27971
    l_hip_pitch: 0.55711
    l_knee: -1.10775
    l_ank_pitch: -0.53693
    l_ank_roll: 0.27283
    r_hip_yaw: -0.0075
    r_hip_roll: 0.52284
    r_hip_pitch: -0.69766
    r_knee: 1.38831
    r_ank_pitch: 0.67545
    r_ank_roll: 0.51598
- t: 2.88
  joints:
    l_hip_yaw: -0.0028
    l_hip_roll: 0.26929
    l_hip_pitch: 0.55632
    l_knee: -1.11577
    l_ank_pitch: -0.54892
    l_ank_roll: 0.26973
    r_hip_yaw: -0.00466
    r_hip_roll: 0.43056
    r_hip_pitch: -0.44793
    r_knee: 0.9013
    r_ank_pitch: 0.4422
    r_ank_roll: 0.431
- t: 4.186
  joints:
    l_hip_yaw: 0.0
    l_hip_roll: -0.0824
    l_hip_pitch: 0.42397
    l_knee: -0.84794
    l_ank_pitch: -0.42397
    l_ank_roll: -0.0824
    r_hip_yaw: -0.0
    r_hip_roll: 0.08236
    r_hip_pitch: -0.42398
    r_knee: 0.84796
    r_ank_pitch: 0.42398
    r_ank_roll: 0.08236
