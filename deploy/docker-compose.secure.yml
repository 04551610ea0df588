# deploy/docker-compose.yml with DDS Security on: each container runs as its
# own identity of a `magdot security` directory, mounted read-only, and the
# healthchecks read magdot/status as the identity `health`.
#
#   magdot security init sec; magdot security add sec acquisition … (docs/security.md,
#   including `health --subscribe magdot/status`); the key files readable by
#   the image's user (docker run --rm magdot:0.1.0 id -u), ca.key kept away.
#   MAGDOT_SECURITY_DIR=$PWD/sec MAGDOT_DATA=$PWD/data \
#     docker-compose -f deploy/docker-compose.yml -f deploy/docker-compose.secure.yml up
x-secured: &secured
  volumes: ["${MAGDOT_SECURITY_DIR:-./security}:/security:ro"]

services:
  record-angles:
    <<: *secured
    environment: {MAGDOT_SECURITY: /security/recorder}
  record-skeleton:
    <<: *secured
    environment: {MAGDOT_SECURITY: /security/recorder}
  body-model:
    <<: *secured
    environment: {MAGDOT_SECURITY: /security/body_model}
    healthcheck: {test: [CMD, env, MAGDOT_SECURITY=/security/health, magdot, health, body_model]}
  tracking:
    <<: *secured
    environment: {MAGDOT_SECURITY: /security/tracking}
    healthcheck: {test: [CMD, env, MAGDOT_SECURITY=/security/health, magdot, health, tracking]}
  calibration:
    <<: *secured
    environment: {MAGDOT_SECURITY: /security/calibration}
    healthcheck: {test: [CMD, env, MAGDOT_SECURITY=/security/health, magdot, health, calibration]}
  acquisition:
    <<: *secured
    environment: {MAGDOT_SECURITY: /security/acquisition}
    healthcheck: {test: [CMD, env, MAGDOT_SECURITY=/security/health, magdot, health, acquisition]}
