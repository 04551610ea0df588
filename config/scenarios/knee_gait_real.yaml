# The knee gait (knee_gait.yaml) as real units give it: magnets within their
# tolerances (3 % moment, 2° direction, 0.3 mm position), and 15 s of
# free flexion at the start for `magdot calibrate joint --to 15`.
# Use with config/rigs/knee.yaml.
description: knee gait with real magnets, joint calibration motion first
seed: 54
rate_hz: 100
magnets: {moment_tolerance_pct: 3, direction_tolerance_deg: 2, position_tolerance_mm: 0.3}
kinematics:
  knee: {D_mm: 36, h_mm: 30}
motions:
  knee:
    - sweep: {from_deg: 0, to_deg: 110, period_s: 5, cycles: 3}
    - gait: {style: walk, duration_s: 60}
    - gait: {style: jog, duration_s: 60}
    - gait: {style: run, duration_s: 60}
room: {speed_mm_s: 1200, radius_mm: 3000}
temperature: {profile: warmup, from_C: 30, to_C: 34, tau_s: 120}
calibration: {bias_temp_C: 31}
