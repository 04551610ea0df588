# The shoulder's random motion (shoulder_random.yaml) as real units give it:
# magnets within their tolerances (3 % moment, 2° direction, 0.3 mm
# position), a livelier random motion whose first 15 s
# serve `magdot calibrate joint --to 15`. Use with config/rigs/shoulder.yaml.
description: shoulder random motion with real magnets, joint calibration motion first
seed: 24
rate_hz: 16
magnets: {moment_tolerance_pct: 3, direction_tolerance_deg: 2, position_tolerance_mm: 0.3}
kinematics:
  shoulder: {D_mm: 36, h_mm: 25}
motions:
  shoulder:
    - random: {duration_s: 75, theta_min_deg: 15, theta_max_deg: 80, phi_min_deg: -170, phi_max_deg: 170, max_hz: 0.4}
temperature: {profile: constant, value_C: 35}
