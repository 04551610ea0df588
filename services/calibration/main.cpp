// magdot-calibration: takes raw unit frames from magdot/raw, applies the
// calibration file's thermal, bias and iron corrections (the same
// FrameCorrector as `magdot replay`), publishes them on magdot/calibrated,
// and the calibration in force on magdot/calibration (transient-local).
#include <chrono>
#include <cstdio>

#include "calibration/calibration_file.h"
#include "calibration/thermal_calibration.h"
#include "common/error.h"
#include "common/rig.h"
#include "dds/convert.h"
#include "dds/node.h"
#include "dds/service.h"
#include "dds/status.h"

namespace magdot {

int service_main(int argc, char** argv) {
  CLI::App app{"MagDot calibration service: magdot/raw -> magdot/calibrated", "magdot-calibration"};
  dds::ServiceOptions so;
  std::string rig_path, cal_path;
  app.add_option("--rig", rig_path, "Rig YAML file")->required()->check(CLI::ExistingFile);
  app.add_option("--cal", cal_path,
                 "Calibration file (magdot calibrate); without one the frames pass uncorrected, with their noise "
                 "sigma and clipped axes")
      ->check(CLI::ExistingFile);
  dds::add_service_options(app, so);
  return dds::run_service(app, argc, argv, [&] {
    const Rig rig = load_rig(rig_path);
    dds::check_rig_fits(rig);
    std::optional<calibration::Calibration> cal;
    if (!cal_path.empty()) {
      cal = calibration::load_calibration(cal_path);
      cal->check_against(rig);
    }
    const calibration::FrameCorrector corrector(rig, cal ? &*cal : nullptr);

    dds::Node node("magdot-calibration", dds::domain_from_env(so.domain));
    dds::StatusReporter status(node, "calibration");
    dds::Writer<msg::CalibrationDocPubSubType> doc_writer(node, dds::kCalibrationTopic, dds::Durability::kLatched);
    msg::CalibrationDoc doc;
    doc.rig(dds::rig_name(rig));
    doc.stamp_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(
                     std::chrono::system_clock::now().time_since_epoch()).count());
    doc.source(cal_path);
    doc.yaml(cal ? calibration::calibration_yaml(*cal) : std::string());
    doc_writer.write(doc);

    dds::Writer<msg::UnitFramePubSubType> out(node, dds::kCalibratedTopic);
    dds::wait_for_subscribers(out, so, dds::kCalibratedTopic);
    dds::Reader<msg::UnitFramePubSubType> in(node, dds::kRawTopic);
    dds::Counters c;
    dds::SequenceGaps gaps;
    while (!dds::stop_requested()) {
      const auto m = in.pop(std::chrono::milliseconds(100));
      c.dropped = gaps.missing();
      status.tick(c);
      if (!m) continue;
      ++c.received;
      gaps.feed(m->unit().to_string(), m->seq());
      try {
        UnitFrame f = dds::from_msg(*m, rig, dds::kRawTopic);
        corrector.apply(f);
        msg::UnitFrame o = dds::calibrated_frame_msg(f, m->seq());
        if (out.write(o)) ++c.published;
      } catch (const Error& e) {
        c.refuse("magdot-calibration", e.what());
      }
    }
    if (in.lost() > 0) std::fprintf(stderr, "magdot-calibration: the middleware reported %ld samples lost\n", in.lost());
    out.flush(std::chrono::seconds(5));
    c.dropped = gaps.missing() + in.pending();  // what a stop left in the queue
    if (gaps.reordered() > 0)
      std::fprintf(stderr, "magdot-calibration: %llu frames came after a later frame of their unit\n", gaps.reordered());
    status.final(c);
  });
}

}  // namespace magdot

int main(int argc, char** argv) { return magdot::service_main(argc, argv); }
