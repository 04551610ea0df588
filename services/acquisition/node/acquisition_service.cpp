#include "acquisition/node/acquisition_service.h"

#include <algorithm>
#include <cstdio>
#include <thread>

#include "dds/convert.h"

namespace magdot::acquisition {

namespace {

// How long a resuming source waits for the positions of its units.
constexpr std::chrono::milliseconds kPositionWait{3000};

}  // namespace

AcquisitionService::AcquisitionService(const Rig& rig, double speed, int domain, bool resume)
    : speed_(speed),
      session_(dds::new_session_id()),
      node_("magdot-acquisition", domain),
      out_(node_, dds::kRawTopic),
      status_(node_, "acquisition") {
  // As fast as the readers take: a full history is their pace, not a loss.
  if (speed_ == 0) out_.wait_without_limit();
  if (resume) take_positions(rig);
}

void AcquisitionService::take_positions(const Rig& rig) {
  dds::Reader<msg::StreamPositionPubSubType> in(node_, dds::kStreamPositionTopic, dds::Durability::kLatched);
  std::map<std::string, msg::StreamPosition> last;
  const auto end = std::chrono::steady_clock::now() + kPositionWait;
  while (last.size() < rig.units.size() && std::chrono::steady_clock::now() < end && !dds::stop_requested())
    if (auto p = in.pop(std::chrono::milliseconds(50)))
      if (rig.find_unit(p->unit().to_string())) last[p->unit().to_string()] = *p;
  if (last.empty()) {
    std::fprintf(stderr, "magdot-acquisition: no stream position on %s: a new session\n", dds::kStreamPositionTopic);
    return;
  }
  session_ = last.begin()->second.session();
  for (const auto& [unit, p] : last) {
    if (p.session() != session_) continue;  // another run's position: that unit starts afresh
    seq_[unit] = p.seq() + 1;
    resume_after_[unit] = p.stamp_ns();
  }
  std::fprintf(stderr, "magdot-acquisition: continuing session %llu of %zu units after %.3f s\n",
               static_cast<unsigned long long>(session_), resume_after_.size(),
               dds::to_seconds(resume_after_.begin()->second));
}

void AcquisitionService::wait_until_due(double t_s) {
  if (speed_ <= 0) return;
  if (!t0_) t0_ = t_s, start_ = std::chrono::steady_clock::now();
  const auto due = start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                std::chrono::duration<double>((t_s - *t0_) / speed_));
  // In slices, so that a gap in the recording does not hold off a signal.
  while (std::chrono::steady_clock::now() < due) {
    if (dds::stop_requested()) throw Stopped{};
    std::this_thread::sleep_until(std::min(due, std::chrono::steady_clock::now() + std::chrono::milliseconds(50)));
  }
}

void AcquisitionService::frame(const UnitFrame& f) {
  if (dds::stop_requested()) throw Stopped{};
  ++c_.received;
  const auto after = resume_after_.find(f.unit);
  if (after != resume_after_.end() && dds::to_stamp_ns(f.t_s) <= after->second) {
    ++c_.consumed;  // arrived before the restart
    return;
  }
  wait_until_due(f.t_s);
  // A frame not sent keeps its number for the next one: downstream counts
  // no gap for what is counted here.
  uint64_t& seq = seq_[f.unit];
  msg::UnitFrame m = dds::raw_frame_msg(f, session_, seq, model_);
  if (out_.write(m)) {
    ++c_.published;
    ++seq;
  } else {
    ++c_.lost_after["unsent"];
  }
  c_.stream_stamp_ns = std::max(c_.stream_stamp_ns, m.stamp_ns());
  status_.tick(c_);
}

void AcquisitionService::refuse(const std::string& reason, const std::string& message) {
  ++c_.received;
  c_.refuse("magdot-acquisition", reason, message);
  status_.tick(c_);
}

void AcquisitionService::count_source(const std::string& key, dds::Count lost,
                                      const std::map<std::string, dds::Count>& link) {
  c_.lost_before[key] = lost;
  c_.link = link;
}

void AcquisitionService::stop(std::chrono::milliseconds deadline) {
  c_.unacknowledged = static_cast<dds::Count>(out_.close(deadline));
  status_.final(c_);
}

}  // namespace magdot::acquisition
