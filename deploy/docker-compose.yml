# The live demo in containers: one container per service on one network,
# found by DDS discovery (UDP multicast on the compose network). `prepare`
# simulates the body and calibrates it into the shared volume; then the
# services run as in deployment and the two recorders write what they publish.
#   docker-compose -f deploy/docker-compose.yml up --build
# The results land in the `magdot-data` volume: live_angles.csv, skeleton.csv.
# Any DDS subscriber on the same network and domain (MAGDOT_DOMAIN) can read
# the topics of SPEC §6 too.
x-magdot: &magdot
  image: magdot
  build: {context: .., dockerfile: deploy/Dockerfile}
  environment: {MAGDOT_DOMAIN: "0", MAGDOT_TRANSPORT: udp}
  volumes: [magdot-data:/data]

services:
  prepare:
    <<: *magdot
    command:
      - bash
      - -c
      - >-
        magdot simulate --rig config/rigs/body.yaml --scenario config/scenarios/body_demo.yaml --out /data &&
        magdot calibrate thermal --rig config/rigs/body.yaml --input /data/thermal.csv --out /data/cal.yaml &&
        magdot calibrate iron --rig config/rigs/body.yaml --input /data/iron.csv --cal /data/cal.yaml --out /data/cal.yaml &&
        magdot calibrate bias --rig config/rigs/body.yaml --input /data/bias.csv --cal /data/cal.yaml --out /data/cal.yaml

  record-angles:
    <<: *magdot
    depends_on: {prepare: {condition: service_completed_successfully}}
    command: [magdot, echo, magdot/joint_angles, --idle, "10", --out, /data/live_angles.csv]

  record-skeleton:
    <<: *magdot
    depends_on: {prepare: {condition: service_completed_successfully}}
    command: [magdot, echo, magdot/skeleton, --idle, "10", --out, /data/skeleton.csv]

  body-model:
    <<: *magdot
    depends_on: {prepare: {condition: service_completed_successfully}}
    command: [magdot-body-model, --rig, config/rigs/body.yaml, --wait-subscribers, "1", --wait-timeout, "120"]

  tracking:
    <<: *magdot
    depends_on: {prepare: {condition: service_completed_successfully}}
    command: [magdot-tracking, --rig, config/rigs/body.yaml, --wait-subscribers, "2", --wait-timeout, "120"]

  calibration:
    <<: *magdot
    depends_on: {prepare: {condition: service_completed_successfully}}
    command: [magdot-calibration, --rig, config/rigs/body.yaml, --cal, /data/cal.yaml, --wait-subscribers, "1",
              --wait-timeout, "120"]

  acquisition:
    <<: *magdot
    depends_on: {prepare: {condition: service_completed_successfully}}
    command: [magdot-acquisition, --rig, config/rigs/body.yaml, --input, /data/session.csv, --speed, "1",
              --wait-subscribers, "1", --wait-timeout, "120"]

volumes:
  magdot-data:
