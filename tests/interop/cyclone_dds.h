/* What the Cyclone DDS test programs share: the participant on
 * MAGDOT_DOMAIN, the stream QoS of docs/services.md, a monotonic clock, a
 * write that waits out a full history. */
#ifndef MAGDOT_TESTS_INTEROP_CYCLONE_DDS_H
#define MAGDOT_TESTS_INTEROP_CYCLONE_DDS_H

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "dds/dds.h"

static inline double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static inline dds_entity_t participant(void) {
  const char *env = getenv("MAGDOT_DOMAIN");
  const dds_entity_t p = dds_create_participant(env ? (dds_domainid_t)atoi(env) : 0, NULL, NULL);
  if (p < 0) {
    fprintf(stderr, "cyclone: cannot create a participant: %s\n", dds_strretcode(p));
    exit(1);
  }
  return p;
}

static inline dds_qos_t *stream_qos(void) {
  dds_qos_t *q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  return q;
}

/* A stream endpoint of `topic` (a reader, or a writer), or exit 1. */
static inline dds_entity_t stream_endpoint(dds_entity_t p, const dds_topic_descriptor_t *desc, const char *topic,
                                           int writer) {
  const dds_entity_t t = dds_create_topic(p, desc, topic, NULL, NULL);
  dds_qos_t *q = stream_qos();
  const dds_entity_t e = t < 0 ? t : writer ? dds_create_writer(p, t, q, NULL) : dds_create_reader(p, t, q, NULL);
  dds_delete_qos(q);
  if (e < 0) {
    fprintf(stderr, "cyclone: cannot %s %s\n", writer ? "write" : "read", topic);
    exit(1);
  }
  return e;
}

static inline dds_entity_t stream_reader(dds_entity_t p, const dds_topic_descriptor_t *desc, const char *topic) {
  return stream_endpoint(p, desc, topic, 0);
}

/* A stream writer of `topic`, once a reader has matched (30 s at most) and
 * had time for its side of discovery. */
static inline dds_entity_t matched_writer(dds_entity_t p, const dds_topic_descriptor_t *desc, const char *topic) {
  const dds_entity_t w = stream_endpoint(p, desc, topic, 1);
  dds_set_status_mask(w, DDS_PUBLICATION_MATCHED_STATUS);
  const double deadline = now_s() + 30;
  for (;;) {
    dds_publication_matched_status_t st;
    dds_get_publication_matched_status(w, &st);
    if (st.current_count > 0) break;
    if (now_s() > deadline) {
      fprintf(stderr, "cyclone: no reader of %s within 30 s\n", topic);
      exit(1);
    }
    dds_sleepfor(DDS_MSECS(20));
  }
  dds_sleepfor(DDS_MSECS(300)); /* the reader's side of discovery */
  return w;
}

static inline void write_sample(dds_entity_t w, const void *sample) {
  dds_return_t rc;
  while ((rc = dds_write(w, sample)) == DDS_RETCODE_TIMEOUT) {
  }
  if (rc != DDS_RETCODE_OK) {
    fprintf(stderr, "cyclone: write failed: %s\n", dds_strretcode(rc));
    exit(1);
  }
}

#endif
