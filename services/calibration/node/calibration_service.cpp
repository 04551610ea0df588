#include "calibration/node/calibration_service.h"

#include <chrono>

#include "common/error.h"
#include "dds/convert.h"

namespace magdot::calibration {
namespace {

std::optional<Calibration> load_for(const Rig& rig, const std::string& path) {
  if (path.empty()) return std::nullopt;
  Calibration cal = load_calibration(path);
  cal.check_against(rig);
  return cal;
}

}  // namespace

CalibrationService::CalibrationService(const Rig& rig, const std::string& cal_path, int domain)
    : rig_(rig),
      cal_(load_for(rig, cal_path)),
      corrector_(rig, cal_ ? &*cal_ : nullptr),
      node_("magdot-calibration", domain),
      status_(node_, "calibration"),
      doc_out_(node_, dds::kCalibrationTopic, dds::Durability::kLatched),
      out_(node_, dds::kCalibratedTopic),
      position_out_(node_, dds::kStreamPositionTopic, dds::Durability::kLatched),
      in_(node_, dds::kRawTopic) {
  msg::CalibrationDoc doc;
  doc.rig(dds::rig_name(rig));
  doc.stamp_ns(dds::wall_clock_ns());
  doc.source(cal_path);
  doc.yaml(cal_ ? calibration_yaml(*cal_) : std::string());
  doc_out_.write(doc);
}

void CalibrationService::handle(const msg::UnitFrame& m) {
  try {
    UnitFrame f = dds::accept_frame(m, rig_, gaps_, dds::kRawTopic);
    msg::StreamPosition p;
    p.unit(m.unit());
    p.session(m.session());
    p.seq(m.seq());
    p.stamp_ns(m.stamp_ns());
    position_out_.write(p);
    corrector_.apply(f);
    c_.stream_stamp_ns = std::max(c_.stream_stamp_ns, m.stamp_ns());
    msg::UnitFrame o = dds::calibrated_frame_msg(f, m.session(), m.seq());
    if (out_.write(o))
      ++c_.published;
    else
      ++c_.lost_after["unsent"];
  } catch (const Error& e) {
    c_.refuse("magdot-calibration", e.key(), e.what());
  }
}

void CalibrationService::sync() {
  dds::count_input(c_, in_, gaps_);
}

void CalibrationService::step(std::chrono::milliseconds timeout) {
  if (const auto m = in_.pop(timeout)) handle(*m);
  sync();
  status_.tick(c_);
}

void CalibrationService::stop(std::chrono::milliseconds deadline) {
  // What a stop left in the queue was received, and is dropped.
  c_.dropped_by["at stop"] = in_.detach();
  c_.unacknowledged = static_cast<dds::Count>(out_.close(deadline));
  sync();
  dds::count_latency(c_, in_);
  status_.final(c_);
}

}  // namespace magdot::calibration
