#include "common/calibration_file.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <cstdio>
#include <fstream>

#include <Eigen/LU>

#include "common/atomic_file.h"
#include "common/csv.h"
#include "common/error.h"
#include "common/joint_angles.h"

namespace magdot::calibration {
namespace {

// No magnet of a unit is this strong (A·m²).
constexpr double kMaxMoment_Am2 = 100.0;
// A fitted magnet ten times its tolerances off the rig's is not the rig's magnet.
constexpr double kMaxMagnetMomentOff = 10 * kMagnetMomentSigma;  // relative
constexpr double kMaxMagnetTilt_deg = 10 * kMagnetTiltSigma_deg;
constexpr double kMaxMagnetShift_mm = 10 * kMagnetPlacementSigma_mm;

// Physical ranges of what a calibration holds: a field within the
// MLX90393's ±50 mT, a thermal coefficient within ±5 %/°C (the sensor's is
// about 0.1 %/°C), temperatures within its -40..125 °C.
constexpr double kMaxField_uT = 50000.0;
constexpr double kMaxK_per_C = 0.05;
constexpr double kMinTemp_C = -40.0, kMaxTemp_C = 125.0;
// A soft-iron matrix maps the field back to the sensor's: one that (nearly)
// collapses a direction cannot be a correction.
constexpr double kMinSoftIronDet = 1e-3;

std::vector<Eigen::Vector3d> read_vectors(const YamlContext& y, const YAML::Node& n, const std::string& key,
                                          double max_abs) {
  if (!n.IsSequence() || n.size() == 0) y.fail(n, key, "expected a list of [x, y, z]");
  std::vector<Eigen::Vector3d> v;
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string k = key + "[" + std::to_string(i) + "]";
    v.push_back(y.vec3(n[i], k));
    if (v.back().cwiseAbs().maxCoeff() > max_abs) y.fail(n[i], k, "outside ±" + format_double(max_abs));
  }
  return v;
}

double temperature(const YamlContext& y, const YAML::Node& n, const std::string& key) {
  const double t = y.number(n, key);
  if (t < kMinTemp_C || t > kMaxTemp_C) y.fail(n, key, "outside the MLX90393's -40..125 °C");
  return t;
}

// printf into a string.
template <typename... A>
void put(std::string& out, const char* format, A... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, args...);
  out += buf;
}

// A rotation as 9 numbers, row major, in brackets.
void put_rotation(std::string& out, const Eigen::Matrix3d& M) {
  out += "[";
  for (int j = 0; j < 9; ++j) put(out, "%s%.12f", j ? ", " : "", M(j / 3, j % 3));
  out += "]";
}

// Writes `name:` and its vectors at the indentation of a unit's sub-keys.
void write_vectors(std::string& out, const char* name, const std::vector<Eigen::Vector3d>& v) {
  put(out, "      %s:\n", name);
  for (const auto& x : v) put(out, "        - [%.9g, %.9g, %.9g]\n", x.x(), x.y(), x.z());
}

}  // namespace

std::vector<size_t> UnitCalibration::sensor_counts() const {
  std::vector<size_t> n;
  if (k_per_C) n.push_back(k_per_C->size());
  if (bias_uT) n.push_back(bias_uT->size());
  if (soft_iron) n.push_back(soft_iron->size());
  return n;
}

void Calibration::check_against(const Rig& rig) const {
  for (const auto& [id, u] : units) {
    const Unit* ru = rig.find_unit(id);
    if (!ru) fail(source, 0, "units." + id, "unit not in the rig " + rig.source);
    for (size_t n : u.sensor_counts())
      if (n != ru->sensors_mm.size())
        fail(source, 0, "units." + id,
             std::to_string(n) + " sensors calibrated, the rig has " + std::to_string(ru->sensors_mm.size()));
  }
  for (const auto& [id, j] : joints)
    if (!rig.find_joint(id)) fail(source, 0, "joints." + id, "joint not in the rig " + rig.source);
  for (const auto& [id, u] : units) {
    if (!u.magnet_moment_Am2) continue;
    const Magnet& nominal = rig.find_unit(id)->magnet;
    const double ratio = u.magnet_moment_Am2->norm() / nominal.moment_Am2;
    const double off_deg = angle_between_deg(*u.magnet_moment_Am2, nominal.moment_dir);
    if (!(ratio > 1.0 - kMaxMagnetMomentOff && ratio < 1.0 + kMaxMagnetMomentOff) || !(off_deg < kMaxMagnetTilt_deg))
      fail(source, 0, "units." + id + ".magnet",
           "the fitted magnet is " + format_double(100 * (ratio - 1)) + " % and " + format_double(off_deg) +
               "° off the rig's: not the rig's magnet");
    const double shift_mm = u.magnet_position_mm ? (*u.magnet_position_mm - nominal.position_mm).norm() : 0.0;
    if (!(shift_mm < kMaxMagnetShift_mm))
      fail(source, 0, "units." + id + ".magnet.position_mm",
           "the fitted magnet is " + format_double(shift_mm) + " mm from the rig's: not the rig's magnet");
  }
  for (const auto& [id, c] : joints) {
    const Joint* j = rig.find_joint(id);
    if (j && j->dof == 1 && (c.mount_R || c.landmark_phi_deg))
      fail(source, 0, "joints." + id + ".skin." + (c.mount_R ? "mount_R" : "landmark_phi_deg"),
           "a hinge's skin correction has none (2-DoF joints only)");
  }
  for (const auto& [id, m] : joint_models) {
    const Joint* j = rig.find_joint(id);
    if (!j) fail(source, 0, "joints." + id, "joint not in the rig " + rig.source);
    if (j->dof != m.dof)
      fail(source, 0, "joints." + id + ".model.dof",
           std::to_string(m.dof) + " degree(s) of freedom, the rig's joint has " + std::to_string(j->dof));
    // A ball joint's skin turn goes with its limb's elevation, about the
    // rig's limb axis as the unit's mounting turns it in S2.
    if (m.dof == 2 && m.skin_turn != 0.0 &&
        !(m.limb_axis_s2.dot(j->limb_axis()) > std::cos(deg2rad(kMaxLimbAxisOff_deg))))
      fail(source, 0, "joints." + id + ".model.limb_axis_s2",
           "more than " + format_double(kMaxLimbAxisOff_deg) + "° from the rig's limb axis for joint '" + id + "'");
  }
}

std::optional<Eigen::Vector3d> Calibration::background_reference(const std::string& unit) const {
  const auto it = units.find(unit);
  if (it == units.end() || !it->second.bias_uT || !it->second.soft_iron) return std::nullopt;
  // The bias is own field + background, the hard-iron centre own field alone:
  // mapped like every reading, their difference is the background at bias time.
  const auto& u = it->second;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (size_t s = 0; s < u.bias_uT->size(); ++s) sum += (*u.soft_iron)[s] * ((*u.bias_uT)[s] - u.hard_iron_uT[s]);
  return sum / static_cast<double>(u.bias_uT->size());
}

Rig Calibration::with_magnets(const Rig& rig) const {
  Rig out = rig;
  for (auto& u : out.units) {
    const auto it = units.find(u.id);
    if (it == units.end() || !it->second.magnet_moment_Am2) continue;
    u.magnet.moment_Am2 = it->second.magnet_moment_Am2->norm();
    u.magnet.moment_dir = it->second.magnet_moment_Am2->normalized();
    if (it->second.magnet_position_mm) u.magnet.position_mm = *it->second.magnet_position_mm;
  }
  return out;
}

Calibration load_calibration(const std::string& path) {
  return parse_calibration(load_yaml_file(path), path);
}

namespace {
Calibration parse_calibration_document(const YAML::Node& root, const std::string& path);
}

Angles SkinCorrection::correct(const Joint& joint, const Eigen::Matrix3d& R12, const Angles& measured) const {
  if (joint.dof != 2 || !mount_R) return {theta_deg(measured.theta_deg), measured.phi_deg};
  const Angles a = joint_angles(joint, R12 * mount_R->transpose());
  return {(a.theta_deg - zero_deg) * scale, wrap_deg(a.phi_deg - phi_zero_deg)};
}

Calibration parse_calibration(const YAML::Node& root, const std::string& path) {
  return named_yaml_errors(path, [&] { return parse_calibration_document(root, path); });
}

Calibration parse_calibration(const std::string& text, const std::string& name) {
  return parse_calibration(load_yaml_text(text, name), name);
}

namespace {

// Centres farther than this from a unit's origin are no joint of a body (mm).
constexpr double kMaxCentre_mm = 500.0;

// A rotation written as 9 numbers, row major; refused, naming `key`, when it
// is not one.
Eigen::Matrix3d read_rotation(const YamlContext& y, const YAML::Node& r, const std::string& key) {
  if (!r.IsSequence() || r.size() != 9) y.fail(r, key, "expected 9 numbers (row major)");
  Eigen::Matrix3d M;
  for (int j = 0; j < 9; ++j) M(j / 3, j % 3) = y.number(r[j], key);
  if (!((M.transpose() * M - Eigen::Matrix3d::Identity()).norm() < 1e-6) || !(M.determinant() > 0))
    y.fail(r, key, "not a rotation");
  return M;
}

JointKinematics read_joint_model(const YamlContext& y, const YAML::Node& m, const std::string& k) {
  JointKinematics jk;
  const long dof = y.integer(y.child(m, "dof", k + ".dof"), k + ".dof");
  if (dof != 1 && dof != 2) y.fail(m["dof"], k + ".dof", "must be 1 (hinge) or 2 (ball joint)");
  jk.dof = static_cast<int>(dof);
  for (auto [name, v] : {std::pair{"centre_s1_mm", &jk.centre_s1_mm}, std::pair{"centre_s2_mm", &jk.centre_s2_mm}}) {
    *v = y.vec3(y.child(m, name, k + "." + name), k + "." + name);
    if (!(v->norm() <= kMaxCentre_mm))
      y.fail(m[name], k + "." + name, "farther than " + format_double(kMaxCentre_mm) + " mm from the unit");
  }
  if (jk.dof == 1) {
    jk.axis_s1 = y.vec3(y.child(m, "axis_s1", k + ".axis_s1"), k + ".axis_s1");
    if (std::abs(jk.axis_s1.norm() - 1.0) > 1e-3) y.fail(m["axis_s1"], k + ".axis_s1", "not a unit vector");
    jk.axis_s1.normalize();
    jk.zero_R = read_rotation(y, y.child(m, "zero_R", k + ".zero_R"), k + ".zero_R");
    jk.skin_turn = y.number_or(m, "skin_turn", k + ".skin_turn", 0.0);
    if (!(std::abs(jk.skin_turn) <= kMaxSkinTurn))
      y.fail(m["skin_turn"], k + ".skin_turn", "beyond ±" + format_double(kMaxSkinTurn) + " (turns per turn)");
    jk.sigma_skin_turn = y.number_or(m, "sigma_skin_turn", k + ".sigma_skin_turn", 0.0);
  } else if (m["skin_turn"]) {
    jk.skin_turn = y.number(m["skin_turn"], k + ".skin_turn");
    if (!(jk.skin_turn >= 0.0 && jk.skin_turn <= kMaxSkinTurn))
      y.fail(m["skin_turn"], k + ".skin_turn", "outside 0 to " + format_double(kMaxSkinTurn) + " (turns per turn)");
    jk.sigma_skin_turn = y.number_or(m, "sigma_skin_turn", k + ".sigma_skin_turn", 0.0);
    for (auto [name, v] : {std::pair{"skin_axis_s2", &jk.skin_axis_s2}, std::pair{"limb_axis_s2", &jk.limb_axis_s2}}) {
      *v = y.vec3(y.child(m, name, k + "." + name), k + "." + name);
      if (std::abs(v->norm() - 1.0) > 1e-3) y.fail(m[name], k + "." + name, "not a unit vector");
      v->normalize();
    }
  }
  jk.sigma_centre_mm = y.number_or(m, "sigma_centre_mm", k + ".sigma_centre_mm", 0.0);
  jk.sigma_axis_deg = y.number_or(m, "sigma_axis_deg", k + ".sigma_axis_deg", 0.0);
  jk.rms_mm = y.number_or(m, "rms_mm", k + ".rms_mm", 0.0);
  jk.frames = static_cast<long>(y.number_or(m, "frames", k + ".frames", 0.0));
  return jk;
}

Calibration parse_calibration_document(const YAML::Node& root, const std::string& path) {
  YamlContext y(path);
  Calibration cal;
  cal.source = path;
  if (!root.IsMap()) fail(path, 0, "", "expected a MagDot calibration mapping");
  const long version = y.integer(y.child(root, "magdot_calibration", "magdot_calibration"), "magdot_calibration");
  if (version != kCalibrationVersion)
    y.fail(root["magdot_calibration"], "magdot_calibration", "unsupported version " + std::to_string(version));
  if (const YAML::Node joints = root["joints"]) {
    if (!joints.IsMap()) y.fail(joints, "joints", "expected a mapping of joint ids");
    for (const auto& kv : joints) {
      const std::string id = y.id(kv.first, "joints");
      if (!kv.second.IsMap() || (!kv.second["skin"] && !kv.second["model"]))
        y.fail(kv.second, "joints." + id, "expected a skin correction, a model or both");
      if (const YAML::Node sk = kv.second["skin"]) {
        const std::string k = "joints." + id + ".skin";
        SkinCorrection c;
        c.zero_deg = y.number(y.child(sk, "zero_deg", k + ".zero_deg"), k + ".zero_deg");
        c.scale = y.number(y.child(sk, "scale", k + ".scale"), k + ".scale");
        c.landmark_deg = y.number_or(sk, "landmark_deg", k + ".landmark_deg", 0.0);
        if (const YAML::Node r = sk["mount_R"]) c.mount_R = read_rotation(y, r, k + ".mount_R");
        c.phi_zero_deg = y.number_or(sk, "phi_zero_deg", k + ".phi_zero_deg", 0.0);
        if (!(std::abs(c.phi_zero_deg) <= 180.0)) y.fail(sk["phi_zero_deg"], k + ".phi_zero_deg", "beyond ±180°");
        if (sk["landmark_phi_deg"])
          c.landmark_phi_deg = y.number(sk["landmark_phi_deg"], k + ".landmark_phi_deg");
        if (!(c.scale > 0.5 && c.scale < 2.0)) y.fail(sk["scale"], k + ".scale", "implausible (outside 0.5..2)");
        cal.joints[id] = c;
      }
      if (const YAML::Node m = kv.second["model"]) cal.joint_models[id] = read_joint_model(y, m, "joints." + id + ".model");
    }
  }
  const YAML::Node units = y.child(root, "units", "units");
  if (!units.IsMap() && !units.IsNull()) y.fail(units, "units", "expected a mapping of unit ids");
  for (const auto& kv : units) {
    const std::string id = y.id(kv.first, "units"), k = "units." + id;
    if (!kv.second.IsMap()) y.fail(kv.second, k, "expected a mapping of calibration steps");
    UnitCalibration u;
    if (const YAML::Node t = kv.second["thermal"]) {
      u.t_ref_C = temperature(y, y.child(t, "t_ref_C", k + ".thermal.t_ref_C"), k + ".thermal.t_ref_C");
      u.k_per_C = read_vectors(y, y.child(t, "k_per_C", k + ".thermal.k_per_C"), k + ".thermal.k_per_C", kMaxK_per_C);
    }
    if (const YAML::Node b = kv.second["bias"]) {
      u.bias_temp_C = temperature(y, y.child(b, "temp_C", k + ".bias.temp_C"), k + ".bias.temp_C");
      u.bias_uT = read_vectors(y, y.child(b, "field_uT", k + ".bias.field_uT"), k + ".bias.field_uT", kMaxField_uT);
    }
    if (const YAML::Node ir = kv.second["iron"]) {
      const std::string ik = k + ".iron";
      u.iron_fit_rms_pct = y.number(y.child(ir, "fit_rms_pct", ik + ".fit_rms_pct"), ik + ".fit_rms_pct");
      u.hard_iron_uT =
          read_vectors(y, y.child(ir, "hard_iron_uT", ik + ".hard_iron_uT"), ik + ".hard_iron_uT", kMaxField_uT);
      const YAML::Node m = y.child(ir, "soft_iron", ik + ".soft_iron");
      if (!m.IsSequence() || m.size() != u.hard_iron_uT.size())
        y.fail(m, ik + ".soft_iron", "expected one 3x3 matrix (9 numbers) per sensor");
      std::vector<Eigen::Matrix3d> mats;
      for (size_t i = 0; i < m.size(); ++i) {
        const std::string mk = ik + ".soft_iron[" + std::to_string(i) + "]";
        if (!m[i].IsSequence() || m[i].size() != 9) y.fail(m[i], mk, "expected 9 numbers (row major)");
        Eigen::Matrix3d M;
        for (int j = 0; j < 9; ++j) M(j / 3, j % 3) = y.number(m[i][j], mk);
        if (!(std::abs(M.determinant()) >= kMinSoftIronDet))
          y.fail(m[i], mk, "singular (|det| below " + format_double(kMinSoftIronDet) + ")");
        mats.push_back(M);
      }
      u.soft_iron = mats;
    }
    if (const YAML::Node mg = kv.second["magnet"]) {
      const std::string mk = k + ".magnet.moment_Am2";
      const Eigen::Vector3d m = y.vec3(y.child(mg, "moment_Am2", mk), mk);
      if (!(m.norm() > 0 && m.norm() < kMaxMoment_Am2)) y.fail(mg["moment_Am2"], mk, "not a magnet's moment");
      u.magnet_moment_Am2 = m;
      if (const YAML::Node p = mg["position_mm"]) {
        const std::string pk = k + ".magnet.position_mm";
        u.magnet_position_mm = y.vec3(p, pk);
      }
    }
    const auto sizes = u.sensor_counts();
    for (size_t n : sizes)
      if (n != sizes.front()) y.fail(kv.second, k, "calibration steps cover different sensor counts");
    cal.units[id] = u;
  }
  return cal;
}

}  // namespace

std::string calibration_yaml(const Calibration& cal) {
  std::string out;
  put(out, "# MagDot calibration (see docs/calibration.md)\nmagdot_calibration: %d\nunits:\n", kCalibrationVersion);
  for (const auto& [id, u] : cal.units) {
    out += "  " + id + ":\n";
    if (u.k_per_C) {
      put(out, "    thermal:\n      t_ref_C: %.3f\n", u.t_ref_C);
      write_vectors(out, "k_per_C", *u.k_per_C);
    }
    if (u.bias_uT) {
      put(out, "    bias:\n      temp_C: %.3f\n", u.bias_temp_C);
      write_vectors(out, "field_uT", *u.bias_uT);
    }
    if (u.magnet_moment_Am2) {
      put(out, "    magnet: {moment_Am2: [%.9g, %.9g, %.9g]", u.magnet_moment_Am2->x(), u.magnet_moment_Am2->y(),
          u.magnet_moment_Am2->z());
      if (u.magnet_position_mm)
        put(out, ", position_mm: [%.6g, %.6g, %.6g]", u.magnet_position_mm->x(), u.magnet_position_mm->y(),
            u.magnet_position_mm->z());
      out += "}\n";
    }
    if (u.soft_iron) {
      put(out, "    iron:\n      fit_rms_pct: %.4f\n", u.iron_fit_rms_pct);
      write_vectors(out, "hard_iron_uT", u.hard_iron_uT);
      out += "      soft_iron:\n";
      for (const auto& M : *u.soft_iron) {
        out += "        - [";
        for (int j = 0; j < 9; ++j) put(out, "%s%.9g", j ? ", " : "", M(j / 3, j % 3));
        out += "]\n";
      }
    }
  }
  std::set<std::string> ids;
  for (const auto& kv : cal.joints) ids.insert(kv.first);
  for (const auto& kv : cal.joint_models) ids.insert(kv.first);
  if (!ids.empty()) out += "joints:\n";
  for (const auto& id : ids) {
    out += "  " + id + ":\n";  // ids of any length; put() formats numbers only
    if (const auto c = cal.joints.find(id); c != cal.joints.end()) {
      const SkinCorrection& k = c->second;
      put(out, "    skin: {zero_deg: %.6f, scale: %.8f, landmark_deg: %.3f", k.zero_deg, k.scale, k.landmark_deg);
      if (k.mount_R) {
        out += ", mount_R: ";
        put_rotation(out, *k.mount_R);
      }
      if (k.landmark_phi_deg) put(out, ", phi_zero_deg: %.6f, landmark_phi_deg: %.3f", k.phi_zero_deg, *k.landmark_phi_deg);
      out += "}\n";
    }
    const auto mi = cal.joint_models.find(id);
    if (mi == cal.joint_models.end()) continue;
    const JointKinematics& m = mi->second;
    put(out, "    model:\n      dof: %d\n", m.dof);
    put(out, "      centre_s1_mm: [%.6f, %.6f, %.6f]\n", m.centre_s1_mm.x(), m.centre_s1_mm.y(), m.centre_s1_mm.z());
    put(out, "      centre_s2_mm: [%.6f, %.6f, %.6f]\n", m.centre_s2_mm.x(), m.centre_s2_mm.y(), m.centre_s2_mm.z());
    if (m.dof == 1) {
      put(out, "      axis_s1: [%.12f, %.12f, %.12f]\n", m.axis_s1.x(), m.axis_s1.y(), m.axis_s1.z());
      out += "      zero_R: ";
      put_rotation(out, m.zero_R);
      out += "\n";
    }
    if (m.dof == 1 || m.skin_turn != 0.0)
      put(out, "      skin_turn: %.8f\n      sigma_skin_turn: %.8f\n", m.skin_turn, m.sigma_skin_turn);
    if (m.dof == 2 && m.skin_turn != 0.0) {
      put(out, "      skin_axis_s2: [%.12f, %.12f, %.12f]\n", m.skin_axis_s2.x(), m.skin_axis_s2.y(), m.skin_axis_s2.z());
      put(out, "      limb_axis_s2: [%.12f, %.12f, %.12f]\n", m.limb_axis_s2.x(), m.limb_axis_s2.y(), m.limb_axis_s2.z());
    }
    put(out, "      sigma_centre_mm: %.6f\n      sigma_axis_deg: %.6f\n      rms_mm: %.6f\n      frames: %ld\n",
        m.sigma_centre_mm, m.sigma_axis_deg, m.rms_mm, m.frames);
  }
  return out;
}

void save_calibration(const Calibration& cal, const std::string& path) {
  // What is written must load: a fit gone wrong (NaN, a singular matrix,
  // a coefficient beyond any sensor's) is refused here, naming the key,
  // and the old file stays.
  const std::string text = calibration_yaml(cal);
  try {
    parse_calibration(text, path);
  } catch (const Error& e) {
    throw Error(std::string(e.what()) + " (in what would be written: not written)", e.key());
  }
  write_file_atomically(path, text);
}

std::string describe(const Calibration& cal) {
  std::string s = cal.source + ": calibration version " + std::to_string(kCalibrationVersion) + ", " +
                  std::to_string(cal.units.size()) + " unit(s)\n";
  char buf[160];
  for (const auto& [id, u] : cal.units) {
    s += "  " + id + ":";
    if (u.k_per_C) {
      double kmax = 0;
      for (const auto& k : *u.k_per_C) kmax = std::max(kmax, k.cwiseAbs().maxCoeff());
      std::snprintf(buf, sizeof buf, " thermal (T_ref %.1f °C, max |k| %.5f/°C);", u.t_ref_C, kmax);
      s += buf;
    }
    if (u.bias_uT) {
      double bmax = 0;
      for (const auto& b : *u.bias_uT) bmax = std::max(bmax, b.cwiseAbs().maxCoeff());
      std::snprintf(buf, sizeof buf, " bias (at %.2f °C, max |B| %.1f µT);", u.bias_temp_C, bmax);
      s += buf;
    }
    if (u.soft_iron) {
      std::snprintf(buf, sizeof buf, " iron (fit residual %.3f %%);", u.iron_fit_rms_pct);
      s += buf;
    }
    if (u.magnet_moment_Am2) {
      std::snprintf(buf, sizeof buf, " magnet (%.4f A·m² along [%.3f %.3f %.3f]);", u.magnet_moment_Am2->norm(),
                    u.magnet_moment_Am2->normalized().x(), u.magnet_moment_Am2->normalized().y(),
                    u.magnet_moment_Am2->normalized().z());
      s += buf;
      if (u.magnet_position_mm) {
        std::snprintf(buf, sizeof buf, " magnet centre (%.3f, %.3f, %.3f) mm;", u.magnet_position_mm->x(),
                      u.magnet_position_mm->y(), u.magnet_position_mm->z());
        s += buf;
      }
    }
    if (!u.k_per_C && !u.bias_uT && !u.soft_iron && !u.magnet_moment_Am2) s += " nothing calibrated";
    s += "\n";
  }
  for (const auto& [id, c] : cal.joints) {
    std::snprintf(buf, sizeof buf, "  joint %s: skin (zero at %.3f°, scale %.5f, landmark %.1f°", id.c_str(),
                  c.zero_deg, c.scale, c.landmark_deg);
    s += buf;
    if (c.mount_R) s += "; the unit's mounting from the zero hold";
    if (c.landmark_phi_deg) {
      std::snprintf(buf, sizeof buf, "; φ %+.3f° off at the landmark's φ %.1f°", c.phi_zero_deg, *c.landmark_phi_deg);
      s += buf;
    }
    s += ")\n";
  }
  for (const auto& [id, m] : cal.joint_models) {
    if (m.dof == 1)
      std::snprintf(buf, sizeof buf,
                    "  joint %s: hinge model (axis [%.3f %.3f %.3f] ±%.2f°, centre ±%.2f mm, %ld frames)\n", id.c_str(),
                    m.axis_s1.x(), m.axis_s1.y(), m.axis_s1.z(), m.sigma_axis_deg, m.sigma_centre_mm, m.frames);
    else
      std::snprintf(buf, sizeof buf, "  joint %s: ball model (centre [%.1f %.1f %.1f] mm ±%.2f mm, %ld frames)\n",
                    id.c_str(), m.centre_s1_mm.x(), m.centre_s1_mm.y(), m.centre_s1_mm.z(), m.sigma_centre_mm,
                    m.frames);
    s += buf;
  }
  return s;
}

}  // namespace magdot::calibration
