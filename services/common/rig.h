#pragma once
// The rig model of SPEC §3: units (sensor layout, magnet) and the joints that
// pair them. Every per-unit value comes from the rig file, never from code.
#include <Eigen/Core>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>
#include <yaml-cpp/yaml.h>

#include "common/build_info.h"
#include "common/error.h"

namespace magdot {

constexpr int kMaxSensorsPerUnit = build_info::kMaxSensors;

struct Magnet {
  Eigen::Vector3d position_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment_dir = Eigen::Vector3d::UnitZ();  // unit vector
  double moment_Am2 = 0.0;
  // Cylinder size (SPEC §1: 8 mm × 8 mm), optional keys of the rig's magnet.
  double diameter_mm = 8.0;
  double length_mm = 8.0;
  Eigen::Vector3d moment() const { return moment_dir * moment_Am2; }  // A·m²
  double octupole_mm2() const;  // see physics/multipole_field.h
};

// A real magnet's tolerances about the rig's (1σ): its moment's size
// (relative, a magnet grade's spread), its direction (degrees, each way) and
// its centre (mm, each axis: a magnet in a machined pocket).
constexpr double kMagnetMomentSigma = 0.03;
constexpr double kMagnetTiltSigma_deg = 2.0;
constexpr double kMagnetPlacementSigma_mm = 0.3;

struct Unit {
  std::string id;
  std::vector<Eigen::Vector3d> sensors_mm;  // index = sensor number
  Magnet magnet;
  // The id its firmware puts in every frame (firmware/PROTOCOL.md), 1..65535;
  // the optional key `hardware_id`, else its place in the rig (1 for the first).
  long hardware_id = 0;
};

struct Joint {
  std::string id;
  int dof = 1;
  std::string proximal;
  std::string distal;
  // Limb direction in the distal unit's frame; 2-DoF joints only.
  std::optional<Eigen::Vector3d> limb_axis_in_distal;
  // It as a unit vector, z of S2 where the rig gives none.
  Eigen::Vector3d limb_axis() const { return limb_axis_in_distal.value_or(Eigen::Vector3d::UnitZ()).normalized(); }
};

struct Rig {
  std::string source;  // file it was read from
  std::vector<Unit> units;
  std::vector<Joint> joints;
  YAML::Node document;  // the whole file, for consumers of keys SPEC leaves open

  const Unit* find_unit(const std::string& id) const;
  const Unit* find_hardware_id(long hardware_id) const;
  const Joint* find_joint(const std::string& id) const;
  // Index of the unit, or throws Error naming the id.
  size_t unit_index(const std::string& id) const;
};

// Reads and validates a rig; throws Error("file:line: key: reason").
Rig load_rig(const std::string& path);
// The same from text, `name` standing for the file in messages.
Rig parse_rig(const std::string& text, const std::string& name);

// Helpers for reading other project YAML (scenarios, calibration) with the
// same one-line messages.
class YamlContext {
 public:
  explicit YamlContext(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(const YAML::Node& node, const std::string& key,
                         const std::string& reason) const;
  double number(const YAML::Node& node, const std::string& key) const;
  double number_or(const YAML::Node& parent, const std::string& name, const std::string& key,
                   double fallback) const;
  // A whole number in [lo, hi], checked before it is narrowed.
  long integer(const YAML::Node& node, const std::string& key, long lo = -(1L << 53), long hi = 1L << 53) const;
  std::string string(const YAML::Node& node, const std::string& key) const;
  // An id: 1 to limits::kMaxIdLength of [A-Za-z0-9_.-] (SPEC §3).
  std::string id(const YAML::Node& node, const std::string& key) const;
  // A time span in seconds: > 0 and at most limits::kMaxDuration_s.
  double seconds(const YAML::Node& node, const std::string& key) const;
  double seconds_or(const YAML::Node& parent, const std::string& name, const std::string& key, double fallback) const;
  bool boolean(const YAML::Node& node, const std::string& key) const;
  Eigen::Vector3d vec3(const YAML::Node& node, const std::string& key) const;
  YAML::Node child(const YAML::Node& parent, const std::string& name,
                   const std::string& key) const;  // required
  // Refuses a mapping with a key not in `allowed`, naming it and them (for
  // the project's own files: a rig's unknown keys are ignored, SPEC §3).
  void check_keys(const YAML::Node& node, const std::string& key, std::initializer_list<const char*> allowed) const;
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

// Parses YAML, refusing (with file, line and key) a syntax error, a key
// given twice in one mapping, and nesting deeper than limits::kMaxYamlDepth;
// a file also when it is a directory or larger than limits::kMaxYamlBytes.
YAML::Node load_yaml_file(const std::string& path);
YAML::Node load_yaml_text(const std::string& text, const std::string& name);
// The whole of a text file, refused (named) when it is a directory, cannot
// be read, or is larger than `max_bytes`.
std::string read_text_file(const std::string& path, long max_bytes);
// Whether `id` is a valid id (see YamlContext::id).
bool valid_id(const std::string& id);

// Runs `parse`, turning any yaml-cpp exception that escaped it into an Error
// naming `file` and the line: no loader's failure goes unnamed.
template <typename F>
auto named_yaml_errors(const std::string& file, F&& parse) -> decltype(parse()) {
  try {
    return parse();
  } catch (const YAML::Exception& e) {
    magdot::fail(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "YAML: " + e.msg);
  }
}

}  // namespace magdot
