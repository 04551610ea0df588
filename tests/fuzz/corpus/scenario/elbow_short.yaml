seed: 5
rate_hz: 50
motions: {elbow: [{sweep: {from_deg: 0, to_deg: 120, period_s: 2, cycles: 1}}]}
calibration: {bias_s: 2, thermal_s: 60, iron_s: 20}
