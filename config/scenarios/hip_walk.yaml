# A hip in the walk of body_walk.yaml (θ 75–105°, φ ±5°) for ten seconds.
# Use with config/rigs/hip_placed.yaml.
description: hip in the walk
seed: 65
rate_hz: 100
duration_s: 10
motions:
  hip: [{sweep: {from_deg: 75, to_deg: 105, from_phi_deg: -5, to_phi_deg: 5, period_s: 1.11, cycles: 9}}]
room: {speed_mm_s: 1200, radius_mm: 3000}
temperature: {profile: warmup, from_C: 30, to_C: 34, tau_s: 180}
calibration: {bias_temp_C: 31}
