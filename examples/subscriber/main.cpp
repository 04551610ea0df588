// Prints MagDot's live joint angles, one line per estimate:
//   t_s joint theta_deg phi_deg    (phi "-" for a 1-DoF joint)
// Reads magdot/joint_angles on $MAGDOT_DOMAIN (default 0) until COUNT
// angles came (default: no limit) or none came for IDLE seconds
// (default 10), with the SDK's types and QoS only.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <magdot/client.h>
#include <magdot_idl/magdotPubSubTypes.h>

int main(int argc, char** argv) {
  const long count = argc > 1 ? std::atol(argv[1]) : 0;
  const double idle_s = argc > 2 ? std::atof(argv[2]) : 10.0;
  try {
    magdot::client::Subscription<magdot::msg::JointAnglesPubSubType> angles(magdot::client::kJointAnglesTopic);
    long n = 0;
    while (count == 0 || n < count) {
      const auto a = angles.take(std::chrono::milliseconds(static_cast<long>(idle_s * 1000)));
      if (!a) break;
      char phi[32] = "-";
      if (!std::isnan(a->phi_deg())) std::snprintf(phi, sizeof phi, "%.4f", a->phi_deg());
      std::printf("%.6f %s %.4f %s\n", a->stamp_ns() * 1e-9, a->joint().c_str(), a->theta_deg(), phi);
      std::fflush(stdout);
      ++n;
    }
    std::fprintf(stderr, "magdot_subscriber: %ld angles\n", n);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "magdot_subscriber: %s\n", e.what());
    return 1;
  }
}
