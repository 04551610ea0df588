# The elbow sweep (elbow_sweep.yaml) as real units give it: magnets within
# their tolerances (3 % moment, 2° direction, 0.3 mm position), and 15 s of
# free flexion at the start for `magdot calibrate joint --to 15`.
# Use with config/rigs/elbow.yaml.
description: elbow sweep with real magnets, joint calibration motion first
seed: 12
rate_hz: 16
magnets: {moment_tolerance_pct: 3, direction_tolerance_deg: 2, position_tolerance_mm: 0.3}
kinematics:
  elbow: {D_mm: 36, h_mm: 25}
motions:
  elbow:
    - sweep: {from_deg: 10, to_deg: 130, period_s: 5, cycles: 3}
    - sweep: {from_deg: 0, to_deg: 120, period_s: 10, cycles: 5}
temperature: {profile: constant, value_C: 35}
