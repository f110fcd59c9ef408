# Animation baseline (paper Sect. 2.1): fixed leg joint keyframes, played back whatever the goal.
# Recorded by scripts/record_animation_kick from a dynamic kick of the ball at (0.16, -0.05) m, straight, 0.7 m/s.
kicking_foot: right
tuned_for:
  ball_x: 0.1625
  ball_y: -0.0535
  kick_yaw: 0.0
  kick_speed: 0.6960000000000001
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
- t: 1.036
  joints:
    l_hip_yaw: 0.0
    l_hip_roll: 0.27009
    l_hip_pitch: 0.56563
    l_knee: -1.11525
    l_ank_pitch: -0.54962
    l_ank_roll: 0.27009
    r_hip_yaw: -0.00035
    r_hip_roll: 0.43087
    r_hip_pitch: -0.45733
    r_knee: 0.89966
    r_ank_pitch: 0.44142
    r_ank_roll: 0.42934
- t: 1.196
  joints:
    l_hip_yaw: -0.0
    l_hip_roll: 0.26759
    l_hip_pitch: 0.56639
    l_knee: -1.11746
    l_ank_pitch: -0.55107
    l_ank_roll: 0.26759
    r_hip_yaw: -0.00035
    r_hip_roll: 0.42865
    r_hip_pitch: -0.45913
    r_knee: 0.90387
    r_ank_pitch: 0.44385
    r_ank_roll: 0.42712
- t: 1.408
  joints:
    l_hip_yaw: -0.00321
    l_hip_roll: 0.27686
    l_hip_pitch: 0.54706
    l_knee: -1.11055
    l_ank_pitch: -0.5515
    l_ank_roll: 0.27098
    r_hip_yaw: -0.00696
    r_hip_roll: 0.51949
    r_hip_pitch: -0.68643
    r_knee: 1.39131
    r_ank_pitch: 0.69065
    r_ank_roll: 0.5121
- t: 1.586
  joints:
    l_hip_yaw: -0.00262
    l_hip_roll: 0.27763
    l_hip_pitch: 0.54865
    l_knee: -1.10995
    l_ank_pitch: -0.55155
    l_ank_roll: 0.27148
    r_hip_yaw: -0.00688
    r_hip_roll: 0.63756
    r_hip_pitch: -0.81475
    r_knee: 1.75025
    r_ank_pitch: 0.92383
    r_ank_roll: 0.63143
- t: 1.624
  joints:
    l_hip_yaw: -0.00196
    l_hip_roll: 0.279
    l_hip_pitch: 0.55192
    l_knee: -1.10865
    l_ank_pitch: -0.54945
    l_ank_roll: 0.27317
    r_hip_yaw: -0.00514
    r_hip_roll: 0.63906
    r_hip_pitch: -0.90123
    r_knee: 1.7488
    r_ank_pitch: 0.83886
    r_ank_roll: 0.63325
- t: 1.7
  joints:
    l_hip_yaw: -0.00253
    l_hip_roll: 0.27548
    l_hip_pitch: 0.55251
    l_knee: -1.111
    l_ank_pitch: -0.54912
    l_ank_roll: 0.27296
    r_hip_yaw: -0.0066
    r_hip_roll: 0.6348
    r_hip_pitch: -1.18416
    r_knee: 1.60841
    r_ank_pitch: 0.41305
    r_ank_roll: 0.6323
- t: 1.758
  joints:
    l_hip_yaw: -0.00218
    l_hip_roll: 0.26786
    l_hip_pitch: 0.55927
    l_knee: -1.11706
    l_ank_pitch: -0.54956
    l_ank_roll: 0.2683
    r_hip_yaw: -0.00572
    r_hip_roll: 0.62603
    r_hip_pitch: -1.25316
    r_knee: 1.48532
    r_ank_pitch: 0.22237
    r_ank_roll: 0.62648
- t: 2.204
  joints:
    l_hip_yaw: -0.00366
    l_hip_roll: 0.2777
    l_hip_pitch: 0.55685
    l_knee: -1.10922
    l_ank_pitch: -0.53876
    l_ank_roll: 0.27255
    r_hip_yaw: -0.00744
    r_hip_roll: 0.52054
    r_hip_pitch: -0.69646
    r_knee: 1.3881
    r_ank_pitch: 0.67655
    r_ank_roll: 0.51542
- t: 2.416
  joints:
    l_hip_yaw: -0.00313
    l_hip_roll: 0.27082
    l_hip_pitch: 0.55632
    l_knee: -1.11494
    l_ank_pitch: -0.54682
    l_ank_roll: 0.26861
    r_hip_yaw: -0.00522
    r_hip_roll: 0.43254
    r_hip_pitch: -0.44988
    r_knee: 0.90472
    r_ank_pitch: 0.44232
    r_ank_roll: 0.43034
- t: 3.45
  joints:
    l_hip_yaw: 0.0
    l_hip_roll: -0.08241
    l_hip_pitch: 0.42397
    l_knee: -0.84794
    l_ank_pitch: -0.42397
    l_ank_roll: -0.08241
    r_hip_yaw: 0.0
    r_hip_roll: 0.08235
    r_hip_pitch: -0.42398
    r_knee: 0.84796
    r_ank_pitch: 0.42398
    r_ank_roll: 0.08235
