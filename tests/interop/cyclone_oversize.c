/* The oversize rows of the bad-frame matrix (docs/services.md): frames of
 * magdot/raw that the bounds of idl/magdot.idl do not admit, written by
 * Cyclone DDS with the unbounded types of magdot_lax.idl.
 *
 *   cyclone_oversize UNIT    a unit id of 4,096 characters, then UNIT's
 *                            frames of 1,000 and of 33 readings (a session
 *                            of their own, numbers 0 and 1)
 *
 * The domain is MAGDOT_DOMAIN. Prints "oversize: 3 frames" once the reader
 * has acknowledged them (or 30 s passed); exit 1 with one line on stderr
 * on a usage or DDS error. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cyclone_dds.h"
#include "magdot_lax.h"

enum { kHugeId = 4096, kMany = 1000, kOneTooMany = 33 };
static const uint64_t kSession = 0x0b16;

static void frame(magdot_msg_UnitFrame *f, char *unit, magdot_msg_SensorReading *buf, uint32_t n, uint64_t seq) {
  memset(f, 0, sizeof *f);
  f->unit = unit;
  f->seq = seq;
  f->session = kSession;
  f->stamp_ns = 1000000000LL * (int64_t)(seq + 1);
  for (uint32_t i = 0; i < n; ++i) {
    memset(&buf[i], 0, sizeof buf[i]);
    buf[i].sensor = (uint16_t)(i % 10);
    buf[i].bx_uT = 20.0f, buf[i].by_uT = 5.0f, buf[i].bz_uT = -40.0f, buf[i].temp_C = 35.0f;
  }
  f->readings._buffer = buf;
  f->readings._length = f->readings._maximum = n;
  f->readings._release = false;
}

int main(int argc, char **argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: cyclone_oversize UNIT\n");
    return 1;
  }
  static char huge[kHugeId + 1];
  static magdot_msg_SensorReading buf[kMany];
  memset(huge, 'u', kHugeId);
  const dds_entity_t p = participant();
  const dds_entity_t w = matched_writer(p, &magdot_msg_UnitFrame_desc, "magdot/raw");
  magdot_msg_UnitFrame f;
  frame(&f, huge, buf, 10, 0);
  write_sample(w, &f);
  frame(&f, argv[1], buf, kMany, 0);
  write_sample(w, &f);
  frame(&f, argv[1], buf, kOneTooMany, 1);
  write_sample(w, &f);
  dds_wait_for_acks(w, DDS_SECS(30));
  printf("oversize: 3 frames\n");
  dds_delete(p);
  return 0;
}
