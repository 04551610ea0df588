/* A ROS 2 subscriber as any ROS 2 program is on the wire, without ROS 2:
 * Cyclone DDS (the DDS of several ROS 2 releases) with types from ROS 2's
 * message definitions (tests/interop/ros2_msgs.idl, Cyclone's idlc), on
 * ROS 2's topic names and QoS.
 *
 *   cyclone_ros2_peer OUT_DIR IDLE_S TIMEOUT_S
 *
 * Reads rt/joint_states and rt/tf (reliable, volatile) until IDLE_S pass
 * without a joint state (after the first) or TIMEOUT_S in all, and
 * rt/tf_static and rt/robot_description (reliable, transient-local). Writes
 * OUT_DIR/joint_states.csv (stamp_ns,name,position_rad), OUT_DIR/tf.csv and
 * OUT_DIR/tf_static.csv (stamp_ns,parent,child,x_m,y_m,z_m,qx,qy,qz,qw) and
 * OUT_DIR/robot_description.urdf. Prints "matched" once both stream readers
 * have a writer. Exit 0, or 1 with one line on stderr. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cyclone_dds.h"
#include "ros2_msgs.h"

static FILE *open_out(const char *dir, const char *name) {
  char path[4096];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *f = fopen(path, "w");
  if (!f) {
    fprintf(stderr, "cyclone_ros2_peer: cannot write %s\n", path);
    exit(1);
  }
  return f;
}

static dds_entity_t ros2_reader(dds_entity_t p, const dds_topic_descriptor_t *desc, const char *topic, int latched) {
  const dds_entity_t t = dds_create_topic(p, desc, topic, NULL, NULL);
  dds_qos_t *q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  if (latched) {
    dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  } else {
    /* Keep all: a slow test machine must not lose what came. */
    dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  }
  const dds_entity_t r = t < 0 ? t : dds_create_reader(p, t, q, NULL);
  dds_delete_qos(q);
  if (r < 0) {
    fprintf(stderr, "cyclone_ros2_peer: cannot read %s\n", topic);
    exit(1);
  }
  return r;
}

static double stamp(const builtin_interfaces_msg_dds__Time_ *t) { return (double)t->sec * 1e9 + (double)t->nanosec; }

static void tf_rows(FILE *out, const tf2_msgs_msg_dds__TFMessage_ *m) {
  for (uint32_t i = 0; i < m->transforms._length; ++i) {
    const geometry_msgs_msg_dds__TransformStamped_ *t = &m->transforms._buffer[i];
    const geometry_msgs_msg_dds__Transform_ *x = &t->transform;
    fprintf(out, "%.0f,%s,%s,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f\n", stamp(&t->header.stamp), t->header.frame_id,
            t->child_frame_id, x->translation.x, x->translation.y, x->translation.z, x->rotation.x, x->rotation.y,
            x->rotation.z, x->rotation.w);
  }
}

static void joint_rows(FILE *out, const sensor_msgs_msg_dds__JointState_ *m) {
  if (m->name._length != m->position._length) {
    fprintf(stderr, "cyclone_ros2_peer: a joint state of %u names and %u positions\n", m->name._length,
            m->position._length);
    exit(1);
  }
  for (uint32_t i = 0; i < m->name._length; ++i)
    fprintf(out, "%.0f,%s,%.12f\n", stamp(&m->header.stamp), m->name._buffer[i], m->position._buffer[i]);
}

/* Takes what `r` holds; `row` writes each sample. Returns how many. */
static long take_all(dds_entity_t r, FILE *out, void (*row)(FILE *, const void *)) {
  enum { kBatch = 32 };
  void *samples[kBatch] = {0};
  dds_sample_info_t infos[kBatch];
  long n = 0;
  for (;;) {
    const dds_return_t k = dds_take(r, samples, infos, kBatch, kBatch);
    if (k <= 0) break;
    for (int i = 0; i < k; ++i)
      if (infos[i].valid_data) row(out, samples[i]), ++n;
    dds_return_loan(r, samples, k);
  }
  return n;
}

static void joint_row(FILE *f, const void *s) { joint_rows(f, s); }
static void tf_row(FILE *f, const void *s) { tf_rows(f, s); }
static void urdf_row(FILE *f, const void *s) {
  rewind(f);
  fputs(((const std_msgs_msg_dds__String_ *)s)->data, f);
}

int main(int argc, char **argv) {
  if (argc != 4) {
    fprintf(stderr, "usage: cyclone_ros2_peer OUT_DIR IDLE_S TIMEOUT_S\n");
    return 1;
  }
  const char *dir = argv[1];
  const double idle_s = atof(argv[2]), timeout_s = atof(argv[3]);
  const dds_entity_t p = participant();
  const dds_entity_t js = ros2_reader(p, &sensor_msgs_msg_dds__JointState__desc, "rt/joint_states", 0);
  const dds_entity_t tf = ros2_reader(p, &tf2_msgs_msg_dds__TFMessage__desc, "rt/tf", 0);
  const dds_entity_t tfs = ros2_reader(p, &tf2_msgs_msg_dds__TFMessage__desc, "rt/tf_static", 1);
  const dds_entity_t desc = ros2_reader(p, &std_msgs_msg_dds__String__desc, "rt/robot_description", 1);
  FILE *js_out = open_out(dir, "joint_states.csv"), *tf_out = open_out(dir, "tf.csv");
  FILE *tfs_out = open_out(dir, "tf_static.csv"), *urdf_out = open_out(dir, "robot_description.urdf");
  fputs("stamp_ns,name,position_rad\n", js_out);
  fputs("stamp_ns,parent,child,x_m,y_m,z_m,qx,qy,qz,qw\n", tf_out);
  fputs("stamp_ns,parent,child,x_m,y_m,z_m,qx,qy,qz,qw\n", tfs_out);
  const dds_entity_t ws = dds_create_waitset(p);
  dds_waitset_attach(ws, dds_create_readcondition(js, DDS_ANY_STATE), js);
  dds_waitset_attach(ws, dds_create_readcondition(tf, DDS_ANY_STATE), tf);
  const double start = now_s();
  double last = start;
  long n_js = 0, n_tf = 0, n_tfs = 0, n_desc = 0;
  int matched = 0;
  for (;;) {
    const double t = now_s();
    if (!matched) {
      dds_subscription_matched_status_t a, b;
      if (dds_get_subscription_matched_status(js, &a) == DDS_RETCODE_OK &&
          dds_get_subscription_matched_status(tf, &b) == DDS_RETCODE_OK && a.current_count > 0 &&
          b.current_count > 0) {
        printf("matched\n");
        fflush(stdout);
        matched = 1;
      }
    }
    if (t - start > timeout_s || (n_js > 0 && t - last > idle_s)) break;
    dds_waitset_wait(ws, NULL, 0, DDS_MSECS(50));
    const long k = take_all(js, js_out, joint_row);
    if (k > 0) n_js += k, last = now_s();
    n_tf += take_all(tf, tf_out, tf_row);
    n_tfs += take_all(tfs, tfs_out, tf_row);
    n_desc += take_all(desc, urdf_out, urdf_row);
  }
  n_tf += take_all(tf, tf_out, tf_row);
  n_tfs += take_all(tfs, tfs_out, tf_row);
  n_desc += take_all(desc, urdf_out, urdf_row);
  fclose(js_out), fclose(tf_out), fclose(tfs_out), fclose(urdf_out);
  fprintf(stderr, "cyclone_ros2_peer: %ld joint states, %ld tf, %ld tf_static, %ld robot descriptions\n", n_js, n_tf,
          n_tfs, n_desc);
  dds_delete(p);
  return n_js > 0 && n_desc > 0 && n_tfs > 0 ? 0 : 1;
}
