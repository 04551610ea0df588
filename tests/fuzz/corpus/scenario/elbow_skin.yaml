# Skin deformation (paper Sec. 3.5.2): the distal unit turns on the skin by
# 10 % of the flexion and sits 3° off after mounting. The session starts with
# a hold at the zero pose (1-5 s) and one at 90° (9-13 s) for
# `magdot calibrate skin --zero 1:5 --landmark 9:13:90`, then sweeps.
description: elbow with skin deformation and calibration holds
seed: 83
rate_hz: 16
kinematics:
  elbow: {D_mm: 36, h_mm: 25, skin_slope: 0.1, skin_axis: [0, 0, 1]}
skin: {remount_deg: 3, remount_mm: 1}
motions:
  elbow:
    - hold: {theta_deg: 0, duration_s: 6}
    - hold: {theta_deg: 90, duration_s: 8, ramp_s: 2}
    - sweep: {from_deg: 0, to_deg: 120, period_s: 10, cycles: 4}
