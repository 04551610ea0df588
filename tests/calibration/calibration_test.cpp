#include "calibration/iron_calibration.h"
#include "calibration/bias_fit.h"
#include "calibration/frame_corrector.h"
#include "calibration/thermal_fit.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "acquisition/sim/simulator.h"
#include "common/error.h"
#include "common/joint_angles.h"
#include "support/test_support.h"

namespace magdot::calibration {
namespace {

using ::testing::HasSubstr;

Rig elbow() { return load_rig(test::source_path("config/rigs/elbow.yaml")); }

struct Simulated {
  std::string dir;
  sim::Scenario scenario;
};

// Simulates the elbow rig with the scenario `yaml` into a scratch directory.
Simulated simulate_scenario(const std::string& name, const std::string& yaml) {
  const Rig rig = elbow();
  Simulated s{test::scratch_dir(name), sim::parse_scenario(load_yaml_text(yaml, "s"), "s", rig)};
  sim::simulate_to_directory(rig, s.scenario, s.dir);
  return s;
}

// The same for a short hold with extra scenario keys.
std::string simulate(const std::string& name, const std::string& extra) {
  return simulate_scenario(name, "seed: 5\nmotions: {elbow: [{hold: {theta_deg: 10, duration_s: 3}}]}\n" + extra).dir;
}

TEST(ThermalCalibration, RecoversTheSimulatorsCoefficients) {
  const Rig rig = elbow();
  const auto [dir, sc] = simulate_scenario("thermal_fit", "seed: 9\nmotions: {elbow: [{hold: {theta_deg: 0, duration_s: 1}}]}\n"
                                                          "calibration: {thermal_s: 600, thermal_from_C: 20, thermal_to_C: 40}\n");
  Calibration cal;
  fit_thermal(rig, dir + "/thermal.csv", cal);
  fit_bias(rig, dir + "/bias.csv", cal);
  sim::Simulator truth(rig, sc);  // same seed: the same sensor errors
  // What matters is the field error a wrong k leaves over a 10 °C change:
  // |Δk|·|B|·10 °C, against the sensor noise (~2 µT at these fields).
  double worst_uT = 0;
  for (const auto& u : rig.units)
    for (size_t s = 0; s < u.sensors_mm.size(); ++s) {
      const Eigen::Vector3d dk = (*cal.units.at(u.id).k_per_C)[s] - truth.errors(u.id)[s].k_per_C;
      worst_uT = std::max(worst_uT, (dk.cwiseAbs().cwiseProduct((*cal.units.at(u.id).bias_uT)[s].cwiseAbs()) * 10.0).maxCoeff());
    }
  EXPECT_LT(worst_uT, 0.5);
}

// Magnets within their tolerances can leave a sensor's axis reading near
// zero in the thermal recording (seed 84: one of elbow_d's), which shows
// nothing of that axis's k: alone, its fit ran beyond the ±0.05 /°C that a
// calibration file refuses. The prior of the well-determined axes decides
// it, and every axis comes out near the simulator's k.
TEST(ThermalCalibration, AnAxisThatReadsNearZeroTakesTheOthersPrior) {
  const Rig rig = elbow();
  const auto [dir, sc] = simulate_scenario(
      "thermal_near_zero", "seed: 84\nrate_hz: 16\n"
                           "magnets: {moment_tolerance_pct: 3, direction_tolerance_deg: 2, position_tolerance_mm: 0.3}\n"
                           "motions: {elbow: [{sweep: {from_deg: 0, to_deg: 120, period_s: 10}}]}\n"
                           "temperature: {profile: constant, value_C: 35}\n");
  Calibration cal;
  fit_thermal(rig, dir + "/thermal.csv", cal);
  fit_bias(rig, dir + "/bias.csv", cal);  // the field the units read, still
  sim::Simulator truth(rig, sc);
  double worst = 0, weakest_uT = 1e9;
  for (const auto& u : rig.units)
    for (size_t s = 0; s < u.sensors_mm.size(); ++s) {
      const Eigen::Vector3d dk = (*cal.units.at(u.id).k_per_C)[s] - truth.errors(u.id)[s].k_per_C;
      worst = std::max(worst, dk.cwiseAbs().maxCoeff());
      weakest_uT = std::min(weakest_uT, (*cal.units.at(u.id).bias_uT)[s].cwiseAbs().minCoeff());
    }
  std::printf("worst k error %.2e /°C; the weakest axis reads %.3f µT\n", worst, weakest_uT);
  EXPECT_LT(weakest_uT, 1.0);  // the case this test is about
  // The sensors' k spread by 5e-4 /°C about their mean: the ill-determined
  // axis is off by about that, the others by far less.
  EXPECT_LT(worst, 2e-3);
}

TEST(ThermalCalibration, RefusesASmallSpanNamingTheUnit) {
  const std::string dir = simulate("thermal_span", "calibration: {thermal_s: 30, thermal_from_C: 30, thermal_to_C: 31}\n");
  Calibration cal;
  const std::string msg = test::error_of([&] { fit_thermal(elbow(), dir + "/thermal.csv", cal); });
  EXPECT_THAT(msg, HasSubstr("unit elbow_"));
  EXPECT_THAT(msg, HasSubstr("needs 3"));
}

TEST(BiasCalibration, RefusesARecordingWithMotion) {
  // A session with the elbow sweeping is no bias recording.
  const Rig rig = elbow();
  const std::string dir =
      simulate_scenario("bias_motion", "seed: 5\nmotions: {elbow: [{sweep: {from_deg: 0, to_deg: 90, period_s: 2, cycles: 2}}]}\n").dir;
  Calibration cal;
  EXPECT_THAT(test::error_of([&] { fit_bias(rig, dir + "/session.csv", cal); }), HasSubstr("moved or a magnet was near"));
}

// With the iron calibration's magnet-free reference, a magnet standing near
// during the bias recording is found even though nothing moves.
TEST(BiasCalibration, RefusesAMagnetStandingNearOnceIronIsKnown) {
  const Rig rig = elbow();
  for (const char* gains : {"{}", "{gain_sigma: 0.05, cross_sigma: 0.02}"}) {
    const std::string dir = simulate("bias_near", std::string("sensor_errors: ") + gains +
                                                      "\ncalibration: {bias_s: 2, thermal_s: 60, iron_s: 300}\n");
    Calibration cal;
    fit_iron(rig, dir + "/iron.csv", cal);
    Calibration held = cal;  // the units held still on the joint:
    EXPECT_THAT(test::error_of([&] { fit_bias(rig, dir + "/session.csv", held); }), HasSubstr("a magnet is near"))
        << gains;
    fit_bias(rig, dir + "/bias.csv", cal);  // the proper recording passes
    EXPECT_TRUE(cal.units.at("elbow_p").bias_uT.has_value());
  }
}

TEST(CalibrationFile, RoundTripsAndChecksTheRig) {
  const std::string dir = simulate("cal_file", "calibration: {bias_s: 3, thermal_s: 60}\n");
  const Rig rig = elbow();
  Calibration cal;
  fit_thermal(rig, dir + "/thermal.csv", cal);
  fit_bias(rig, dir + "/bias.csv", cal);
  save_calibration(cal, dir + "/cal.yaml");
  const Calibration back = load_calibration(dir + "/cal.yaml");
  ASSERT_EQ(back.units.size(), 2u);
  EXPECT_NEAR((*back.units.at("elbow_p").bias_uT)[3].x(), (*cal.units.at("elbow_p").bias_uT)[3].x(), 1e-5);
  back.check_against(rig);
  const Rig shoulder = load_rig(test::source_path("config/rigs/shoulder.yaml"));
  EXPECT_THAT(test::error_of([&] { back.check_against(shoulder); }), HasSubstr("units.elbow_d: unit not in the rig"));
  // A unit of the recording that the calibration lacks is refused by name.
  Calibration partial = back;
  partial.units.erase("elbow_d");
  FrameCorrector fc(rig, &partial);
  UnitFrame f;
  f.unit = "elbow_d";
  EXPECT_THROW(fc.apply(f), Error);
}

// A fitted magnet (`calibrate joint --fit-magnets`): its moment and centre
// come back from the file and take the rig's place; one far off the rig's
// is refused, naming the key.
TEST(CalibrationFile, KeepsAFittedMagnetsMomentAndCentre) {
  const Rig rig = elbow();
  Calibration cal;
  const Eigen::Vector3d m(0.004, -0.003, 0.197), c(0.21, -22.15, 13.3);
  cal.units["elbow_d"].magnet_moment_Am2 = m;
  cal.units["elbow_d"].magnet_position_mm = c;
  const std::string path = test::scratch_dir("cal_magnet") + "/cal.yaml";
  save_calibration(cal, path);
  const Calibration back = load_calibration(path);
  back.check_against(rig);
  const Magnet& fitted = back.with_magnets(rig).find_unit("elbow_d")->magnet;
  EXPECT_LT((fitted.moment() - m).norm(), 1e-8);
  EXPECT_LT((fitted.position_mm - c).norm(), 1e-5);
  EXPECT_EQ(back.with_magnets(rig).find_unit("elbow_p")->magnet.position_mm, rig.find_unit("elbow_p")->magnet.position_mm);
  Calibration far = back;
  far.units["elbow_d"].magnet_position_mm = rig.find_unit("elbow_d")->magnet.position_mm + Eigen::Vector3d(0, 0, 4);
  EXPECT_THAT(test::error_of([&] { far.check_against(rig); }), HasSubstr("units.elbow_d.magnet.position_mm"));
}

// A 2-DoF joint's skin correction: the unit's mounting taken off R12 gives
// the bone's angles back, then θ's scale and φ's offset; it comes back from
// the file, and a hinge's is refused, naming the key.
TEST(SkinCorrection, TakesABallJointsMountingOffBeforeItsAngles) {
  const Rig rig = load_rig(test::source_path("config/rigs/shoulder.yaml"));
  const Joint& joint = rig.joints.at(0);
  const JointGeometry g = default_geometry(rig).at(joint.id);
  SkinCorrection c;
  c.mount_R = rot_vec(Eigen::Vector3d(0.04, -0.03, 0.5));
  c.scale = 1.1;
  c.phi_zero_deg = 4.0;
  c.landmark_phi_deg = 0.0;
  for (const Angles bone : {Angles{40.0, 70.0}, Angles{85.0, -150.0}, Angles{12.0, 5.0}}) {
    const Eigen::Matrix3d measured = g.relative_pose(bone).R * *c.mount_R;
    const Angles a = c.correct(joint, measured, joint_angles(joint, measured));
    EXPECT_NEAR(a.theta_deg, 1.1 * bone.theta_deg, 1e-9);
    EXPECT_NEAR(wrap_deg(a.phi_deg - (bone.phi_deg - 4.0)), 0.0, 1e-9);
    // A shift of θ cannot undo the tilt.
    EXPECT_GT(std::abs(joint_angles(joint, measured).theta_deg - bone.theta_deg), 0.5);
  }
  Calibration cal;
  cal.joints[joint.id] = c;
  const std::string path = test::scratch_dir("cal_ball_skin") + "/cal.yaml";
  save_calibration(cal, path);
  const Calibration back = load_calibration(path);
  back.check_against(rig);
  const SkinCorrection& b = back.joints.at(joint.id);
  ASSERT_TRUE(b.mount_R && b.landmark_phi_deg);
  EXPECT_LT((*b.mount_R - *c.mount_R).norm(), 1e-9);
  EXPECT_NEAR(b.phi_zero_deg, 4.0, 1e-6);
  Calibration hinge;
  hinge.joints["elbow"] = c;
  EXPECT_THAT(test::error_of([&] { hinge.check_against(elbow()); }), HasSubstr("joints.elbow.skin.mount_R"));
}

// A hinge's model with its skin turn comes back from the file; a file from
// before the skin turn (no key) loads with none; a turn beyond kMaxSkinTurn
// is refused, naming the key.
TEST(CalibrationFile, KeepsAHingesSkinTurn) {
  Calibration cal;
  JointKinematics& k = cal.joint_models["elbow"];
  k.centre_s1_mm = Eigen::Vector3d(-25.1, 18.2, 0.1);
  k.centre_s2_mm = Eigen::Vector3d(24.9, 17.7, -0.2);
  k.zero_R = rot_z(180.0);
  k.skin_turn = 0.1037;
  k.sigma_skin_turn = 0.01;
  const std::string path = test::scratch_dir("cal_skin_turn") + "/cal.yaml";
  save_calibration(cal, path);
  const Calibration back = load_calibration(path);
  EXPECT_NEAR(back.joint_models.at("elbow").skin_turn, 0.1037, 1e-8);
  EXPECT_NEAR(back.joint_models.at("elbow").sigma_skin_turn, 0.01, 1e-8);
  EXPECT_LT((back.joint_models.at("elbow").hinge_pose(1.2).t - k.hinge_pose(1.2).t).norm(), 1e-5);
  std::string text = test::read_file(path);
  const size_t at = text.find("      skin_turn:");
  ASSERT_NE(at, std::string::npos) << text;
  const std::string without = text.substr(0, at) + text.substr(text.find('\n', at) + 1);
  EXPECT_EQ(parse_calibration(without, "old.yaml").joint_models.at("elbow").skin_turn, 0.0);
  std::string beyond = text;
  beyond.replace(at, text.find('\n', at) - at, "      skin_turn: 0.45");
  EXPECT_THAT(test::error_of([&] { parse_calibration(beyond, "far.yaml"); }),
              HasSubstr("joints.elbow.model.skin_turn"));
}

// A ball joint's skin turn comes back with its axis and the limb axis its
// θ is taken from; a limb axis not the rig's is refused, naming the key, as
// is a turn without its axis.
TEST(CalibrationFile, KeepsABallJointsSkinTurn) {
  const Rig shoulder = load_rig(test::source_path("config/rigs/shoulder.yaml"));
  Calibration cal;
  JointKinematics& k = cal.joint_models["shoulder"];
  k.dof = 2;
  k.centre_s1_mm = Eigen::Vector3d(0.1, 18.2, -25.0);
  k.centre_s2_mm = Eigen::Vector3d(-0.2, 17.7, -24.8);
  k.skin_turn = 0.0931;
  k.sigma_skin_turn = 0.006;
  k.skin_axis_s2 = Eigen::Vector3d(0.99, -0.1, 0.0).normalized();
  const std::string path = test::scratch_dir("cal_ball_skin_turn") + "/cal.yaml";
  save_calibration(cal, path);
  const Calibration back = load_calibration(path);
  back.check_against(shoulder);
  const JointKinematics& b = back.joint_models.at("shoulder");
  EXPECT_NEAR(b.skin_turn, 0.0931, 1e-8);
  EXPECT_LT((b.skin_axis_s2 - k.skin_axis_s2).norm(), 1e-9);
  const Eigen::Matrix3d B = rot_z(40.0) * rot_y(50.0) * rot_z(180.0);
  EXPECT_LT(rot_log(b.ball_pose(B).R.transpose() * k.ball_pose(B).R).norm(), 1e-9);
  std::string text = test::read_file(path);
  const size_t at = text.find("      limb_axis_s2:");
  ASSERT_NE(at, std::string::npos) << text;
  std::string turned = text;
  turned.replace(at, text.find('\n', at) - at, "      limb_axis_s2: [1, 0, 0]");
  EXPECT_THAT(test::error_of([&] { parse_calibration(turned, "turned.yaml").check_against(shoulder); }),
              HasSubstr("joints.shoulder.model.limb_axis_s2"));
  const size_t axis = text.find("      skin_axis_s2:");
  const std::string no_axis = text.substr(0, axis) + text.substr(text.find('\n', axis) + 1);
  EXPECT_THAT(test::error_of([&] { parse_calibration(no_axis, "no_axis.yaml"); }),
              HasSubstr("joints.shoulder.model.skin_axis_s2"));
}

}  // namespace
}  // namespace magdot::calibration

namespace magdot::calibration {
namespace {

// Gains and cross-axis terms of several percent (the gain G of each sensor).
// Calibrated, S·G is a turn for every sensor, where G alone is far from one,
// and a turn of one size for all of a unit's sensors: each sphere map alone
// leaves its sensor's own scale, which only the array's common field shows.
TEST(IronCalibration, MapsEverySensorOntoTheArraysSphere) {
  const Rig rig = elbow();
  const auto [dir, sc] = simulate_scenario("iron_fit", "seed: 12\nmotions: {elbow: [{hold: {theta_deg: 0, duration_s: 1}}]}\n"
                                                       "sensor_errors: {gain_sigma: 0.05, cross_sigma: 0.02}\n"
                                                       "calibration: {bias_s: 2, thermal_s: 60, iron_s: 600}\n");
  Calibration cal;
  fit_iron(rig, dir + "/iron.csv", cal);
  sim::Simulator truth(rig, sc);
  double worst_before = 0, worst_after = 0, raw_scales = 0, scales = 0;
  for (const auto& u : rig.units) {
    // The radial residual is the noise: σ ≈ 2 µT on a 50 µT sphere.
    EXPECT_LT(cal.units.at(u.id).iron_fit_rms_pct, 6.0);
    double raw_lo = 1e9, raw_hi = 0, lo = 1e9, hi = 0;
    for (size_t s = 0; s < u.sensors_mm.size(); ++s) {
      const Eigen::Matrix3d& G = truth.errors(u.id)[s].gain;
      const Eigen::Matrix3d SG = (*cal.units.at(u.id).soft_iron)[s] * G;
      const double raw = std::cbrt(G.determinant()), size = std::cbrt(SG.determinant());
      const Eigen::Matrix3d Gn = G / raw, turn = SG / size;
      worst_before = std::max(worst_before, (Gn.transpose() * Gn - Eigen::Matrix3d::Identity()).norm());
      worst_after = std::max(worst_after, (turn.transpose() * turn - Eigen::Matrix3d::Identity()).norm());
      raw_lo = std::min(raw_lo, raw), raw_hi = std::max(raw_hi, raw), lo = std::min(lo, size), hi = std::max(hi, size);
    }
    raw_scales = std::max(raw_scales, raw_hi / raw_lo - 1.0);
    scales = std::max(scales, hi / lo - 1.0);
  }
  std::printf("max |GᵀG − I| %.4f, after the iron map %.4f; the sensors' scales %.2f %% apart, after it %.3f %%\n",
              worst_before, worst_after, 100.0 * raw_scales, 100.0 * scales);
  EXPECT_GT(worst_before, 0.05);
  EXPECT_LT(worst_after, 0.02);
  EXPECT_GT(raw_scales, 0.03);
  EXPECT_LT(scales, 0.005);
}

TEST(IronCalibration, RefusesAUnitThatWasNotTurned) {
  const std::string dir = simulate("iron_still", "calibration: {bias_s: 5, thermal_s: 10}\n");
  Calibration cal;
  EXPECT_THAT(test::error_of([&] { fit_iron(elbow(), dir + "/bias.csv", cal); }), HasSubstr("unit elbow_"));
}

// The shoulder's sensors held still read noise about their mean, which a
// sphere fits as well as any turn; only the array shows that its sensors did
// not read one field.
TEST(IronCalibration, RefusesAStillUnitWhoseNoiseLooksLikeASphere) {
  const Rig rig = load_rig(test::source_path("config/rigs/shoulder.yaml"));
  const std::string dir = test::scratch_dir("iron_still_shoulder");
  sim::simulate_to_directory(
      rig,
      sim::parse_scenario(load_yaml_text("seed: 1\nmotions: {shoulder: [{hold: {theta_deg: 30, duration_s: 1}}]}\n", "s"),
                          "s", rig),
      dir);
  Calibration cal;
  const std::string e = test::error_of([&] { fit_iron(rig, dir + "/bias.csv", cal); });
  EXPECT_THAT(e, HasSubstr("bias.csv: unit shoulder_"));
  EXPECT_THAT(e, HasSubstr("did not read one turning field"));
}

}  // namespace
}  // namespace magdot::calibration
