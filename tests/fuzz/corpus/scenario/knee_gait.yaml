# Knee flexion while walking, jogging and running, one minute each, with a
# slow turn about the room so the Earth field moves in the unit frames.
# Use with config/rigs/knee.yaml.
description: knee gait, walk then jog then run
seed: 53
rate_hz: 100
kinematics:
  knee: {D_mm: 36, h_mm: 30}
motions:
  knee:
    - gait: {style: walk, duration_s: 60}
    - gait: {style: jog, duration_s: 60}
    - gait: {style: run, duration_s: 60}
room: {speed_mm_s: 1200, radius_mm: 3000}
temperature: {profile: warmup, from_C: 30, to_C: 34, tau_s: 120}
calibration: {bias_temp_C: 31}
