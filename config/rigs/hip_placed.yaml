# A hip placed for walking (`magdot place --joint hip_l --motion
# config/scenarios/body_walk.yaml`, docs/tracking.md): the default units of
# SPEC §1 as in shoulder.yaml, the distal unit turned on the thigh so that the
# units face each other where the hip works (θ near 90°), its limb axis
# along −x of the distal unit. Per-frame bound over its walk (hip_walk.yaml)
# 1.66°/1.14° at the canonical D and h, against 7.37°/2.48° over the body's
# walk with the body rig's hips (limb axis z: face to face with the leg straight).
units:
  - id: hip_p
    sensors_mm: [[0, 10, 0], [-5, 5, 0], [5, 5, 0], [-10, 0, 0], [10, 0, 0],
                 [0, 10, 10], [-5, 5, 10], [5, 5, 10], [-10, 0, 10], [10, 0, 10]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 0, 1]
      moment_Am2: 0.2
  - id: hip_d
    sensors_mm: [[0, 10, 0], [-5, 5, 0], [5, 5, 0], [-10, 0, 0], [10, 0, 0],
                 [0, 10, 10], [-5, 5, 10], [5, 5, 10], [-10, 0, 10], [10, 0, 10]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 1, 0]
      moment_Am2: 0.2
joints:
  - id: hip
    dof: 2
    proximal: hip_p
    distal: hip_d
    limb_axis_in_distal: [-1, 0, 0]
