/* Prints MagDot's live joint angles, one line per estimate, as
 * examples/subscriber does:  t_s joint theta_deg phi_deg  (phi "-" for a
 * 1-DoF joint). Reads magdot/joint_angles on $MAGDOT_DOMAIN (default 0)
 * with the services' stream QoS until COUNT angles came (default: no
 * limit) or none came for IDLE seconds (default 10). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "dds/dds.h"
#include "magdot.h"

int main(int argc, char **argv) {
  const long count = argc > 1 ? atol(argv[1]) : 0;
  const double idle_s = argc > 2 ? atof(argv[2]) : 10.0;
  const char *env = getenv("MAGDOT_DOMAIN");
  const dds_entity_t p = dds_create_participant(env ? (dds_domainid_t)atoi(env) : 0, NULL, NULL);
  const dds_entity_t t = dds_create_topic(p, &magdot_msg_JointAngles_desc, "magdot/joint_angles", NULL, NULL);
  dds_qos_t *q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  const dds_entity_t r = dds_create_reader(p, t, q, NULL);
  dds_delete_qos(q);
  if (p < 0 || t < 0 || r < 0) {
    fprintf(stderr, "magdot_cyclone_subscriber: cannot read magdot/joint_angles\n");
    return 1;
  }
  const dds_entity_t ws = dds_create_waitset(p);
  dds_waitset_attach(ws, dds_create_readcondition(r, DDS_ANY_STATE), 0);
  long n = 0;
  void *samples[1] = {NULL};
  dds_sample_info_t info[1];
  while (count == 0 || n < count) {
    if (dds_waitset_wait(ws, NULL, 0, (dds_duration_t)(idle_s * 1e9)) <= 0) break;
    dds_return_t k;
    while ((count == 0 || n < count) && (k = dds_take(r, samples, info, 1, 1)) > 0) {
      if (info[0].valid_data) {
        const magdot_msg_JointAngles *a = samples[0];
        char phi[32] = "-";
        if (!isnan(a->phi_deg)) snprintf(phi, sizeof phi, "%.4f", a->phi_deg);
        printf("%.6f %s %.4f %s\n", (double)a->stamp_ns * 1e-9, a->joint, a->theta_deg, phi);
        fflush(stdout);
        ++n;
      }
      dds_return_loan(r, samples, k);
    }
  }
  fprintf(stderr, "magdot_cyclone_subscriber: %ld angles\n", n);
  dds_delete(p);
  return 0;
}
