# The shoulder's random motion with real magnets (shoulder_random_real.yaml)
# and skin deformation on: the distal unit turns on the skin by 10 % of the
# elevation θ about its x axis (across the limb) and sits 3° off after
# mounting. The holds for `magdot calibrate skin --zero 1:5 --landmark
# 9:13:90` come first, then the random motion, whose 14-29 s serve
# `magdot calibrate joint --from 14 --to 29`. Use with config/rigs/shoulder.yaml.
description: shoulder random motion with real magnets and skin deformation, calibration holds first
seed: 27
rate_hz: 16
magnets: {moment_tolerance_pct: 3, direction_tolerance_deg: 2, position_tolerance_mm: 0.3}
kinematics:
  shoulder: {D_mm: 36, h_mm: 25, skin_slope: 0.1, skin_axis: [1, 0, 0]}
skin: {remount_deg: 3, remount_mm: 1}
motions:
  shoulder:
    - hold: {theta_deg: 0, duration_s: 6}
    - hold: {theta_deg: 90, phi_deg: 0, duration_s: 8, ramp_s: 2}
    - random: {duration_s: 75, theta_min_deg: 15, theta_max_deg: 80, phi_min_deg: -170, phi_max_deg: 170, max_hz: 0.4}
temperature: {profile: constant, value_C: 35}
