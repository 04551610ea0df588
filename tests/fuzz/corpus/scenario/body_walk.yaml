# The whole body walking a 3 m circle in the room for ten minutes at 100 Hz:
# knees in gait, hips, shoulders and elbows swinging with the stride, wrists
# moving at random. Every unit sees its partner's magnet and the magnets of
# the neighbouring joints; the Earth field turns in the unit frames.
# Use with config/rigs/body.yaml.
description: full body walking
seed: 61
rate_hz: 100
duration_s: 600
motions:
  knee_l: [{gait: {style: walk, duration_s: 600}}]
  knee_r: [{gait: {style: walk, duration_s: 600, stride_hz: 0.92}}]
  hip_l: [{sweep: {from_deg: 75, to_deg: 105, from_phi_deg: -5, to_phi_deg: 5, period_s: 1.11, cycles: 540}}]
  hip_r: [{sweep: {from_deg: 105, to_deg: 75, from_phi_deg: 5, to_phi_deg: -5, period_s: 1.11, cycles: 540}}]
  shoulder_l: [{sweep: {from_deg: 20, to_deg: 40, from_phi_deg: 80, to_phi_deg: 100, period_s: 1.11, cycles: 540}}]
  shoulder_r: [{sweep: {from_deg: 40, to_deg: 20, from_phi_deg: 100, to_phi_deg: 80, period_s: 1.11, cycles: 540}}]
  elbow_l: [{sweep: {from_deg: 10, to_deg: 45, period_s: 1.11, cycles: 540}}]
  elbow_r: [{sweep: {from_deg: 45, to_deg: 10, period_s: 1.11, cycles: 540}}]
  wrist_l: [{random: {duration_s: 600, theta_min_deg: 15, theta_max_deg: 40, phi_min_deg: -60, phi_max_deg: 60}}]
  wrist_r: [{random: {duration_s: 600, theta_min_deg: 15, theta_max_deg: 40, phi_min_deg: -60, phi_max_deg: 60}}]
room: {speed_mm_s: 1200, radius_mm: 3000}
temperature: {profile: warmup, from_C: 30, to_C: 34, tau_s: 180}
calibration: {bias_temp_C: 31}
