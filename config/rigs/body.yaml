# Full body: ten joints, each with its own pair of default units (SPEC §1).
# Elbows and knees are hinges (1-DoF); shoulders, hips and wrists 2-DoF.
# The `body` key (ignored by the SPEC loader) places the units on the body's
# segments: world x forward, y left, z up; each segment's frame sits at its
# proximal joint centre. `proximal_mm`/`proximal_rpy_deg` is the proximal
# unit in the parent segment, chosen so that the canonical joint centre of
# SPEC §2 (hinge (-h, D/2, 0), ball (0, D/2, -h), D = 36, h = 25) lies on the
# child segment's origin.
units:
  - id: shoulder_l_p
    sensors_mm: [[0, 10, 0], [-5, 5, 0], [5, 5, 0], [-10, 0, 0], [10, 0, 0], [0, 10, 10], [-5, 5, 10], [5, 5, 10], [-10, 0, 10], [10, 0, 10]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 0, 1]
      moment_Am2: 0.2
  - id: shoulder_l_d
    sensors_mm: [[0, 10, 0], [-5, 5, 0], [5, 5, 0], [-10, 0, 0], [10, 0, 0], [0, 10, 10], [-5, 5, 10], [5, 5, 10], [-10, 0, 10], [10, 0, 10]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 1, 0]
      moment_Am2: 0.2
  - id: elbow_l_p
    sensors_mm: [[0, 10, 0], [-5, 5, 0], [5, 5, 0], [-10, 0, 0], [10, 0, 0], [0, 10, 10], [-5, 5, 10], [5, 5, 10], [-10, 0, 10], [10, 0, 10]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 0, 1]
      moment_Am2: 0.2
  - id: elbow_l_d
    sensors_mm: [[0, 10, 0], [-5, 5, 0], [5, 5, 0], [-10, 0, 0], [10, 0, 0], [0, 10, 10], [-5, 5, 10], [5, 5, 10], [-10, 0, 10], [10, 0, 10]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 0, 1]
      moment_Am2: 0.2
  - id: wrist_l_p
    sensors_mm: [[0, 10, 0], [-5, 5, 0], [5, 5, 0], [-10, 0, 0], [10, 0, 0], [0, 10, 10], [-5, 5, 10], [5, 5, 10], [-10, 0, 10], [10, 0, 10]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 0, 1]
      moment_Am2: 0.2
  - id: wrist_l_d
    sensors_mm: [[0, 10, 0], [-5, 5, 0], [5, 5, 0], [-10, 0, 0], [10, 0, 0], [0, 10, 10], [-5, 5, 10], [5, 5, 10], [-10, 0, 10], [10, 0, 10]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 1, 0]
      moment_Am2: 0.2
  - id: hip_l_p
    sensors_mm: [[0, 10, 0], [-5, 5, 0], [5, 5, 0], [-10, 0, 0], [10, 0, 0], [0, 10, 10], [-5, 5, 10], [5, 5, 10], [-10, 0, 10], [10, 0, 10]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 0, 1]
      moment_Am2: 0.2
  - id: hip_l_d
    sensors_mm: [[0, 10, 0], [-5, 5, 0], [5, 5, 0], [-10, 0, 0], [10, 0, 0], [0, 10, 10], [-5, 5, 10], [5, 5, 10], [-10, 0, 10], [10, 0, 10]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 1, 0]
      moment_Am2: 0.2
  - id: knee_l_p
    sensors_mm: [[0, 10, 0], [-5, 5, 0], [5, 5, 0], [-10, 0, 0], [10, 0, 0], [0, 10, 10], [-5, 5, 10], [5, 5, 10], [-10, 0, 10], [10, 0, 10]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 0, 1]
      moment_Am2: 0.2
  - id: knee_l_d
    sensors_mm: [[0, 10, 0], [-5, 5, 0], [5, 5, 0], [-10, 0, 0], [10, 0, 0], [0, 10, 10], [-5, 5, 10], [5, 5, 10], [-10, 0, 10], [10, 0, 10]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 0, 1]
      moment_Am2: 0.2
  - id: shoulder_r_p
    sensors_mm: [[0, 10, 0], [-5, 5, 0], [5, 5, 0], [-10, 0, 0], [10, 0, 0], [0, 10, 10], [-5, 5, 10], [5, 5, 10], [-10, 0, 10], [10, 0, 10]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 0, 1]
      moment_Am2: 0.2
  - id: shoulder_r_d
    sensors_mm: [[0, 10, 0], [-5, 5, 0], [5, 5, 0], [-10, 0, 0], [10, 0, 0], [0, 10, 10], [-5, 5, 10], [5, 5, 10], [-10, 0, 10], [10, 0, 10]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 1, 0]
      moment_Am2: 0.2
  - id: elbow_r_p
    sensors_mm: [[0, 10, 0], [-5, 5, 0], [5, 5, 0], [-10, 0, 0], [10, 0, 0], [0, 10, 10], [-5, 5, 10], [5, 5, 10], [-10, 0, 10], [10, 0, 10]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 0, 1]
      moment_Am2: 0.2
  - id: elbow_r_d
    sensors_mm: [[0, 10, 0], [-5, 5, 0], [5, 5, 0], [-10, 0, 0], [10, 0, 0], [0, 10, 10], [-5, 5, 10], [5, 5, 10], [-10, 0, 10], [10, 0, 10]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 0, 1]
      moment_Am2: 0.2
  - id: wrist_r_p
    sensors_mm: [[0, 10, 0], [-5, 5, 0], [5, 5, 0], [-10, 0, 0], [10, 0, 0], [0, 10, 10], [-5, 5, 10], [5, 5, 10], [-10, 0, 10], [10, 0, 10]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 0, 1]
      moment_Am2: 0.2
  - id: wrist_r_d
    sensors_mm: [[0, 10, 0], [-5, 5, 0], [5, 5, 0], [-10, 0, 0], [10, 0, 0], [0, 10, 10], [-5, 5, 10], [5, 5, 10], [-10, 0, 10], [10, 0, 10]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 1, 0]
      moment_Am2: 0.2
  - id: hip_r_p
    sensors_mm: [[0, 10, 0], [-5, 5, 0], [5, 5, 0], [-10, 0, 0], [10, 0, 0], [0, 10, 10], [-5, 5, 10], [5, 5, 10], [-10, 0, 10], [10, 0, 10]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 0, 1]
      moment_Am2: 0.2
  - id: hip_r_d
    sensors_mm: [[0, 10, 0], [-5, 5, 0], [5, 5, 0], [-10, 0, 0], [10, 0, 0], [0, 10, 10], [-5, 5, 10], [5, 5, 10], [-10, 0, 10], [10, 0, 10]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 1, 0]
      moment_Am2: 0.2
  - id: knee_r_p
    sensors_mm: [[0, 10, 0], [-5, 5, 0], [5, 5, 0], [-10, 0, 0], [10, 0, 0], [0, 10, 10], [-5, 5, 10], [5, 5, 10], [-10, 0, 10], [10, 0, 10]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 0, 1]
      moment_Am2: 0.2
  - id: knee_r_d
    sensors_mm: [[0, 10, 0], [-5, 5, 0], [5, 5, 0], [-10, 0, 0], [10, 0, 0], [0, 10, 10], [-5, 5, 10], [5, 5, 10], [-10, 0, 10], [10, 0, 10]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 0, 1]
      moment_Am2: 0.2
joints:
  - id: shoulder_l
    dof: 2
    proximal: shoulder_l_p
    distal: shoulder_l_d
    limb_axis_in_distal: [0, 0, 1]
  - id: elbow_l
    dof: 1
    proximal: elbow_l_p
    distal: elbow_l_d
  - id: wrist_l
    dof: 2
    proximal: wrist_l_p
    distal: wrist_l_d
    limb_axis_in_distal: [0, 0, 1]
  - id: hip_l
    dof: 2
    proximal: hip_l_p
    distal: hip_l_d
    # The distal unit turned on the thigh to face the pelvis's unit where the
    # hip works (`magdot place`, docs/tracking.md). [0, 0, 1] here is the
    # poor placement it replaces: face to face with the leg straight, 7.4°/2.5°
    # bound over the walk against 1.6°/1.1°.
    limb_axis_in_distal: [-1, 0, 0]
  - id: knee_l
    dof: 1
    proximal: knee_l_p
    distal: knee_l_d
  - id: shoulder_r
    dof: 2
    proximal: shoulder_r_p
    distal: shoulder_r_d
    limb_axis_in_distal: [0, 0, 1]
  - id: elbow_r
    dof: 1
    proximal: elbow_r_p
    distal: elbow_r_d
  - id: wrist_r
    dof: 2
    proximal: wrist_r_p
    distal: wrist_r_d
    limb_axis_in_distal: [0, 0, 1]
  - id: hip_r
    dof: 2
    proximal: hip_r_p
    distal: hip_r_d
    # The distal unit turned on the thigh to face the pelvis's unit where the
    # hip works (`magdot place`, docs/tracking.md). [0, 0, 1] here is the
    # poor placement it replaces: face to face with the leg straight, 7.4°/2.5°
    # bound over the walk against 1.6°/1.1°.
    limb_axis_in_distal: [-1, 0, 0]
  - id: knee_r
    dof: 1
    proximal: knee_r_p
    distal: knee_r_d
body:
  segments:
    - {id: pelvis}
    - {id: torso, parent: pelvis, rest_mm: [0, 0, 300]}
    - {id: thigh_l, parent: pelvis, joint: hip_l, rest_mm: [0, 90, -80], proximal_mm: [0, 115, -62], proximal_rpy_deg: [-90, 0, 0]}
    - {id: shank_l, parent: thigh_l, joint: knee_l, rest_mm: [0, 0, -420], proximal_mm: [25, 0, -402], proximal_rpy_deg: [-90, 0, 0]}
    - {id: thigh_r, parent: pelvis, joint: hip_r, rest_mm: [0, -90, -80], proximal_mm: [0, -65, -62], proximal_rpy_deg: [-90, 0, 0]}
    - {id: shank_r, parent: thigh_r, joint: knee_r, rest_mm: [0, 0, -420], proximal_mm: [25, 0, -402], proximal_rpy_deg: [-90, 0, 0]}
    - {id: upper_arm_l, parent: torso, joint: shoulder_l, rest_mm: [0, 180, 200], proximal_mm: [0, 205, 218], proximal_rpy_deg: [-90, 0, 0]}
    - {id: forearm_l, parent: upper_arm_l, joint: elbow_l, rest_mm: [0, 0, -300], proximal_mm: [25, 0, -282], proximal_rpy_deg: [-90, 0, 0]}
    - {id: hand_l, parent: forearm_l, joint: wrist_l, rest_mm: [0, 0, -260], proximal_mm: [0, 25, -242], proximal_rpy_deg: [-90, 0, 0]}
    - {id: upper_arm_r, parent: torso, joint: shoulder_r, rest_mm: [0, -180, 200], proximal_mm: [0, -155, 218], proximal_rpy_deg: [-90, 0, 0]}
    - {id: forearm_r, parent: upper_arm_r, joint: elbow_r, rest_mm: [0, 0, -300], proximal_mm: [25, 0, -282], proximal_rpy_deg: [-90, 0, 0]}
    - {id: hand_r, parent: forearm_r, joint: wrist_r, rest_mm: [0, 0, -260], proximal_mm: [0, 25, -242], proximal_rpy_deg: [-90, 0, 0]}
