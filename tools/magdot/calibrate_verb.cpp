// magdot calibrate thermal|bias|show: the calibration file of a rig.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <cstdlib>
#include <functional>
#include <filesystem>

#include "common/calibration_file.h"
#include "calibration/iron_calibration.h"
#include "calibration/bias_fit.h"
#include "calibration/frame_corrector.h"
#include "calibration/thermal_fit.h"
#include "common/error.h"
#include "pipeline/pipeline.h"
#include "verbs.h"

namespace magdot::cli {
namespace {

// "a:b[:c]" → numbers, or Error naming the option.
std::vector<double> parse_numbers(const std::string& text, const std::string& option, size_t count,
                                  size_t most = 0) {
  const std::string form = count == 2 ? "T0:T1" : most > count ? "T2:T3:DEG[:PHI]" : "T2:T3:DEG";
  std::vector<double> v;
  size_t start = 0;
  for (;;) {
    const size_t colon = text.find(':', start);
    const std::string part = text.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
    char* end = nullptr;
    const double x = std::strtod(part.c_str(), &end);
    if (part.empty() || *end != '\0' || !std::isfinite(x))
      fail("", 0, option, "'" + text + "' is not of the form " + form);
    v.push_back(x);
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  if (v.size() < count || v.size() > std::max(count, most))
    fail("", 0, option, "'" + text + "' is not of the form " + form);
  return v;
}

using Fit = std::function<void(const Rig&, const std::string&, calibration::Calibration&)>;
using Report = std::function<void(const calibration::Calibration&, const std::string&)>;

// A step fitted from one recording: it keeps and applies what --cal holds,
// adds its own part, and writes --out.
void add_step(CLI::App* parent, const char* name, const char* help, const char* input_help, Fit fit, Report report) {
  struct Opts {
    std::string rig, input, cal, out;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = parent->add_subcommand(name, help);
  cmd->add_option("--rig", o->rig, "Rig YAML file")->required();
  cmd->add_option("--input", o->input, input_help)->required();
  cmd->add_option("--cal", o->cal, "Existing calibration to keep and apply first");
  cmd->add_option("--out", o->out, "Calibration file to write (may be --cal)")->required();
  cmd->callback([o, fit, report] {
    const Rig rig = load_rig(o->rig);
    calibration::Calibration c;
    if (!o->cal.empty()) {
      c = calibration::load_calibration(o->cal);
      c.check_against(rig);
    }
    fit(rig, o->input, c);
    c.source = o->out;
    calibration::save_calibration(c, o->out);
    report(c, o->out);
  });
}

}  // namespace

void add_calibrate_verb(CLI::App& app) {
  auto* cal = app.add_subcommand(
      "calibrate", "Calibration: thermal (Sec. 3.4), bias (Sec. 3.3.1), iron, joint, skin (Sec. 3.5.2), show");
  cal->require_subcommand(1);
  add_step(cal, "thermal", "Fit the thermal coefficients k from a thermal recording",
           "Thermal recording (stationary units, temperature changing >= 3 °C)",
           [](const Rig& r, const std::string& in, calibration::Calibration& c) { calibration::fit_thermal(r, in, c); },
           [](const calibration::Calibration& c, const std::string& out) {
             std::printf("%s: thermal coefficients of %zu unit(s)\n", out.c_str(), c.units.size());
           });
  add_step(cal, "bias", "Average a bias recording (units still, 1 m from other magnets)", "Bias recording",
           calibration::fit_bias, [](const calibration::Calibration& c, const std::string& out) {
             std::printf("%s: bias of %zu unit(s)\n", out.c_str(), c.units.size());
           });
  add_step(cal, "iron", "Fit hard and soft iron from a recording of each unit turned about",
           "Iron recording (each unit alone, turned through all directions)", calibration::fit_iron,
           [](const calibration::Calibration& c, const std::string& out) {
             for (const auto& [id, u] : c.units)
               if (u.soft_iron)
                 std::printf("%s: iron of %s, fit residual %.3f %% of the radius\n", out.c_str(), id.c_str(),
                             u.iron_fit_rms_pct);
           });

  struct SkinOpts {
    std::string rig, cal, input, joint, zero, landmark, out;
  };
  auto so = std::make_shared<SkinOpts>();
  auto* skin = cal->add_subcommand("skin", "Fit a joint's skin-deformation bias and scale (Sec. 3.5.2) from two holds");
  skin->add_option("--rig", so->rig, "Rig YAML file")->required();
  skin->add_option("--cal", so->cal, "Calibration to extend (thermal, bias, iron already fitted)")->required();
  skin->add_option("--input", so->input, "Recording with the two holds")->required();
  skin->add_option("--joint", so->joint, "Joint id")->required();
  skin->add_option("--zero", so->zero, "T0:T1, seconds of the hold at the zero pose")->required();
  skin->add_option("--landmark", so->landmark,
                   "T2:T3:DEG[:PHI], seconds of the hold at a known angle, and that angle (θ; for a 2-DoF joint "
                   "also its φ, to fit φ's offset)")
      ->required();
  skin->add_option("--out", so->out, "Calibration file to write")->required();
  skin->callback([so] {
    const std::vector<double> z = parse_numbers(so->zero, "--zero", 2);
    const std::vector<double> l = parse_numbers(so->landmark, "--landmark", 3, 4);
    const Rig rig = load_rig(so->rig);
    calibration::Calibration c = calibration::load_calibration(so->cal);
    c.check_against(rig);
    pipeline::SkinHolds holds{z[0], z[1], l[0], l[1], l[2]};
    if (l.size() == 4) holds.landmark_phi_deg = l[3];
    const auto [fit, model] = pipeline::fit_skin(rig, c, so->input, so->joint, holds);
    c.joints[so->joint] = fit;
    if (model) c.joint_models[so->joint] = *model;
    c.source = so->out;
    calibration::save_calibration(c, so->out);
    std::printf("%s: skin of %s: zero at %.3f°, scale %.5f%s", so->out.c_str(), so->joint.c_str(), fit.zero_deg,
                fit.scale, fit.mount_R ? ", the unit's mounting from the zero hold" : "");
    if (fit.landmark_phi_deg) std::printf(", φ %+.3f° off at the landmark", fit.phi_zero_deg);
    if (model) {
      const Eigen::Vector3d v = rig.find_joint(so->joint)->limb_axis();
      std::printf(", the skin turn's limb axis the bone's, %.2f° from the rig's",
                  angle_between_deg(model->limb_axis_s2, v));
    }
    std::printf("\n");
  });

  struct JointOpts {
    std::string rig, cal, input, joint, out;
    double from = 0.0, to = std::numeric_limits<double>::infinity();
    bool fit_magnets = false;
  };
  auto jo = std::make_shared<JointOpts>();
  auto* jc = cal->add_subcommand(
      "joint",
      "Fit a joint's kinematics (a hinge's axis, a point on it and its unit's turn on the skin; a ball joint's centre) "
      "from a free motion");
  jc->add_option("--rig", jo->rig, "Rig YAML file")->required();
  jc->add_option("--cal", jo->cal, "Calibration to extend (thermal and bias already fitted)")->required();
  jc->add_option("--input", jo->input, "Recording of the joint moved freely (10-20 s: a hinge through its range, a "
                                       "ball joint in more than one plane)")->required();
  jc->add_option("--joint", jo->joint, "Joint id")->required();
  jc->add_option("--from", jo->from, "Start of the motion in the recording (s; default its start)");
  jc->add_option("--to", jo->to, "End of the motion in the recording (s; default its end)");
  jc->add_flag("--fit-magnets", jo->fit_magnets,
               "Also fit both units' magnets (moment, direction and centre, within their tolerances) to the "
               "motion: first on its free poses, with each sensor's turn on its board (taken off its iron map), "
               "and a hinge's again together with its kinematics; for real magnets, off the rig's (see "
               "docs/calibration.md)");
  jc->add_option("--out", jo->out, "Calibration file to write")->required();
  jc->callback([jo] {
    const Rig rig = load_rig(jo->rig);
    calibration::Calibration c = calibration::load_calibration(jo->cal);
    c.check_against(rig);
    const auto fit = pipeline::fit_joint(rig, c, jo->input, jo->joint, jo->from, jo->to, jo->fit_magnets);
    const Joint& joint = *rig.find_joint(jo->joint);
    pipeline::apply(joint, fit, c);
    c.source = jo->out;
    calibration::save_calibration(c, jo->out);
    if (fit.magnets) {
      const tracking::MagnetFit& kept = fit.joint_magnets ? *fit.joint_magnets : *fit.magnets;
      for (const Magnet* m : {&kept.proximal, &kept.distal}) {
        const Unit& u = *rig.find_unit(m == &kept.proximal ? joint.proximal : joint.distal);
        std::printf("%s: magnet of %s: %.5f A·m² (%+.2f %% of the rig's), %.2f° off its direction, centre %.3f mm "
                    "from the rig's\n",
                    jo->out.c_str(), u.id.c_str(), m->moment_Am2, 100.0 * (m->moment_Am2 / u.magnet.moment_Am2 - 1.0),
                    angle_between_deg(m->moment_dir, u.magnet.moment_dir),
                    (m->position_mm - u.magnet.position_mm).norm());
      }
      std::printf("%s: magnets fitted to %ld frames: chi2/dof %.3f with the rig's, %.3f with the fitted\n",
                  jo->out.c_str(), fit.magnets->frames, fit.magnets->chi2_per_dof_rig, fit.magnets->chi2_per_dof_fitted);
      for (const auto& [id, turns] : {std::pair{joint.proximal, &fit.magnets->proximal_turns},
                                      std::pair{joint.distal, &fit.magnets->distal_turns}}) {
        if (turns->empty()) {
          std::printf("%s: sensors of %s: their turns are not kept: the unit has no iron calibration (magdot "
                      "calibrate iron)\n",
                      jo->out.c_str(), id.c_str());
          continue;
        }
        double sum = 0.0, largest = 0.0;
        size_t at = 0;
        for (size_t k = 0; k < turns->size(); ++k) {
          const double a = rad2deg((*turns)[k].norm());
          sum += a * a;
          if (a > largest) largest = a, at = k;
        }
        std::printf("%s: sensors of %s turned %.3f° RMS on the board (the most, sensor %zu, %.3f°): fitted with the "
                    "magnets, taken off their iron maps\n",
                    jo->out.c_str(), id.c_str(), std::sqrt(sum / static_cast<double>(turns->size())), at, largest);
      }
      if (fit.joint_magnets)
        std::printf("%s: magnets and kinematics fitted together on the joint's model to %ld frames: chi2/dof %.3f "
                    "before, %.3f after\n",
                    jo->out.c_str(), fit.joint_magnets->frames, fit.joint_magnets->chi2_per_dof_rig,
                    fit.joint_magnets->chi2_per_dof_fitted);
    }
    std::printf("%s: %s\n", jo->out.c_str(), calibration::describe(joint, fit.kinematics).c_str());
    // The skin's zero and scale belong to the angle that measured its holds,
    // and the joint model measures another (docs/calibration.md).
    if (c.joints.count(jo->joint))
      std::fprintf(stderr,
                   "magdot calibrate joint: %s: the skin correction of joint '%s' was fitted before its model; fit "
                   "it again after this (magdot calibrate skin), so that it corrects the joint model's angle\n",
                   jo->cal.c_str(), jo->joint.c_str());
  });

  auto* show = cal->add_subcommand("show", "Print what a calibration file holds");
  auto shown = std::make_shared<std::string>();
  show->add_option("CAL", *shown, "Calibration file")->required();
  show->callback([shown] { std::fputs(calibration::describe(calibration::load_calibration(*shown)).c_str(), stdout); });
}

}  // namespace magdot::cli
