# Shoulder moving smoothly at random over wide ranges of theta and phi
# (MagDot paper Sec. 5.1.3). Use with config/rigs/shoulder.yaml.
description: shoulder random motion
seed: 23
rate_hz: 16
kinematics:
  shoulder: {D_mm: 36, h_mm: 25}
motions:
  shoulder:
    - random: {duration_s: 60, theta_min_deg: 15, theta_max_deg: 75, phi_min_deg: -150, phi_max_deg: 150, max_hz: 0.2}
temperature: {profile: constant, value_C: 35}
