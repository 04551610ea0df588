#pragma once
// The one place besides the service mains that speaks Fast DDS: a node's
// participant, the topics of SPEC §6 with their QoS, typed writers and
// readers, and the shutdown signal. The stage libraries never include it.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "common/limits.h"
#include "common/error.h"
#include "dds/peers.h"
#include "magdot/client.h"

namespace magdot::dds {

namespace fdds = eprosima::fastdds::dds;

// SPEC §6 topic names and the instances a topic holds: the SDK's, the one source.
using client::kCalibratedTopic;
using client::kCalibrationTopic;
using client::kJointAnglesTopic;
using client::kMagnetPoseTopic;
using client::kMaxInstances;
using client::kRawTopic;
using client::kSkeletonTopic;
using client::kStatusTopic;
using client::kStreamPositionTopic;

// A stream writer keeps at most kStreamDepth unacknowledged samples per
// instance (unit, joint) before write() waits for its readers. Readers
// acknowledge when a heartbeat asks (every 50 ms, node.cpp), so an instance
// can go no faster than kStreamDepth samples a heartbeat round, which holds
// one elbow to about 1 kHz. 128 let it run at 2 kHz and cut the live body's
// latency, but a writer so far ahead of its readers pays for every held
// sample at each heartbeat: the body demo at full speed on a loaded host
// then stalled its recorders (docs/performance.md). Up to kMaxInstances
// instances (Fast DDS wants room for all of them).
inline constexpr int32_t kStreamDepth = 32;

using client::Durability;

// The receive buffer every UDP transport of a profile or of
// MAGDOT_TRANSPORT=udp asks its sockets for, where the profile sets none.
// At Linux's default (208 KiB) a participant that reads the whole data
// flow (raw, calibrated, angles, skeletons: about 10,000 samples a second
// for the body, on one socket) overflowed: over UDP alone on a 2-core host
// up to 675,000 datagrams dropped in a 20 s run, repaired by
// retransmission seconds late, while the writers waited on it. Linux
// grants at most net.core.rmem_max (docs/services.md, "Transports").
inline constexpr uint32_t kUdpReceiveBufferBytes = 4u << 20;

// A participant that stops announcing itself for this long is taken for
// dead and its endpoints unmatched (unless a profile sets other values).
// Until then a writer holds its samples for a dead reader: at 2 s the
// first output after a stage's crash and restart a second later came
// 0.82-0.92 s after its rediscovery, at 1.5 s 0.07-0.79 s, with busy loops
// beside it too (docs/services.md, "Faults and restarts").
inline constexpr std::chrono::milliseconds kLeaseDuration{1500};
// How often a participant announces itself: three times a lease.
inline constexpr std::chrono::milliseconds kAnnouncementPeriod = kLeaseDuration / 3;

// Fast DDS drops a sample larger than the reader's payload (one beyond the
// IDL's bounds, from a writer with laxer types) with a line in its log and
// no status. Every node's process takes that log: such samples are counted
// here (the process's readers together; as `lost.oversize`), and the log's
// lines go to stderr, one line each, the first kMaxLogLines of them.
inline constexpr long kMaxLogLines = 20;
long middleware_oversize();
// Waits until the middleware's log has been taken: at a stop, before the
// final counts.
void flush_middleware_log();

// The domain: `--domain` when given, else MAGDOT_DOMAIN, else 0.
int domain_from_env(int given = -1);

// SIGINT and SIGTERM set this flag; long loops poll it.
void install_signal_handlers();
bool stop_requested();
void request_stop();
// In a service process (enable_exit_watchdog(), by run_service), ends the
// process with exit code 0 kTeardownDeadline after it has reported its
// counts, if it is still running then: a middleware stuck in its teardown
// cannot hold it. Armed once; elsewhere (tests in-process) it does nothing.
inline constexpr std::chrono::milliseconds kTeardownDeadline{2500};
void enable_exit_watchdog();
// With DDS Security on, why an endpoint may be refused: " (the identity …
// may not `what` it)"; empty without security.
std::string security_hint(const std::string& what);
void arm_exit_watchdog(const std::string& name);

class Node {
 public:
  // Throws Error when the participant cannot be created.
  Node(const std::string& name, int domain);
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  const std::string& name() const { return name_; }
  fdds::DomainParticipant* participant() const { return participant_; }
  fdds::Publisher* publisher() const { return publisher_; }
  fdds::Subscriber* subscriber() const { return subscriber_; }
  // What the participant has seen of the others (for a failed wait's reason).
  const Peers& peers() const { return *peers_; }
  // The topic, registering its type on first use.
  fdds::Topic* topic(const std::string& name, fdds::TypeSupport type);

  static fdds::DataWriterQos writer_qos(Durability d);
  static fdds::DataReaderQos reader_qos(Durability d);

 private:
  std::string name_;
  std::unique_ptr<Peers> peers_;  // outlives the participant that calls it
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
};

// How long one write() may block on full reader histories (the QoS
// max_blocking_time), and how long a writer keeps trying in such slices
// before it gives a sample up as unsent (kWritePatience; a source that
// can wait for its readers sets no limit).
inline constexpr std::chrono::milliseconds kMaxBlocking{100};
inline constexpr std::chrono::milliseconds kWritePatience{2000};

// A typed writer. write() blocks at most kMaxBlocking at a time while the
// readers' histories are full and gives up after its patience, or at a
// stop: what it could not send is counted (unsent()). close() waits, up to
// a deadline, for the readers to acknowledge what was written, and counts
// what they had not by then (unacknowledged()): a stop never waits forever
// on a reader that does not answer.
template <typename PubSub>
class Writer {
 public:
  using Sample = typename PubSub::type;
  Writer(Node& node, const std::string& topic, Durability d = Durability::kStream)
      : Writer(node, topic, Node::writer_qos(d)) {}
  // With QoS of its own: a topic of another system's conventions (ROS 2).
  Writer(Node& node, const std::string& topic, const fdds::DataWriterQos& qos) : node_(node) {
    fdds::Topic* t = node.topic(topic, fdds::TypeSupport(new PubSub()));
    writer_ = node.publisher()->create_datawriter(t, qos);
    if (!writer_) fail(topic, 0, "", "cannot create a writer" + security_hint("publish"));
  }
  ~Writer() {
    if (!closed_) close(std::chrono::milliseconds(0));
    node_.publisher()->delete_datawriter(writer_);
  }
  const Node& node() const { return node_; }
  // No limit: wait for the readers as long as it takes (until a stop).
  void wait_without_limit() { patience_.reset(); }
  void set_patience(std::chrono::milliseconds p) { patience_ = p; }
  // A stop's deadline: past it, once a write has been given up, the next
  // ones are too without waiting, so what a stop still writes (a drain of
  // held frames) ends by then whatever its readers do.
  void give_up_after(std::chrono::steady_clock::time_point t) { deadline_ = t; }
  bool write(Sample& s) {
    using RC = eprosima::fastrtps::types::ReturnCode_t;
    const auto give_up = std::chrono::steady_clock::now() + patience_.value_or(std::chrono::milliseconds(0));
    if (deadline_ && gave_up_ && std::chrono::steady_clock::now() >= *deadline_) {
      ++unsent_;
      return false;
    }
    while (true) {
      // The overload with a handle returns a code (the other one a bool).
      const RC rc = writer_->write(&s, fdds::HANDLE_NIL);
      if (rc == RC::RETCODE_OK) {
        gave_up_ = false;
        return true;
      }
      if (rc != RC::RETCODE_TIMEOUT && rc != RC::RETCODE_OUT_OF_RESOURCES)
        throw std::runtime_error("writing on " + writer_->get_topic()->get_name() + " failed (DDS return code " +
                                 std::to_string(rc()) + ")");
      ++stalls_;  // the readers' histories are full: wait for them, in slices
      const auto now = std::chrono::steady_clock::now();
      if (stop_requested() || (patience_ && now >= give_up) || (deadline_ && now >= *deadline_)) {
        ++unsent_;
        gave_up_ = true;
        return false;
      }
    }
  }
  int matched() const {
    fdds::PublicationMatchedStatus st;
    writer_->get_publication_matched_status(st);
    return st.current_count;
  }
  // Waits until `n` readers are matched; false on timeout or stop. A reader
  // may learn of this writer a moment after it learns of the reader; what
  // is written in that moment waits in the writer's history for the
  // reader's first acknowledgement (at the next heartbeat, 50 ms), so no
  // pause is needed here: one of 250 ms held every start and restart back.
  bool wait_for_readers(int n, std::chrono::milliseconds timeout) const {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (matched() < n) {
      if (stop_requested() || std::chrono::steady_clock::now() > end) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return true;
  }
  // Waits up to `deadline` until every matched reader has acknowledged
  // what was written; true when they all had.
  bool flush(std::chrono::milliseconds deadline) {
    using RC = eprosima::fastrtps::types::ReturnCode_t;
    const auto end = std::chrono::steady_clock::now() + deadline;
    while (true) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
      const auto slice = std::max(std::chrono::milliseconds(0), std::min(left, std::chrono::milliseconds(100)));
      if (writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(slice.count() / 1000.0)) == RC::RETCODE_OK)
        return true;
      if (left <= std::chrono::milliseconds(0)) return false;
    }
  }
  // The last flush: what is still unacknowledged after `deadline` is taken
  // out of the history (so that tearing down waits for nobody) and counted.
  long close(std::chrono::milliseconds deadline) {
    if (closed_) return unacknowledged_;
    closed_ = true;
    if (!flush(deadline)) {
      size_t removed = 0;
      writer_->clear_history(&removed);
      unacknowledged_ = static_cast<long>(removed);
    }
    return unacknowledged_;
  }
  long stalls() const { return stalls_; }
  long unsent() const { return unsent_; }
  long unacknowledged() const { return unacknowledged_; }

 private:
  Node& node_;
  fdds::DataWriter* writer_ = nullptr;
  std::optional<std::chrono::milliseconds> patience_ = kWritePatience;
  std::optional<std::chrono::steady_clock::time_point> deadline_;
  long stalls_ = 0, unsent_ = 0, unacknowledged_ = 0;
  bool closed_ = false, gave_up_ = false;
};

// A typed reader: the listener takes every sample into a queue that the
// node's loop drains with pop(). The queue holds at most kMaxQueued samples:
// beyond that the oldest is dropped and counted (overflowed()), so a
// consumer that cannot keep up loses old samples, counted, rather than
// memory and latency growing without end. (Holding samples back in the
// listener would stall the participant's receive thread, and with it the
// acknowledgements the node's own writers wait for.) Samples the middleware
// reports lost or rejected are counted too.
// Samples a Reader queues at most: 100 s of the ten-joint body at 50 Hz.
inline constexpr size_t kMaxQueued = limits::kMaxQueuedSamples;
// Transit times a Reader keeps for latency_us(): the first 2^18 samples.
inline constexpr size_t kMaxLatencies = 1u << 18;

template <typename PubSub>
class Reader : private fdds::DataReaderListener {
 public:
  using Sample = typename PubSub::type;
  Reader(Node& node, const std::string& topic, Durability d = Durability::kStream) : node_(node) {
    fdds::Topic* t = node.topic(topic, fdds::TypeSupport(new PubSub()));
    reader_ = node.subscriber()->create_datareader(t, Node::reader_qos(d), this);
    if (!reader_) fail(topic, 0, "", "cannot create a reader" + security_hint("subscribe"));
  }
  ~Reader() {
    reader_->set_listener(nullptr);
    node_.subscriber()->delete_datareader(reader_);
  }
  // The next sample, waiting up to `timeout`; nullopt when none came.
  std::optional<Sample> pop(std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!ready_.wait_for(lock, timeout, [&] { return !queue_.empty(); })) return std::nullopt;
    Sample s = std::move(queue_.front());
    queue_.pop_front();
    ++popped_;
    return s;
  }
  // At a stop: takes no more from the middleware, and returns how many
  // samples it had delivered that were never popped (queued, or still in
  // the reader's history), which are then discarded.
  size_t detach() {
    reader_->set_listener(nullptr);
    flush_middleware_log();
    std::lock_guard<std::mutex> lock(mutex_);
    Sample s;
    fdds::SampleInfo info;
    size_t left = queue_.size();
    while (reader_->take_next_sample(&s, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      if (info.valid_data) ++left, ++received_;
    queue_.clear();
    return left;
  }
  // Samples handed out by pop().
  long popped() const { return popped_; }
  long received() const { return received_; }
  long overflowed() const { return overflowed_; }
  // Samples taken from the middleware and not yet popped.
  size_t pending() {
    std::lock_guard<std::mutex> lock(mutex_);
    return queue_.size();
  }
  // Samples the middleware reported lost, and refused.
  long lost() const { return lost_; }
  long rejected() const { return rejected_; }
  // The p-quantile (0..1) of the samples' transit, from their writer's
  // source time stamp to their arrival here (µs, both this machine's wall
  // clock or, across machines, clocks in sync); -1 before any sample. Over
  // the first kMaxLatencies samples.
  double latency_us(double p) const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (latency_us_.empty()) return -1.0;
    std::vector<float> v = latency_us_;
    const size_t k = static_cast<size_t>(p * static_cast<double>(v.size() - 1));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return v[k];
  }
  int matched() const {
    fdds::SubscriptionMatchedStatus st;
    reader_->get_subscription_matched_status(st);
    return st.current_count;
  }

 private:
  void on_data_available(fdds::DataReader* reader) override {
    // Each transport has its own receive thread: take and queue under one
    // lock. A backlog is taken instance by instance (key by key), so the
    // samples of one take are put back in the order they were written:
    // by their source time stamp, then their writer's sequence number.
    std::lock_guard<std::mutex> lock(mutex_);
    Sample s;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&s, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      taken_.push_back({{info.source_timestamp.to_ns(), info.sample_identity.sequence_number().to64long()}, s});
      if (latency_us_.size() < kMaxLatencies)
        latency_us_.push_back(static_cast<float>(
            static_cast<double>(info.reception_timestamp.to_ns() - info.source_timestamp.to_ns()) * 1e-3));
    }
    if (taken_.empty()) return;
    std::stable_sort(taken_.begin(), taken_.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (auto& t : taken_) {
      if (queue_.size() >= kMaxQueued) {
        queue_.pop_front();
        ++overflowed_;
      }
      queue_.push_back(std::move(t.second));
      ++received_;
    }
    taken_.clear();
    ready_.notify_one();
  }
  void on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& st) override { lost_ = st.total_count; }
  void on_requested_incompatible_qos(fdds::DataReader* r, const fdds::RequestedIncompatibleQosStatus& st) override {
    std::fprintf(stderr, "%s: a writer of %s offers incompatible QoS (policy %u)\n", node_.name().c_str(),
                 r->get_topicdescription()->get_name().c_str(), static_cast<unsigned>(st.last_policy_id));
  }
  void on_sample_rejected(fdds::DataReader*, const eprosima::fastrtps::SampleRejectedStatus& st) override {
    rejected_ = st.total_count;
  }

  Node& node_;
  fdds::DataReader* reader_ = nullptr;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<Sample> queue_;
  // One take's samples by (source time stamp ns, writer's sequence number).
  std::vector<std::pair<std::pair<int64_t, uint64_t>, Sample>> taken_;
  std::vector<float> latency_us_;
  std::atomic<long> received_{0}, popped_{0}, lost_{0}, rejected_{0}, overflowed_{0};
};

}  // namespace magdot::dds
