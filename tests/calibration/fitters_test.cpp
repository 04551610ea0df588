// The calibration fitters fed frame by frame, straight from the simulator's
// stream with no file between (as a live calibration service would feed
// them): they find what the fits of the written recordings find, and
// refuse an empty stream by name.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "acquisition/sim/simulator.h"
#include "calibration/bias_fit.h"
#include "calibration/iron_calibration.h"
#include "calibration/thermal_fit.h"
#include "common/error.h"
#include "support/test_support.h"

namespace magdot::calibration {
namespace {

// A simulator's frames handed to a fitter as they are made.
template <typename Fit>
class FitSink : public sim::SimulationSink {
 public:
  explicit FitSink(Fit& fit) : fit_(fit) {}
  void frame(const UnitFrame& f) override { fit_.add(f); }

 private:
  Fit& fit_;
};

// The frames of a recording kept in memory, for a fit that comes later.
class KeepSink : public sim::SimulationSink {
 public:
  void frame(const UnitFrame& f) override { frames.push_back(f); }
  std::vector<UnitFrame> frames;
};

TEST(Fitters, FedTheSimulatorsStreamTheyMatchTheRecordingsFits) {
  const Rig rig = load_rig(test::source_path("config/rigs/elbow.yaml"));
  const sim::Scenario sc = sim::parse_scenario(
      load_yaml_text("seed: 3\nmotions: {elbow: [{hold: {theta_deg: 0, duration_s: 1}}]}\n"
                     "calibration: {thermal_s: 300, thermal_from_C: 20, thermal_to_C: 40, iron_s: 120}\n",
                     "s"),
      "s", rig);
  const std::string dir = test::scratch_dir("fitters_stream");
  sim::simulate_to_directory(rig, sc, dir);
  Calibration from_files;
  fit_thermal(rig, dir + "/thermal.csv", from_files);
  fit_iron(rig, dir + "/iron.csv", from_files);
  fit_bias(rig, dir + "/bias.csv", from_files);

  // The same seed and order (session, bias, thermal, iron): the same
  // recordings, as frames. The bias is fitted last, on the others.
  sim::Simulator stream(rig, sc);
  KeepSink session, bias_frames;
  stream.run_session(session);
  stream.run_bias(bias_frames);
  Calibration live;
  ThermalFit thermal(rig);
  FitSink<ThermalFit> to_thermal(thermal);
  stream.run_thermal(to_thermal);
  thermal.finish(live, "stream");
  IronFit iron(rig, live);
  FitSink<IronFit> to_iron(iron);
  stream.run_iron(to_iron);
  iron.finish(live, "stream");
  BiasFit bias(rig, live);
  for (const auto& f : bias_frames.frames) bias.add(f);
  bias.finish(live, "stream");

  ASSERT_EQ(live.units.size(), rig.units.size());
  double dk = 0, dbias = 0, dhard = 0;
  for (const auto& u : rig.units) {
    const UnitCalibration &a = live.units.at(u.id), &b = from_files.units.at(u.id);
    ASSERT_TRUE(a.k_per_C && a.bias_uT && a.soft_iron);
    for (size_t s = 0; s < u.sensors_mm.size(); ++s) {
      dk = std::max(dk, ((*a.k_per_C)[s] - (*b.k_per_C)[s]).cwiseAbs().maxCoeff());
      dbias = std::max(dbias, ((*a.bias_uT)[s] - (*b.bias_uT)[s]).cwiseAbs().maxCoeff());
      dhard = std::max(dhard, (a.hard_iron_uT[s] - b.hard_iron_uT[s]).cwiseAbs().maxCoeff());
    }
  }
  // The recordings keep the simulator's quantised readings exactly: only
  // the order of summation may differ.
  EXPECT_LT(dk, 1e-9);
  EXPECT_LT(dbias, 1e-6);
  EXPECT_LT(dhard, 1e-6);
  std::printf("stream against files: |dk| %.2g /degC, |d bias| %.2g uT, |d hard iron| %.2g uT\n", dk, dbias, dhard);
}

TEST(Fitters, AnEmptyStreamIsRefusedByName) {
  const Rig rig = load_rig(test::source_path("config/rigs/elbow.yaml"));
  Calibration cal;
  using ::testing::HasSubstr;
  EXPECT_THAT(test::error_of([&] { ThermalFit(rig).finish(cal, "live"); }), HasSubstr("live: no frames"));
  EXPECT_THAT(test::error_of([&] { BiasFit(rig, cal).finish(cal, "live"); }), HasSubstr("live: no frames"));
  EXPECT_THAT(test::error_of([&] { IronFit(rig, cal).finish(cal, "live"); }), HasSubstr("live: no frames"));
}

}  // namespace
}  // namespace magdot::calibration
