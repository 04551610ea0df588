#include "common/rig.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "common/csv.h"
#include "common/error.h"
#include "common/limits.h"
#include "common/physics/multipole_field.h"

namespace magdot {

void YamlContext::fail(const YAML::Node& node, const std::string& key,
                       const std::string& reason) const {
  long line = node.IsDefined() ? node.Mark().line + 1 : 0;
  if (line < 0) line = 0;
  magdot::fail(file_, line, key, reason);
}

double YamlContext::number(const YAML::Node& node, const std::string& key) const {
  if (!node.IsDefined() || node.IsNull()) magdot::fail(file_, 0, key, "missing");
  if (!node.IsScalar()) fail(node, key, "expected a number");
  double v;
  if (!YAML::convert<double>::decode(node, v)) fail(node, key, "not a number: '" + node.Scalar() + "'");
  if (!std::isfinite(v)) fail(node, key, "not a finite number");
  return v;
}

double YamlContext::number_or(const YAML::Node& parent, const std::string& name,
                              const std::string& key, double fallback) const {
  if (!parent.IsMap() || !parent[name]) return fallback;
  return number(parent[name], key);
}

long YamlContext::integer(const YAML::Node& node, const std::string& key, long lo, long hi) const {
  const double v = number(node, key);
  if (v != std::floor(v)) fail(node, key, "expected a whole number");
  if (v < static_cast<double>(lo) || v > static_cast<double>(hi))
    fail(node, key, "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + " (got " + node.Scalar() + ")");
  return static_cast<long>(v);
}

bool valid_id(const std::string& id) {
  if (id.empty() || id.size() > limits::kMaxIdLength) return false;
  for (const char c : id)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.') return false;
  return true;
}

std::string YamlContext::id(const YAML::Node& node, const std::string& key) const {
  const std::string v = string(node, key);
  if (!valid_id(v))
    fail(node, key, "'" + v + "' is not an id: 1 to " + std::to_string(limits::kMaxIdLength) +
                        " of letters, digits, _, - and .");
  return v;
}

void YamlContext::check_keys(const YAML::Node& node, const std::string& key,
                             std::initializer_list<const char*> allowed) const {
  if (!node.IsMap()) fail(node, key, "expected a mapping");
  for (const auto& kv : node) {
    const std::string k = kv.first.Scalar();
    if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return k == a; }) == allowed.end()) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      fail(kv.first, key.empty() ? k : key + "." + k, "unknown key (expected one of " + list + ")");
    }
  }
}

double YamlContext::seconds(const YAML::Node& node, const std::string& key) const {
  const double v = number(node, key);
  if (!(v > 0)) fail(node, key, "must be > 0");
  if (v > limits::kMaxDuration_s) fail(node, key, "must be at most " + format_double(limits::kMaxDuration_s) + " s");
  return v;
}

double YamlContext::seconds_or(const YAML::Node& parent, const std::string& name, const std::string& key,
                               double fallback) const {
  if (!parent.IsMap() || !parent[name]) return fallback;
  return seconds(parent[name], key);
}

std::string YamlContext::string(const YAML::Node& node, const std::string& key) const {
  if (!node.IsDefined() || node.IsNull()) magdot::fail(file_, 0, key, "missing");
  if (!node.IsScalar()) fail(node, key, "expected a string");
  return node.Scalar();
}

bool YamlContext::boolean(const YAML::Node& node, const std::string& key) const {
  bool v;
  if (!node.IsScalar() || !YAML::convert<bool>::decode(node, v))
    fail(node, key, "expected true or false");
  return v;
}

Eigen::Vector3d YamlContext::vec3(const YAML::Node& node, const std::string& key) const {
  if (!node.IsDefined() || node.IsNull()) magdot::fail(file_, 0, key, "missing");
  if (!node.IsSequence() || node.size() != 3) fail(node, key, "expected [x, y, z]");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = number(node[i], key + "[" + std::to_string(i) + "]");
  return v;
}

YAML::Node YamlContext::child(const YAML::Node& parent, const std::string& name,
                              const std::string& key) const {
  if (!parent.IsMap()) fail(parent, key, "expected a mapping");
  YAML::Node n = parent[name];
  if (!n) fail(parent, key, "missing");
  return n;
}

namespace {

long line_of(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

// yaml-cpp keeps every entry of a mapping, and node[key] finds the first:
// a key given twice would silently lose the second.
void check_strict(const YAML::Node& n, const std::string& name, const std::string& key, int depth) {
  if (depth > limits::kMaxYamlDepth)
    magdot::fail(name, line_of(n), key, "nested deeper than " + std::to_string(limits::kMaxYamlDepth) + " levels");
  if (n.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : n) {
      const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : "";
      const std::string full = key.empty() ? k : key + "." + k;
      if (!kv.first.IsScalar()) magdot::fail(name, line_of(kv.first), key, "a key that is not a plain scalar");
      if (!seen.insert(k).second) magdot::fail(name, line_of(kv.first), full, "duplicate key");
      check_strict(kv.second, name, full, depth + 1);
    }
  } else if (n.IsSequence()) {
    // Past a few levels the key names the outermost list only.
    for (size_t i = 0; i < n.size(); ++i)
      check_strict(n[i], name, depth < 4 ? key + "[" + std::to_string(i) + "]" : key, depth + 1);
  }
}

}  // namespace

YAML::Node load_yaml_text(const std::string& text, const std::string& name) {
  if (static_cast<long>(text.size()) > limits::kMaxYamlBytes)
    magdot::fail(name, 0, "", "larger than " + std::to_string(limits::kMaxYamlBytes >> 20) + " MB");
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    magdot::fail(name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "YAML syntax: " + e.msg);
  }
  named_yaml_errors(name, [&] { check_strict(root, name, "", 0); });
  return root;
}

std::string read_text_file(const std::string& path, long max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) magdot::fail(path, 0, "", "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) magdot::fail(path, 0, "", std::string("cannot open: ") + std::strerror(errno));
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && static_cast<long>(size) > max_bytes)
    magdot::fail(path, 0, "", "larger than " + std::to_string(max_bytes >> 20) + " MB");
  std::string text;
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<size_t>(in.gcount()));
    if (static_cast<long>(text.size()) > max_bytes)
      magdot::fail(path, 0, "", "larger than " + std::to_string(max_bytes >> 20) + " MB");
  }
  if (in.bad()) magdot::fail(path, 0, "", "read error");
  return text;
}

YAML::Node load_yaml_file(const std::string& path) {
  return load_yaml_text(read_text_file(path, limits::kMaxYamlBytes), path);
}

double Magnet::octupole_mm2() const { return physics::cylinder_octupole_mm2(diameter_mm, length_mm); }

const Unit* Rig::find_unit(const std::string& id) const {
  for (const auto& u : units)
    if (u.id == id) return &u;
  return nullptr;
}

const Unit* Rig::find_hardware_id(long hardware_id) const {
  for (const auto& u : units)
    if (u.hardware_id == hardware_id) return &u;
  return nullptr;
}

const Joint* Rig::find_joint(const std::string& id) const {
  for (const auto& j : joints)
    if (j.id == id) return &j;
  return nullptr;
}

size_t Rig::unit_index(const std::string& id) const {
  for (size_t i = 0; i < units.size(); ++i)
    if (units[i].id == id) return i;
  magdot::fail(source, 0, "", "unknown unit '" + id + "'");
}

namespace {

Unit parse_unit(const YamlContext& y, const YAML::Node& n, const std::string& key) {
  if (!n.IsMap()) y.fail(n, key, "expected a mapping");
  Unit u;
  u.id = y.id(y.child(n, "id", key + ".id"), key + ".id");
  const std::string k = "units[" + u.id + "]";
  YAML::Node s = y.child(n, "sensors_mm", k + ".sensors_mm");
  if (!s.IsSequence()) y.fail(s, k + ".sensors_mm", "expected a list of [x, y, z]");
  if (s.size() == 0) y.fail(s, k + ".sensors_mm", "no sensors");
  if (s.size() > kMaxSensorsPerUnit)
    y.fail(s, k + ".sensors_mm", "more than " + std::to_string(kMaxSensorsPerUnit) + " sensors");
  for (size_t i = 0; i < s.size(); ++i)
    u.sensors_mm.push_back(y.vec3(s[i], k + ".sensors_mm[" + std::to_string(i) + "]"));
  YAML::Node m = y.child(n, "magnet", k + ".magnet");
  u.magnet.position_mm = y.vec3(y.child(m, "position_mm", k + ".magnet.position_mm"),
                                k + ".magnet.position_mm");
  YAML::Node dn = y.child(m, "moment_dir", k + ".magnet.moment_dir");
  Eigen::Vector3d d = y.vec3(dn, k + ".magnet.moment_dir");
  if (d.norm() < 1e-9) y.fail(dn, k + ".magnet.moment_dir", "zero vector");
  u.magnet.moment_dir = d.normalized();
  YAML::Node mn = y.child(m, "moment_Am2", k + ".magnet.moment_Am2");
  u.magnet.moment_Am2 = y.number(mn, k + ".magnet.moment_Am2");
  if (!(u.magnet.moment_Am2 > 0))
    y.fail(mn, k + ".magnet.moment_Am2", "must be > 0 (got " + mn.Scalar() + ")");
  for (auto [name, value] : {std::pair{"diameter_mm", &u.magnet.diameter_mm}, std::pair{"length_mm", &u.magnet.length_mm}}) {
    *value = y.number_or(m, name, k + ".magnet." + name, *value);
    if (!(*value > 0)) y.fail(m[name], k + ".magnet." + name, "must be > 0");
  }
  if (n["hardware_id"]) u.hardware_id = y.integer(n["hardware_id"], k + ".hardware_id", 1, 65535);
  return u;
}

}  // namespace

static Rig parse_rig_document(const std::string& text, const std::string& name) {
  YamlContext y(name);
  Rig rig;
  rig.source = name;
  rig.document = load_yaml_text(text, name);
  const YAML::Node& root = rig.document;
  if (!root.IsMap()) magdot::fail(name, 0, "", "expected a mapping with 'units' and 'joints'");
  YAML::Node units = y.child(root, "units", "units");
  if (!units.IsSequence() || units.size() == 0) y.fail(units, "units", "expected a non-empty list");
  std::map<std::string, size_t> unit_ids;
  for (size_t i = 0; i < units.size(); ++i) {
    Unit u = parse_unit(y, units[i], "units[" + std::to_string(i) + "]");
    if (unit_ids.count(u.id)) y.fail(units[i]["id"], "units[" + std::to_string(i) + "].id", "duplicate unit id '" + u.id + "'");
    unit_ids[u.id] = i;
    rig.units.push_back(std::move(u));
  }
  std::map<long, std::string> hardware_ids;
  for (size_t i = 0; i < rig.units.size(); ++i) {
    Unit& u = rig.units[i];
    if (u.hardware_id == 0) u.hardware_id = static_cast<long>(i) + 1;
    const auto [it, fresh] = hardware_ids.emplace(u.hardware_id, u.id);
    if (!fresh)
      y.fail(units[i]["hardware_id"] ? units[i]["hardware_id"] : units[i]["id"], "units[" + u.id + "].hardware_id",
             "hardware id " + std::to_string(u.hardware_id) + " is also unit '" + it->second + "''s");
  }
  const YAML::Node joints = root["joints"] ? root["joints"] : YAML::Node(YAML::NodeType::Sequence);
  if (!joints.IsSequence()) y.fail(joints, "joints", "expected a list");
  std::map<std::string, std::string> role_of;  // "proximal:unit" -> joint
  for (size_t i = 0; i < joints.size(); ++i) {
    const YAML::Node& n = joints[i];
    std::string k = "joints[" + std::to_string(i) + "]";
    if (!n.IsMap()) y.fail(n, k, "expected a mapping");
    Joint j;
    j.id = y.id(y.child(n, "id", k + ".id"), k + ".id");
    if (rig.find_joint(j.id)) y.fail(n["id"], k + ".id", "duplicate joint id '" + j.id + "'");
    k = "joints[" + j.id + "]";
    YAML::Node dofn = y.child(n, "dof", k + ".dof");
    j.dof = static_cast<int>(y.integer(dofn, k + ".dof", 1, 2));
    for (const char* role : {"proximal", "distal"}) {
      YAML::Node rn = y.child(n, role, k + "." + role);
      std::string uid = y.string(rn, k + "." + role);
      if (!unit_ids.count(uid)) y.fail(rn, k + "." + role, "names a missing unit '" + uid + "'");
      std::string rk = std::string(role) + ":" + uid;
      if (role_of.count(rk))
        y.fail(rn, k + "." + role, "unit '" + uid + "' is already " + role + " of joint '" + role_of[rk] + "'");
      role_of[rk] = j.id;
      (std::string(role) == "proximal" ? j.proximal : j.distal) = uid;
    }
    if (j.proximal == j.distal)
      y.fail(n["distal"], k + ".distal", "proximal and distal are the same unit");
    if (j.dof == 2) {
      YAML::Node an = n["limb_axis_in_distal"];
      if (!an) y.fail(n, k + ".limb_axis_in_distal", "missing (required for a 2-DoF joint)");
      Eigen::Vector3d a = y.vec3(an, k + ".limb_axis_in_distal");
      if (a.norm() < 1e-9) y.fail(an, k + ".limb_axis_in_distal", "zero vector");
      j.limb_axis_in_distal = a.normalized();
    }
    rig.joints.push_back(std::move(j));
  }
  return rig;
}

Rig parse_rig(const std::string& text, const std::string& name) {
  return named_yaml_errors(name, [&] { return parse_rig_document(text, name); });
}

Rig load_rig(const std::string& path) { return parse_rig(read_text_file(path, limits::kMaxYamlBytes), path); }

}  // namespace magdot
