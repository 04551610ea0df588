// The fixed-size Levenberg–Marquardt of the per-frame solves against Ceres:
// on the same noisy frames of the elbow rig, warm-started frame after frame,
// both reach the same estimates to 1e-9 (the free joint solve, the
// localisation, and the constrained solve of a hinge or ball joint with its
// own backgrounds or one shared field); the fixed-size problems' gradients
// are their costs' derivatives; and the σ the tracker takes from the solve's
// own information is the bound recomputed at the estimate.
#include "tracking/levenberg_marquardt.h"

#include <gtest/gtest.h>

#include <random>

#include "common/joint_angles.h"
#include "common/physics/multipole_field.h"
#include "common/sensor_model.h"
#include "support/test_support.h"
#include "tracking/constrained_pose_problem.h"
#include "tracking/crlb.h"
#include "tracking/joint_model.h"
#include "tracking/joint_pose_problem.h"
#include "tracking/joint_tracker.h"
#include "tracking/localizer.h"
#include "tracking/magnet_problem.h"

namespace magdot::tracking {
namespace {

struct FramePair {
  std::vector<WeightedReading> proximal, distal;
};

// Both units' readings at `rel` with the SPEC §1 noise (σ of the whole field
// at the sensor, the unit's own magnet included, as calibration records it),
// their own magnet removed, a uniform background left in each; `noise` 0
// for exact readings.
FramePair frame_at(const Rig& rig, const Pose& rel, std::mt19937& rng, double noise, bool background) {
  const SensorModel model;
  std::normal_distribution<double> n01;
  FramePair f;
  for (int k = 0; k < 2; ++k) {
    const Unit& u = rig.units[k];
    const Magnet& partner = rig.units[1 - k].magnet;
    const Eigen::Vector3d g = !background ? Eigen::Vector3d::Zero()
                              : k == 0    ? Eigen::Vector3d(12, -30, 25)
                                          : Eigen::Vector3d(-8, 20, 35);
    for (const auto& s : u.sensors_mm) {
      const Eigen::Vector3d b =
          joint_model_field(partner, partner.octupole_mm2(), k == 0, rel, s, nullptr, nullptr) + g;
      const Eigen::Vector3d total =
          b + physics::MultipoleField::field(u.magnet.position_mm, u.magnet.moment(), s, u.magnet.octupole_mm2());
      const double sigma = model.sigma_uT(total.norm());
      WeightedReading r{s, b + noise * sigma * Eigen::Vector3d(n01(rng), n01(rng), n01(rng)),
                        Eigen::Vector3d::Constant(1.0 / sigma)};
      for (int a = 0; a < 3; ++a)
        if (model.axis_clipped(total, a)) r.inv_sigma[a] = 0.0;  // as calibration marks it
      (k == 0 ? f.proximal : f.distal).push_back(r);
    }
  }
  return f;
}

// The elbow swept through `frames` frames, its hinge about z of S1.
Pose sweep_pose(int i, int frames) {
  return {rot_z(180.0 + 20.0 + 100.0 * i / frames), Eigen::Vector3d(-20, 45, 1)};
}
std::vector<FramePair> sweep(const Rig& rig, int frames, unsigned seed, double noise = 1.0, bool background = true) {
  std::mt19937 rng(seed);
  std::vector<FramePair> out;
  for (int i = 0; i < frames; ++i) out.push_back(frame_at(rig, sweep_pose(i, frames), rng, noise, background));
  return out;
}

LocalizerOptions tight(FrameSolver solver) {
  LocalizerOptions o;
  o.frame_solver = solver;
  o.field = FieldModel::kOctupole;  // the readings' model: exact readings are fitted exactly
  o.localisation_function_tolerance = o.joint_function_tolerance = o.parameter_tolerance = 1e-15;
  o.max_iterations = 100;
  return o;
}

// How far the two solvers' estimates may lie apart: 1e-9 (mm, rad, Am²) on
// exact readings, where the minimum is sharp. With noise, either stops
// where a step's fall of the cost is lost in the rounding of the cost
// itself (about 1e-15 of it); along the weakest direction that leaves
// about 1e-7 mm, a millionth of the estimate's σ.
double agreement(double noise) { return noise == 0 ? 1e-9 : 1e-5; }

TEST(LevenbergMarquardt, TheJointSolveReachesCeresEstimatesFrameAfterFrame) {
  const Rig rig = load_rig(test::source_path("config/rigs/elbow.yaml"));
  for (const double noise : {0.0, 1.0}) {
    JointTracker fixed(rig, rig.joints[0], Method::kJoint, tight(FrameSolver::kFixedSize));
    JointTracker ceres(rig, rig.joints[0], Method::kJoint, tight(FrameSolver::kCeres));
    int compared = 0;
    double worst_rad = 0, worst_mm = 0, worst_sigma = 0, worst_chi2 = 0;
    for (const auto& f : sweep(rig, 40, 7, noise)) {
      const auto a = fixed.update(f.proximal, f.distal);
      const auto b = ceres.update(f.proximal, f.distal);
      ASSERT_TRUE(a && b);
      worst_rad = std::max(worst_rad, deg2rad(rotation_between_deg(a->s2_in_s1.R, b->s2_in_s1.R)));
      worst_mm = std::max(worst_mm, (a->s2_in_s1.t - b->s2_in_s1.t).norm());
      worst_sigma = std::max(worst_sigma, std::abs(a->sigma.sigma_theta_deg / b->sigma.sigma_theta_deg - 1.0));
      worst_chi2 = std::max(worst_chi2, std::abs(a->chi2_per_dof - b->chi2_per_dof));
      ++compared;
    }
    std::printf("noise %g: rotation %.3g rad, translation %.3g mm, sigma %.3g (relative), chi2/dof %.3g apart\n", noise,
                worst_rad, worst_mm, worst_sigma, worst_chi2);
    EXPECT_EQ(compared, 40);
    EXPECT_LT(worst_rad, agreement(noise)) << "noise " << noise;
    EXPECT_LT(worst_mm, agreement(noise)) << "noise " << noise;
    EXPECT_LT(worst_sigma, agreement(noise)) << "noise " << noise;
    EXPECT_LT(worst_chi2, noise == 0 ? 1e-9 : 1e-9 * 100) << "noise " << noise;
  }
}

TEST(LevenbergMarquardt, TheLocalisationReachesCeresEstimatesWithTheMomentFixedOrFree) {
  const Rig rig = load_rig(test::source_path("config/rigs/elbow.yaml"));
  for (const double noise : {0.0, 1.0})
    for (const Moment moment : {Moment::kFixed, Moment::kFree}) {
      const std::string what = std::string(moment == Moment::kFixed ? "fixed" : "free") + " moment, noise " +
                               std::to_string(noise);
      LocalizerOptions of = tight(FrameSolver::kFixedSize), oc = tight(FrameSolver::kCeres);
      of.moment = oc.moment = moment;
      MagnetLocalizer fixed(rig.units[1].magnet, of), ceres(rig.units[1].magnet, oc);
      double worst_mm = 0, worst_dir = 0, worst_moment = 0, worst_truth_mm = 0;
      int i = 0;
      for (const auto& f : sweep(rig, 30, 11, noise)) {
        const Pose truth = sweep_pose(i++, 30);
        const auto a = fixed.solve(f.proximal);
        const auto b = ceres.solve(f.proximal);
        ASSERT_TRUE(a && b);
        EXPECT_EQ(a->global_start, b->global_start) << what;
        worst_mm = std::max(worst_mm, (a->position_mm - b->position_mm).norm());
        worst_dir = std::max(worst_dir, (a->moment_dir - b->moment_dir).norm());
        worst_moment = std::max(worst_moment, std::abs(a->moment_Am2 - b->moment_Am2));
        // (the global start is Ceres' in both)
        if (!a->global_start)
          worst_truth_mm = std::max(worst_truth_mm, (a->position_mm - truth.apply(rig.units[1].magnet.position_mm)).norm());
      }
      std::printf("%s: position %.3g mm, direction %.3g, moment %.3g Am2 apart\n", what.c_str(), worst_mm, worst_dir,
                  worst_moment);
      // Exact readings of a fixed moment: Ceres stops on its sphere at a
      // χ² of about 3e-15, the fixed-size solve goes on to 1e-27 (the
      // truth to 1e-12 mm): the two lie 3e-7 mm apart.
      const double limit = noise == 0 && moment == Moment::kFixed ? 1e-6 : agreement(noise);
      EXPECT_LT(worst_mm, limit) << what;
      EXPECT_LT(worst_dir, limit) << what;
      EXPECT_LT(worst_moment, limit) << what;
      if (noise == 0) {
        EXPECT_LT(worst_truth_mm, 1e-9) << what << ": the fixed-size solve misses the truth";
      }
    }
}

// The kinematics the sweep follows: the elbow's hinge about z of S1
// (sweep_pose: R12 = Rz(a) Rz(180°), t12 fixed), or a ball joint at the same
// centre, whose frames wobble about x as they sweep.
JointKinematics sweep_kinematics(int dof) {
  JointKinematics k;
  k.dof = dof;
  k.axis_s1 = Eigen::Vector3d::UnitZ();
  k.zero_R = rot_z(180.0);
  k.centre_s1_mm = sweep_pose(0, 1).t;
  return k;
}
// Frames under the joint model: each unit's own background, or one field E
// in S1 that unit 2 sees turned (its bias references zero).
std::vector<FramePair> model_sweep(const Rig& rig, int dof, bool shared, double noise, int frames, unsigned seed) {
  std::mt19937 rng(seed);
  const Eigen::Vector3d E(12, -30, 25);
  std::vector<FramePair> out;
  for (int i = 0; i < frames; ++i) {
    Pose rel = sweep_pose(i, frames);
    if (dof == 2) rel.R = rel.R * rot_x(8.0 * std::sin(0.3 * i));
    FramePair f = frame_at(rig, rel, rng, noise, !shared);
    if (shared) {
      for (auto& r : f.proximal) r.b_uT += E;
      for (auto& r : f.distal) r.b_uT += rel.R.transpose() * E;
    }
    out.push_back(f);
  }
  return out;
}

TEST(LevenbergMarquardt, TheConstrainedSolveReachesCeresEstimatesFrameAfterFrame) {
  const Rig rig = load_rig(test::source_path("config/rigs/elbow.yaml"));
  for (const int dof : {1, 2})
    for (const bool shared : {false, true})
      for (const double noise : {0.0, 1.0}) {
        const std::string what = std::string(dof == 1 ? "hinge" : "ball joint") +
                                 (shared ? ", one shared field" : ", own backgrounds") + ", noise " +
                                 std::to_string(noise);
        // The elbow's units, as a ball joint's where the frames wobble.
        Joint joint = rig.joints[0];
        if (dof == 2) {
          joint.dof = 2;
          joint.limb_axis_in_distal = Eigen::Vector3d::UnitY();
        }
        JointTracker fixed(rig, joint, Method::kJoint, tight(FrameSolver::kFixedSize));
        JointTracker ceres(rig, joint, Method::kJoint, tight(FrameSolver::kCeres));
        for (JointTracker* t : {&fixed, &ceres}) {
          t->set_kinematics(sweep_kinematics(dof));
          if (shared) t->set_background_reference(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
        }
        int compared = 0, restarted = 0;
        double worst_rad = 0, worst_mm = 0, worst_sigma = 0, worst_chi2 = 0;
        for (const auto& f : model_sweep(rig, dof, shared, noise, 40, 5)) {
          const auto a = fixed.update(f.proximal, f.distal);
          const auto b = ceres.update(f.proximal, f.distal);
          ASSERT_TRUE(a && b) << what;
          EXPECT_EQ(a->quality, b->quality) << what;
          if (compared > 0) restarted += (a->quality & kQualityRestarted) != 0;  // the first frame starts afresh
          worst_rad = std::max(worst_rad, deg2rad(rotation_between_deg(a->s2_in_s1.R, b->s2_in_s1.R)));
          worst_mm = std::max(worst_mm, (a->s2_in_s1.t - b->s2_in_s1.t).norm());
          worst_sigma = std::max(worst_sigma, std::abs(a->sigma.sigma_theta_deg / b->sigma.sigma_theta_deg - 1.0));
          worst_chi2 = std::max(worst_chi2, std::abs(a->chi2_per_dof - b->chi2_per_dof));
          ++compared;
        }
        std::printf("%s: rotation %.3g rad, translation %.3g mm, sigma %.3g (relative), chi2/dof %.3g apart\n",
                    what.c_str(), worst_rad, worst_mm, worst_sigma, worst_chi2);
        EXPECT_EQ(compared, 40) << what;
        EXPECT_EQ(restarted, 0) << what << ": the track was lost";
        EXPECT_LT(worst_rad, agreement(noise)) << what;
        EXPECT_LT(worst_mm, agreement(noise)) << what;
        EXPECT_LT(worst_sigma, agreement(noise)) << what;
        EXPECT_LT(worst_chi2, noise == 0 ? 1e-9 : 1e-7) << what;
      }
}

// Each parameter's gradient entry against the central difference of the
// problem's cost along it.
template <int N, typename Problem>
double worst_gradient_error(const Problem& problem) {
  Eigen::Matrix<double, N, N> H;
  Eigen::Matrix<double, N, 1> g;
  problem.linearize(H, g);
  double worst = 0;
  for (int i = 0; i < N; ++i) {
    Eigen::Matrix<double, N, 1> d = Eigen::Matrix<double, N, 1>::Zero();
    d[i] = 1e-6;
    const double numeric = (problem.evaluate(d, nullptr, nullptr) - problem.evaluate(-d, nullptr, nullptr)) / 2e-6;
    worst = std::max(worst, std::abs(numeric - g[i]) / std::max(1.0, std::abs(g[i])));
  }
  return worst;
}

TEST(LevenbergMarquardt, TheProblemsGradientsAreTheirCostsDerivatives) {
  const Rig rig = load_rig(test::source_path("config/rigs/elbow.yaml"));
  const FramePair f = sweep(rig, 1, 3)[0];
  const Magnet& m1 = rig.units[0].magnet;
  const Magnet& m2 = rig.units[1].magnet;
  // Away from the minimum, so that the gradient is large.
  const JointPoseProblem joint({&f.proximal, &m2, m2.octupole_mm2()}, {&f.distal, &m1, 0.0},
                               {rot_z(195.0) * rot_x(4.0), Eigen::Vector3d(-17, 41, 3)}, Eigen::Vector3d(5, -20, 30),
                               Eigen::Vector3d(0, 15, 30));
  EXPECT_LT((worst_gradient_error<12>(joint)), 1e-5);
  const Eigen::Vector3d p(-20, 40, 5), u = Eigen::Vector3d(0.3, 0.9, 0.2).normalized(), g(10, -25, 20);
  EXPECT_LT((worst_gradient_error<8>(MagnetProblem<true>(f.proximal, m2.moment_Am2, 0.0, p, u, g))), 1e-5);
  EXPECT_LT((worst_gradient_error<9>(MagnetProblem<false>(f.proximal, 1.0, m2.octupole_mm2(), p, 0.1 * u, g))), 1e-5);
  // The constrained solve's, for a hinge and a ball joint, own backgrounds or
  // one shared field; away from the frame's pose.
  BackgroundModel own, shared;
  shared.shared = true;
  shared.reference_uT = Eigen::Vector3d(1, -2, 3);
  const Eigen::Vector3d f1(5, -20, 30), f2(0, 15, 30);
  const Eigen::Matrix3d R0 = rot_z(195.0) * rot_x(4.0);
  const Eigen::Matrix<double, 1, 1> angle(0.4);
  const Eigen::Vector3d w(0.05, -0.08, 0.1);
  for (const BackgroundModel* bg : {&own, &shared}) {
    const ConstrainedSide p1{&f.proximal, &m2, m2.octupole_mm2(), *bg}, d1{&f.distal, &m1, 0.0, *bg};
    const double hinge = bg->shared ? worst_gradient_error<4>(ConstrainedPoseProblem<1, true>(
                                          p1, d1, sweep_kinematics(1), R0, angle, f1, f2))
                                    : worst_gradient_error<7>(ConstrainedPoseProblem<1, false>(
                                          p1, d1, sweep_kinematics(1), R0, angle, f1, f2));
    const double ball = bg->shared ? worst_gradient_error<6>(ConstrainedPoseProblem<3, true>(
                                         p1, d1, sweep_kinematics(2), R0, w, f1, f2))
                                   : worst_gradient_error<9>(ConstrainedPoseProblem<3, false>(
                                         p1, d1, sweep_kinematics(2), R0, w, f1, f2));
    EXPECT_LT(hinge, 1e-5) << (bg->shared ? "shared" : "own");
    EXPECT_LT(ball, 1e-5) << (bg->shared ? "shared" : "own");
  }
  // A step's linearisation, taken with its cost, is the one at the new state.
  auto same_after_step = [](auto problem, const auto& delta) {
    using P = decltype(problem);
    typename P::Matrix H1, H2;
    typename P::Vector g1, g2;
    problem.evaluate(delta, &H1, &g1);
    problem.step(delta);
    problem.linearize(H2, g2);
    return std::max((H1 - H2).norm() / H2.norm(), (g1 - g2).norm() / g2.norm());
  };
  Eigen::Matrix<double, 8, 1> d8;
  d8 << 0.3, -0.2, 0.5, 0.02, -0.03, 1.0, -2.0, 0.5;
  EXPECT_LT(same_after_step(MagnetProblem<true>(f.proximal, m2.moment_Am2, 0.0, p, u, g), d8), 1e-12);
  JointPoseProblem::Vector d12;
  d12 << 0.01, -0.02, 0.005, 0.4, -0.3, 0.2, 1, 2, 3, -1, -2, -3;
  EXPECT_LT(same_after_step(joint, d12), 1e-12);
  Eigen::Matrix<double, 9, 1> d9;
  d9 << 0.01, -0.02, 0.005, 1, 2, 3, -1, -2, -3;
  EXPECT_LT(same_after_step(ConstrainedPoseProblem<3, false>({&f.proximal, &m2, m2.octupole_mm2(), own},
                                                             {&f.distal, &m1, 0.0, own}, sweep_kinematics(2), R0, w,
                                                             f1, f2),
                            d9),
            1e-12);
  // And the check can fail: a gradient off by 1 % is seen.
  struct Spoiled {
    const JointPoseProblem& p;
    double linearize(JointPoseProblem::Matrix& H, JointPoseProblem::Vector& g) const {
      const double c = p.linearize(H, g);
      g *= 1.01;
      return c;
    }
    double evaluate(const JointPoseProblem::Vector& d, JointPoseProblem::Matrix* H, JointPoseProblem::Vector* g) const {
      return p.evaluate(d, H, g);
    }
  };
  EXPECT_GT((worst_gradient_error<12>(Spoiled{joint})), 1e-3);
}

TEST(LevenbergMarquardt, TheSigmaFromTheSolvesInformationIsTheBoundAtTheEstimate) {
  const Rig rig = load_rig(test::source_path("config/rigs/elbow.yaml"));
  LocalizerOptions o;
  o.field = FieldModel::kOctupole;  // the bound's field model
  JointTracker tracker(rig, rig.joints[0], Method::kJoint, o);
  double worst = 0;
  // No background: the bound weighs each reading by the σ of the magnets'
  // field alone, the tracker by that of all the sensor saw.
  for (const auto& f : sweep(rig, 20, 5, 1.0, false)) {
    const auto e = tracker.update(f.proximal, f.distal);
    ASSERT_TRUE(e);
    const AngleBound b = joint_angle_crlb(rig.units[0], rig.units[1], rig.joints[0], e->s2_in_s1, SensorModel{});
    worst = std::max(worst, std::abs(e->sigma.sigma_theta_deg / b.sigma_theta_deg - 1.0));
  }
  // The readings' σ are the model's at the measured field, the bound's at the
  // estimated one: they differ by the noise alone.
  EXPECT_LT(worst, 0.01);
}

TEST(LevenbergMarquardt, StopsAtTheIterationLimitAndSaysSo) {
  const Rig rig = load_rig(test::source_path("config/rigs/elbow.yaml"));
  const FramePair f = sweep(rig, 1, 3)[0];
  const Magnet& m1 = rig.units[0].magnet;
  const Magnet& m2 = rig.units[1].magnet;
  JointPoseProblem far({&f.proximal, &m2, 0.0}, {&f.distal, &m1, 0.0},
                       {rot_z(212.0), Eigen::Vector3d(-10, 30, 10)}, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  LmOptions one;
  one.max_iterations = 1;
  const LmSummary s = levenberg_marquardt<12>(far, one, nullptr);
  EXPECT_EQ(s.iterations, 1);
  EXPECT_FALSE(s.converged);
  LmOptions enough;
  JointPoseProblem again({&f.proximal, &m2, 0.0}, {&f.distal, &m1, 0.0},
                         {rot_z(212.0), Eigen::Vector3d(-10, 30, 10)}, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const LmSummary t = levenberg_marquardt<12>(again, enough, nullptr);
  EXPECT_TRUE(t.converged);
  EXPECT_LT(t.cost, s.cost);
}

}  // namespace
}  // namespace magdot::tracking
