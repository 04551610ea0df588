# Body warm-up: the bias recording is taken at 27 °C, the session warms from
# 26 to 34 °C while the elbow sweeps. Thermal compensation (Sec. 3.4) must
# keep the angles as good as at constant temperature.
description: elbow sweep while the units warm up
seed: 31
rate_hz: 16
motions:
  elbow:
    - sweep: {from_deg: 0, to_deg: 120, period_s: 10, cycles: 12}
temperature: {profile: warmup, from_C: 26, to_C: 34, tau_s: 30}
calibration: {bias_s: 10, bias_temp_C: 27, thermal_s: 600, thermal_from_C: 20, thermal_to_C: 40}
