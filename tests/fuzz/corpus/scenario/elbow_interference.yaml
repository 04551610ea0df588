# A phone-like dipole (5e-3 A·m²) approaches the elbow from 40 cm to 6 cm
# (8-24 s), stays there (24-32 s) and leaves again (32-40 s); a uniform field
# step at 44 s; a nearby iron object throughout.
description: elbow sweep under magnetic interference
seed: 41
rate_hz: 16
motions:
  elbow:
    - sweep: {from_deg: 10, to_deg: 110, period_s: 8, cycles: 8}
interference:
  - dipole:
      moment_Am2: [0, 3e-3, 4e-3]
      path: [[8, 0, 18, 400], [24, 0, 18, 60], [32, 0, 18, 60], [40, 0, 18, 400]]
  - field_step: {t_s: 44, delta_uT: [15, -10, 5]}
  - iron: {position_mm: [-150, 20, 0], alpha_Am2_per_uT: 2e-5}
