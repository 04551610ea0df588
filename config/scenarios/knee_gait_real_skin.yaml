# The knee gait with real magnets (knee_gait_real.yaml) and skin deformation
# on (as elbow_skin.yaml: the distal unit turns on the skin by 10 % of the
# flexion and sits 3° off after mounting). The holds for
# `magdot calibrate skin --zero 1:5 --landmark 9:13:90` come first, then
# 15 s of free flexion for `magdot calibrate joint --from 14 --to 29`; the
# skin is calibrated after the joint, with the estimator that will use it.
# Use with config/rigs/knee.yaml.
description: knee gait with real magnets and skin deformation, calibration holds and motion first
seed: 54
rate_hz: 100
magnets: {moment_tolerance_pct: 3, direction_tolerance_deg: 2, position_tolerance_mm: 0.3}
kinematics:
  knee: {D_mm: 36, h_mm: 30, skin_slope: 0.1, skin_axis: [0, 0, 1]}
skin: {remount_deg: 3, remount_mm: 1}
motions:
  knee:
    - hold: {theta_deg: 0, duration_s: 6}
    - hold: {theta_deg: 90, duration_s: 8, ramp_s: 2}
    - sweep: {from_deg: 0, to_deg: 110, period_s: 5, cycles: 3}
    - gait: {style: walk, duration_s: 60}
    - gait: {style: jog, duration_s: 60}
    - gait: {style: run, duration_s: 60}
room: {speed_mm_s: 1200, radius_mm: 3000}
temperature: {profile: warmup, from_C: 30, to_C: 34, tau_s: 120}
calibration: {bias_temp_C: 31}
