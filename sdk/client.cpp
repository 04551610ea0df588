#include "magdot/client.h"

#include <cstdlib>

namespace magdot::client {

namespace fdds = eprosima::fastdds::dds;

fdds::DataReaderQos reader_qos(Durability d) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  // magdot/calibration carries the whole file, of no fixed size.
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  if (d == Durability::kStream) {
    q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    // A bound here would only make the reader refuse samples, which the
    // writer then resends out of order: the reader's owner bounds its queue.
    q.resource_limits().max_samples = fdds::LENGTH_UNLIMITED;
    q.resource_limits().max_instances = fdds::LENGTH_UNLIMITED;
    q.resource_limits().max_samples_per_instance = fdds::LENGTH_UNLIMITED;
  } else {
    q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = 1;
    q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
    q.resource_limits().max_instances = kMaxInstances;
    q.resource_limits().max_samples_per_instance = 1;
    q.resource_limits().max_samples = kMaxInstances;
  }
  return q;
}

int domain_from_env() {
  const char* env = std::getenv("MAGDOT_DOMAIN");
  if (!env || !*env) return 0;
  char* end = nullptr;
  const long d = std::strtol(env, &end, 10);
  if (*end || d < 0 || d > kMaxDomain)
    throw std::invalid_argument("MAGDOT_DOMAIN: not a domain id in 0.." + std::to_string(kMaxDomain) + ": '" + env + "'");
  return static_cast<int>(d);
}

}  // namespace magdot::client
