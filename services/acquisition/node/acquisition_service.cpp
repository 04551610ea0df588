#include "acquisition/node/acquisition_service.h"

#include <algorithm>
#include <thread>

#include "dds/convert.h"

namespace magdot::acquisition {

AcquisitionService::AcquisitionService(const Rig& rig, double speed, int domain)
    : speed_(speed),
      session_(dds::new_session_id()),
      node_("magdot-acquisition", domain),
      out_(node_, dds::kRawTopic),
      status_(node_, "acquisition") {
  // As fast as the readers take: a full history is their pace, not a loss.
  if (speed_ == 0) out_.wait_without_limit();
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

void AcquisitionService::stop(std::chrono::milliseconds deadline) {
  c_.unacknowledged = static_cast<dds::Count>(out_.close(deadline));
  status_.final(c_);
}

}  // namespace magdot::acquisition
