# Canonical 1-DoF rig (SPEC §2): the default unit of SPEC §1 on both sides of an elbow.
# Both z axes lie along the hinge; at full extension the units face each other.
units:
  - id: elbow_p
    sensors_mm: [[0, 10, 0], [-5, 5, 0], [5, 5, 0], [-10, 0, 0], [10, 0, 0],
                 [0, 10, 10], [-5, 5, 10], [5, 5, 10], [-10, 0, 10], [10, 0, 10]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 0, 1]
      moment_Am2: 0.2
  - id: elbow_d
    sensors_mm: [[0, 10, 0], [-5, 5, 0], [5, 5, 0], [-10, 0, 0], [10, 0, 0],
                 [0, 10, 10], [-5, 5, 10], [5, 5, 10], [-10, 0, 10], [10, 0, 10]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 0, 1]
      moment_Am2: 0.2
joints:
  - id: elbow
    dof: 1
    proximal: elbow_p
    distal: elbow_d
