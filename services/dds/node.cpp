#include "dds/node.h"
#include "dds/thread_id.h"

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include <atomic>
#include <cstdio>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include "common/error.h"
#include "dds/security.h"

namespace magdot::dds {
namespace {

std::atomic<long> oversize{0};

class MiddlewareLog : public eprosima::fastdds::dds::LogConsumer {
 public:
  explicit MiddlewareLog(std::string name) : name_(std::move(name)) {}
  void Consume(const eprosima::fastdds::dds::Log::Entry& e) override {
    // RTPS_READER_HISTORY: "Change payload size of 'N' bytes is larger than
    // the history payload size of 'M' bytes and cannot be resized."
    if (e.message.find("larger than the history payload size") != std::string::npos) ++oversize;
    if (lines_ < kMaxLogLines) {
      std::fprintf(stderr, "%s: middleware: %s: %s\n", name_.c_str(), e.context.category ? e.context.category : "",
                   e.message.c_str());
    } else if (lines_ == kMaxLogLines) {
      std::fprintf(stderr, "%s: middleware: more log lines, not shown\n", name_.c_str());
    }
    ++lines_;
  }

 private:
  std::string name_;
  long lines_ = 0;
};

void take_middleware_log(const std::string& name) {
  static std::once_flag once;
  std::call_once(once, [&] {
    namespace fl = eprosima::fastdds::dds;
    fl::Log::ClearConsumers();
    fl::Log::RegisterConsumer(std::make_unique<MiddlewareLog>(name));
    // Fast DDS's warnings too (its transports' port resets, …), when asked:
    // by default only its errors.
    if (const char* v = std::getenv("MAGDOT_DDS_LOG"); v && *v) {
      if (std::string(v) == "warning")
        fl::Log::SetVerbosity(fl::Log::Warning);
      else
        std::fprintf(stderr, "%s: MAGDOT_DDS_LOG=%s ignored: the one value known is \"warning\"\n", name.c_str(), v);
    }
  });
}

std::atomic<bool> g_stop{false};

void stream_limits(fdds::ResourceLimitsQosPolicy& r) {
  r.max_instances = kMaxInstances;
  r.max_samples_per_instance = kStreamDepth;
  r.max_samples = kMaxInstances * kStreamDepth;
}

// One sample per instance, as many instances as a stream has (the units of
// magdot/stream_position, the services of magdot/status): Fast DDS's
// default of 10 instances would make the eleventh wait.
void latched_limits(fdds::ResourceLimitsQosPolicy& r) {
  r.max_instances = kMaxInstances;
  r.max_samples_per_instance = 1;
  r.max_samples = kMaxInstances;
}

extern "C" void on_signal(int) { g_stop = true; }

// Whether the participant authenticates the others: DDS Security, by
// MAGDOT_SECURITY or by a profile.
bool authenticates(const fdds::DomainParticipantQos& qos) {
  for (const auto& p : qos.properties().properties())
    if (p.name() == "dds.sec.auth.plugin") return true;
  return false;
}

}  // namespace

int domain_from_env(int given) {
  if (given >= 0) return given;
  try {
    return client::domain_from_env();
  } catch (const std::invalid_argument& e) {
    throw Error(e.what());
  }
}

void install_signal_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}
bool stop_requested() { return g_stop; }
void request_stop() { g_stop = true; }

static std::atomic<bool> g_watchdog{false};

void enable_exit_watchdog() { g_watchdog = true; }

void arm_exit_watchdog(const std::string& name) {
  if (!g_watchdog) return;
  static std::once_flag once;
  const auto deadline = kTeardownDeadline;
  std::call_once(once, [name, deadline] {
    std::thread([name, deadline] {
      std::this_thread::sleep_for(deadline);
      // The counts are out already: only the middleware's teardown is left.
      std::fprintf(stderr, "%s: the middleware did not shut down within %.1f s; exiting without it\n", name.c_str(),
                   std::chrono::duration<double>(deadline).count());
      std::fflush(stderr);
      std::_Exit(0);
    }).detach();
  });
}

static void apply_liveliness_defaults(fdds::DomainParticipantQos& qos) {
  auto& d = qos.wire_protocol().builtin.discovery_config;
  const eprosima::fastrtps::rtps::DiscoverySettings library_default;
  // A participant that dies unannounced (SIGKILL) holds its writers'
  // histories until its lease ends: 20 s by default. Ours end after
  // kLeaseDuration, so a dead reader stops holding back the stream soon; a
  // profile that sets other values keeps them.
  if (d.leaseDuration == library_default.leaseDuration &&
      d.leaseDuration_announcementperiod == library_default.leaseDuration_announcementperiod) {
    d.leaseDuration = eprosima::fastrtps::Duration_t(kLeaseDuration.count() / 1000.0);
    d.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(kAnnouncementPeriod.count() / 1000.0);
  }
}

namespace rtps = eprosima::fastdds::rtps;

template <typename Kind>
static bool is_a(const std::shared_ptr<rtps::TransportDescriptorInterface>& d) {
  return dynamic_cast<const Kind*>(d.get()) != nullptr;
}

// MAGDOT_TRANSPORT=udp: UDP alone, shared memory taken out of a profile's
// transports too. Containers that share a kernel but not /dev/shm would
// otherwise try it and lose the samples. Unset (or "default"): the
// profile's transports, or Fast DDS's own (UDP and shared memory).
static void apply_transport(fdds::DomainParticipantQos& qos) {
  const char* v = std::getenv("MAGDOT_TRANSPORT");
  const std::string want = v && *v ? v : "default";
  if (want == "default") return;
  if (want != "udp") fail("MAGDOT_TRANSPORT", 0, "", "expected udp or default, not '" + want + "'");
  auto& ts = qos.transport().user_transports;
  ts.erase(std::remove_if(ts.begin(), ts.end(), is_a<rtps::SharedMemTransportDescriptor>), ts.end());
  const bool builtin = qos.transport().use_builtin_transports;
  qos.transport().use_builtin_transports = false;
  if ((builtin || ts.empty()) && std::none_of(ts.begin(), ts.end(), is_a<rtps::UDPv4TransportDescriptor>))
    ts.push_back(std::make_shared<rtps::UDPv4TransportDescriptor>());
}

// Fast DDS 2.9's shared memory after a crash: a killed process leaves its
// port's segment behind (/dev/shm/fastrtps_portN and its lock file, no
// longer locked). A peer that was writing to it takes it for dead and makes
// it anew; a service restarted on the same port then takes the peer's new
// segment for dead in its turn and makes another, and the peer goes on
// writing into the one it made, which no one reads: the restarted service
// hears nothing from that peer, ever (docs/services.md, "A service
// restarted after a crash").
// Fast DDS starts every process's participant at index 0 and moves on past
// ports that are held, so it takes a dead process's port again. A
// participant that uses shared memory here starts at the first index whose
// ports have neither a segment nor its lock file, among those its peers look
// for by unicast (maxInitialPeersRange): a port a dead process left is not
// taken again (until removed while no participant runs: `fastdds shm clean`
// leaves them). A profile's own participantID is kept; with every such
// index taken, Fast DDS chooses as before.
static bool uses_shared_memory(const fdds::DomainParticipantQos& qos) {
  const auto& ts = qos.transport().user_transports;
  return qos.transport().use_builtin_transports ||
         std::any_of(ts.begin(), ts.end(), is_a<rtps::SharedMemTransportDescriptor>);
}

// Returns whether it set one.
static bool choose_participant_index(fdds::DomainParticipantQos& qos, int domain) {
  auto& wire = qos.wire_protocol();
  if (wire.participant_id >= 0 || !uses_shared_memory(qos)) return false;
  uint32_t range = 0;
  auto narrow = [&](const rtps::UDPv4TransportDescriptor& u) {
    range = range == 0 ? u.maxInitialPeersRange : std::min(range, u.maxInitialPeersRange);
  };
  if (qos.transport().use_builtin_transports) narrow(rtps::UDPv4TransportDescriptor());
  for (const auto& d : qos.transport().user_transports)
    if (const auto* u = dynamic_cast<const rtps::UDPv4TransportDescriptor*>(d.get())) narrow(*u);
  if (range == 0) range = rtps::UDPv4TransportDescriptor().maxInitialPeersRange;
  const auto& port = wire.port;
  auto left_behind = [&](uint32_t index, uint16_t offset) {
    const uint32_t n = port.portBase + port.domainIDGain * static_cast<uint32_t>(domain) + offset +
                       port.participantIDGain * index;
    const std::string segment = "/dev/shm/fastrtps_port" + std::to_string(n);
    std::error_code ec;
    return std::filesystem::exists(segment, ec) || std::filesystem::exists(segment + "_el", ec);
  };
  for (uint32_t i = 0; i < range; ++i)
    if (!left_behind(i, port.offsetd1) && !left_behind(i, port.offsetd3)) {
      wire.participant_id = static_cast<int32_t>(i);
      return true;
    }
  return false;
}

// kUdpReceiveBufferBytes for every UDP transport that sets no receive
// buffer of its own (a copy: a profile's descriptor is shared). Fast DDS's
// built-in transports are left as they are: there the same setting would
// also size the shared-memory segment.
// Returns the largest receive buffer the UDP transports ask for (0: none).
static uint32_t apply_receive_buffers(fdds::DomainParticipantQos& qos) {
  uint32_t asked = 0;
  for (auto& d : qos.transport().user_transports)
    if (const auto* u = dynamic_cast<const rtps::UDPv4TransportDescriptor*>(d.get())) {
      if (u->receiveBufferSize == 0) {
        auto sized = std::make_shared<rtps::UDPv4TransportDescriptor>(*u);
        sized->receiveBufferSize = kUdpReceiveBufferBytes;
        d = sized;
      }
      asked = std::max(asked, static_cast<const rtps::UDPv4TransportDescriptor&>(*d).receiveBufferSize);
    }
  return asked;
}

// Linux grants a socket at most net.core.rmem_max, silently: once a
// process, one line when that is less than the transports ask.
static void note_capped_receive_buffers(const std::string& name, uint32_t asked) {
  long rmem_max = 0;
  std::ifstream("/proc/sys/net/core/rmem_max") >> rmem_max;
  if (asked == 0 || rmem_max <= 0 || static_cast<unsigned long>(rmem_max) >= asked) return;
  static std::once_flag once;
  std::call_once(once, [&] {
    std::fprintf(stderr,
                 "%s: UDP receive buffers held to %ld bytes by net.core.rmem_max (asked for %u): a reader of "
                 "several streams may overflow and wait for retransmission; raise it, e.g. sysctl -w "
                 "net.core.rmem_max=%u (docs/services.md, \"Transports\")\n",
                 name.c_str(), rmem_max, asked, asked);
  });
}

long middleware_oversize() { return oversize; }

std::string security_hint(const std::string& what) {
  const char* s = std::getenv("MAGDOT_SECURITY");
  if (!s || !*s) return "";
  return std::string(" (the identity ") + s + " may not " + what + " it: see its permissions.xml)";
}

void flush_middleware_log() { eprosima::fastdds::dds::Log::Flush(); }

Node::Node(const std::string& name, int domain) : name_(name) {
  cache_thread_ids();
  take_middleware_log(name);
  // The default QoS, which a profiles file (FASTRTPS_DEFAULT_PROFILES_FILE,
  // or DEFAULT_FASTRTPS_PROFILES.xml in the working directory) sets.
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  factory->load_profiles();  // once per process; reads the file named by the variable
  fdds::DomainParticipantQos qos = factory->get_default_participant_qos();
  qos.name(name);
  apply_liveliness_defaults(qos);
  apply_transport(qos);
  note_capped_receive_buffers(name, apply_receive_buffers(qos));
  const bool chosen = choose_participant_index(qos, domain);
  // MAGDOT_SECURITY=DIR/NAME: authenticated, access-controlled, encrypted.
  if (const char* s = std::getenv("MAGDOT_SECURITY"); s && *s) apply_security(qos, s);
  // The listener hears of discovery and authentication only (no status of
  // the node's readers and writers, which have their own).
  peers_ = std::make_unique<Peers>(authenticates(qos));
  participant_ = factory->create_participant(domain, qos, peers_.get(), fdds::StatusMask::none());
  if (!participant_ && chosen) {
    // The index is one this process's other participants hold (made
    // without a Node, their ports elsewhere): Fast DDS's own choice.
    qos.wire_protocol().participant_id = -1;
    participant_ = factory->create_participant(domain, qos, peers_.get(), fdds::StatusMask::none());
  }
  if (!participant_) {
    const char* s = std::getenv("MAGDOT_SECURITY");
    fail("--domain", 0, "", "cannot create a DDS participant on domain " + std::to_string(domain) +
                                (s && *s ? std::string(" with the identity ") + s +
                                               " (its certificate, key or signed permissions are refused)"
                                         : std::string()));
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) fail("--domain", 0, "", "cannot create a publisher or subscriber");
}

Node::~Node() {
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* Node::topic(const std::string& name, fdds::TypeSupport type) {
  if (fdds::TopicDescription* d = participant_->lookup_topicdescription(name)) return static_cast<fdds::Topic*>(d);
  type.register_type(participant_);
  fdds::Topic* t = participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (!t) throw std::runtime_error("cannot create the topic " + name);
  return t;
}

fdds::DataWriterQos Node::writer_qos(Durability d) {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  // magdot/calibration carries the whole file, of no fixed size.
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  // Acknowledgements free the writer's history: ask for them often, so a
  // fast stream does not wait on the default 3 s heartbeat. (Every 10 ms
  // cut the body's frame-to-angle p99 from 11 to 2-3 ms and let one elbow
  // run at 2 kHz, but secured services on a loaded host then fell behind:
  // docs/performance.md.)
  q.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 50'000'000);
  q.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(kMaxBlocking.count() / 1000.0);
  if (d == Durability::kStream) {
    q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    stream_limits(q.resource_limits());
  } else {
    q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = 1;
    q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
    latched_limits(q.resource_limits());
  }
  return q;
}

fdds::DataReaderQos Node::reader_qos(Durability d) { return client::reader_qos(d); }

}  // namespace magdot::dds
