# Canonical 2-DoF rig (SPEC §2): the default unit of SPEC §1 on both sides of a shoulder;
# the distal unit turns its magnet to +y so that it is never parallel to a rotation axis.
units:
  - id: shoulder_p
    sensors_mm: [[0, 10, 0], [-5, 5, 0], [5, 5, 0], [-10, 0, 0], [10, 0, 0],
                 [0, 10, 10], [-5, 5, 10], [5, 5, 10], [-10, 0, 10], [10, 0, 10]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 0, 1]
      moment_Am2: 0.2
  - id: shoulder_d
    sensors_mm: [[0, 10, 0], [-5, 5, 0], [5, 5, 0], [-10, 0, 0], [10, 0, 0],
                 [0, 10, 10], [-5, 5, 10], [5, 5, 10], [-10, 0, 10], [10, 0, 10]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 1, 0]
      moment_Am2: 0.2
joints:
  - id: shoulder
    dof: 2
    proximal: shoulder_p
    distal: shoulder_d
    limb_axis_in_distal: [0, 0, 1]
