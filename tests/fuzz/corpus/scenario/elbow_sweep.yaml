# Elbow flexion 0 -> 120 -> 0 degrees, five times (MagDot paper Sec. 5.1.2),
# at a constant 35 °C. Use with config/rigs/elbow.yaml.
description: elbow sweep, five cycles
seed: 11
rate_hz: 16
kinematics:
  elbow: {D_mm: 36, h_mm: 25}
motions:
  elbow:
    - sweep: {from_deg: 0, to_deg: 120, period_s: 10, cycles: 5}
temperature: {profile: constant, value_C: 35}
