# A knee: the canonical 1-DoF rig (SPEC §2) with the default unit of SPEC §1.
# Both z axes lie along the hinge; at full extension the units face each other.
units:
  - id: knee_p
    sensors_mm: [[0, 10, 0], [-5, 5, 0], [5, 5, 0], [-10, 0, 0], [10, 0, 0],
                 [0, 10, 10], [-5, 5, 10], [5, 5, 10], [-10, 0, 10], [10, 0, 10]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 0, 1]
      moment_Am2: 0.2
  - id: knee_d
    sensors_mm: [[0, 10, 0], [-5, 5, 0], [5, 5, 0], [-10, 0, 0], [10, 0, 0],
                 [0, 10, 10], [-5, 5, 10], [5, 5, 10], [-10, 0, 10], [10, 0, 10]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 0, 1]
      moment_Am2: 0.2
joints:
  - id: knee
    dof: 1
    proximal: knee_p
    distal: knee_d
