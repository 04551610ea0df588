# The elbow sweep with real magnets (elbow_sweep_real.yaml) and skin
# deformation on (elbow_skin.yaml: the distal unit turns on the skin by 10 %
# of the flexion and sits 3° off after mounting). The holds for
# `magdot calibrate skin --zero 1:5 --landmark 9:13:90` come first, then
# 15 s of free flexion for `magdot calibrate joint --from 14 --to 29`; the
# skin is calibrated after the joint, with the estimator that will use it.
# The flexion ends at 10°, and the limb turns to 0° in a second before the
# sweep from 0°: a limb does not jump (without that turn the causal
# filter's first two rows after 29 s were its prediction, 9-10° off,
# until it found the jump).
# Use with config/rigs/elbow.yaml.
description: elbow sweep with real magnets and skin deformation, calibration holds and motion first
seed: 12
rate_hz: 16
magnets: {moment_tolerance_pct: 3, direction_tolerance_deg: 2, position_tolerance_mm: 0.3}
kinematics:
  elbow: {D_mm: 36, h_mm: 25, skin_slope: 0.1, skin_axis: [0, 0, 1]}
skin: {remount_deg: 3, remount_mm: 1}
motions:
  elbow:
    - hold: {theta_deg: 0, duration_s: 6}
    - hold: {theta_deg: 90, duration_s: 8, ramp_s: 2}
    - sweep: {from_deg: 10, to_deg: 130, period_s: 5, cycles: 3}
    - hold: {theta_deg: 0, duration_s: 1, ramp_s: 1}
    - sweep: {from_deg: 0, to_deg: 120, period_s: 10, cycles: 5}
temperature: {profile: constant, value_C: 35}
