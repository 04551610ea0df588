# The live demo in containers: one container per service, from the image of
# deploy/Dockerfile (bash scripts/docker_image.sh builds it, no registry
# needed). `prepare` simulates the body and calibrates it into the data
# directory; then the services run as in deployment and two recorders write
# what they publish.
#
#   MAGDOT_DATA=$PWD/data docker-compose -f deploy/docker-compose.yml up
#
# The containers use the host's network with DDS on loopback only
# (MAGDOT_PROFILE, default the image's loopback_udp.xml): nothing leaves the
# machine, and the build tree's `magdot echo` reads the topics from the host.
# For services on several machines give a profile of
# /usr/share/magdot/profiles/ that reaches them (deploy/README.md).
# Each service restarts on failure and is healthy while `magdot health`
# finds its magdot/status fresh and without losses.
#
# Environment: MAGDOT_IMAGE (default magdot:0.1.0), MAGDOT_DATA (the data
# directory on the host, default ./data beside this file, writable by the
# image's user), MAGDOT_DOMAIN (0), MAGDOT_RIG, MAGDOT_SCENARIO (the body
# demo), MAGDOT_SPEED (1: real time).
x-magdot: &magdot
  image: ${MAGDOT_IMAGE:-magdot:0.1.0}
  network_mode: host
  environment:
    MAGDOT_DOMAIN: ${MAGDOT_DOMAIN:-0}
    MAGDOT_TRANSPORT: udp
    FASTRTPS_DEFAULT_PROFILES_FILE: ${MAGDOT_PROFILE:-/usr/share/magdot/profiles/loopback_udp.xml}
  volumes: ["${MAGDOT_DATA:-./data}:/data"]

x-service: &service
  <<: *magdot
  restart: on-failure
  depends_on: {prepare: {condition: service_completed_successfully}}

services:
  prepare:
    <<: *magdot
    command:
      - bash
      - -c
      - >-
        magdot simulate --rig ${MAGDOT_RIG:-/usr/share/magdot/rigs/body.yaml}
        --scenario ${MAGDOT_SCENARIO:-/usr/share/magdot/scenarios/body_demo.yaml} --out /data &&
        magdot calibrate thermal --rig ${MAGDOT_RIG:-/usr/share/magdot/rigs/body.yaml} --input /data/thermal.csv
        --out /data/cal.yaml &&
        magdot calibrate iron --rig ${MAGDOT_RIG:-/usr/share/magdot/rigs/body.yaml} --input /data/iron.csv
        --cal /data/cal.yaml --out /data/cal.yaml &&
        magdot calibrate bias --rig ${MAGDOT_RIG:-/usr/share/magdot/rigs/body.yaml} --input /data/bias.csv
        --cal /data/cal.yaml --out /data/cal.yaml

  record-angles:
    <<: *magdot
    depends_on: {prepare: {condition: service_completed_successfully}}
    command: [magdot, echo, magdot/joint_angles, --idle, "10", --out, /data/live_angles.csv]

  record-skeleton:
    <<: *magdot
    depends_on: {prepare: {condition: service_completed_successfully}}
    command: [magdot, echo, magdot/skeleton, --idle, "10", --out, /data/skeleton.csv]

  body-model:
    <<: *service
    command: [magdot-body-model, --rig, "${MAGDOT_RIG:-/usr/share/magdot/rigs/body.yaml}", --wait-subscribers, "1",
              --wait-timeout, "120"]
    healthcheck: {test: [CMD, magdot, health, body_model], interval: 5s, timeout: 10s, retries: 3, start_period: 10s}

  tracking:
    <<: *service
    command: [magdot-tracking, --rig, "${MAGDOT_RIG:-/usr/share/magdot/rigs/body.yaml}", --wait-subscribers, "2",
              --wait-timeout, "120"]
    healthcheck: {test: [CMD, magdot, health, tracking], interval: 5s, timeout: 10s, retries: 3, start_period: 10s}

  calibration:
    <<: *service
    command: [magdot-calibration, --rig, "${MAGDOT_RIG:-/usr/share/magdot/rigs/body.yaml}", --cal, /data/cal.yaml,
              --wait-subscribers, "1", --wait-timeout, "120"]
    healthcheck: {test: [CMD, magdot, health, calibration], interval: 5s, timeout: 10s, retries: 3, start_period: 10s}

  acquisition:
    <<: *service
    # A replay ends: it is not restarted when it has finished.
    restart: "no"
    command: [magdot-acquisition, --rig, "${MAGDOT_RIG:-/usr/share/magdot/rigs/body.yaml}", --input, /data/session.csv,
              --speed, "${MAGDOT_SPEED:-1}", --wait-subscribers, "1", --wait-timeout, "120"]
    healthcheck: {test: [CMD, magdot, health, acquisition], interval: 5s, timeout: 10s, retries: 3, start_period: 10s}
