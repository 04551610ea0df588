#include "common/rig.h"

#include <gtest/gtest.h>

#include <regex>

#include "common/error.h"
#include "support/test_support.h"

namespace magdot {
namespace {

const char* kGood = R"(units:
  - id: a
    sensors_mm: [[0, 10, 0], [-5, 5, 0]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 0, 2]
      moment_Am2: 0.2
  - id: b
    sensors_mm: [[0, 10, 0]]
    magnet:
      position_mm: [0, -22, 13]
      moment_dir: [0, 1, 0]
      moment_Am2: 0.2
joints:
  - id: j
    dof: 2
    proximal: a
    distal: b
    limb_axis_in_distal: [0, 0, 1]
body: {ignored: true}
)";

// Replaces the first occurrence of `from` in the good rig.
std::string variant(const std::string& from, const std::string& to) {
  std::string s = kGood;
  auto i = s.find(from);
  EXPECT_NE(i, std::string::npos) << from;
  return s.replace(i, from.size(), to);
}

std::string error_of(const std::string& text) {
  try {
    parse_rig(text, "r.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Rig, ParsesValidRigAndNormalisesDirections) {
  Rig r = parse_rig(kGood, "r.yaml");
  ASSERT_EQ(r.units.size(), 2u);
  EXPECT_EQ(r.units[0].sensors_mm.size(), 2u);
  EXPECT_DOUBLE_EQ(r.units[0].magnet.moment_dir.z(), 1.0);
  EXPECT_DOUBLE_EQ(r.units[1].magnet.position_mm.y(), -22.0);
  ASSERT_EQ(r.joints.size(), 1u);
  EXPECT_EQ(r.joints[0].dof, 2);
  ASSERT_TRUE(r.joints[0].limb_axis_in_distal.has_value());
  EXPECT_EQ(r.unit_index("b"), 1u);
  EXPECT_TRUE(r.document["body"]["ignored"].as<bool>());
  EXPECT_DOUBLE_EQ(r.units[0].magnet.diameter_mm, 8.0);  // SPEC §1 default
  EXPECT_DOUBLE_EQ(r.units[0].magnet.octupole_mm2(), 4.0);
}

TEST(Rig, ShippedCanonicalRigsLoad) {
  Rig e = load_rig(test::source_path("config/rigs/elbow.yaml"));
  ASSERT_EQ(e.units.size(), 2u);
  EXPECT_EQ(e.units[0].sensors_mm.size(), 10u);
  EXPECT_EQ(e.joints[0].dof, 1);
  EXPECT_DOUBLE_EQ(e.units[1].sensors_mm[9].z(), 10.0);
  Rig s = load_rig(test::source_path("config/rigs/shoulder.yaml"));
  EXPECT_EQ(s.joints[0].dof, 2);
  EXPECT_DOUBLE_EQ(s.units[1].magnet.moment_dir.y(), 1.0);
}

struct BadCase {
  const char* name;
  std::string text;
  std::string expected;  // a regex the message must match
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class RigBad : public ::testing::TestWithParam<BadCase> {};

TEST_P(RigBad, NamesFileLineAndKey) {
  const std::string msg = error_of(GetParam().text);
  EXPECT_TRUE(std::regex_search(msg, std::regex(GetParam().expected)))
      << "message: " << msg << "\nexpected: " << GetParam().expected;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line only: " << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, RigBad,
    ::testing::Values(
        BadCase{"missing_unit", variant("distal: b", "distal: nope"),
                "^r\\.yaml:18: joints\\[j\\]\\.distal: names a missing unit 'nope'$"},
        BadCase{"duplicate_unit", variant("id: b", "id: a"),
                "^r\\.yaml:8: units\\[1\\]\\.id: duplicate unit id 'a'$"},
        BadCase{"zero_moment", variant("moment_Am2: 0.2", "moment_Am2: 0"),
                "^r\\.yaml:7: units\\[a\\]\\.magnet\\.moment_Am2: must be > 0"},
        BadCase{"negative_moment", variant("moment_Am2: 0.2", "moment_Am2: -1"),
                "^r\\.yaml:7: units\\[a\\]\\.magnet\\.moment_Am2: must be > 0"},
        BadCase{"dof_3", variant("dof: 2", "dof: 3"),
                "^r\\.yaml:16: joints\\[j\\]\\.dof: must be in 1\\.\\.2 \\(got 3\\)$"},
        // Checked before it is narrowed: 2^32 + 1 is not read as 1.
        BadCase{"dof_wraps", variant("dof: 2", "dof: 4294967297"),
                "^r\\.yaml:16: joints\\[j\\]\\.dof: must be in 1\\.\\.2 \\(got 4294967297\\)$"},
        BadCase{"duplicate_key", variant("dof: 2", "dof: 2\n    dof: 1"),
                "^r\\.yaml:17: joints\\[0\\]\\.dof: duplicate key$"},
        BadCase{"joint_id_yaml_characters", variant("id: j", "id: 'el: bow #x'"),
                "^r\\.yaml:15: joints\\[0\\]\\.id: 'el: bow #x' is not an id"},
        BadCase{"id_too_long", variant("id: j", "id: " + std::string(33, 'j')),
                "^r\\.yaml:15: joints\\[0\\]\\.id: 'j+' is not an id: 1 to 32 "},
        BadCase{"nested_too_deep", "units: " + std::string(100, '[') + std::string(100, ']') + "\n",
                "^r\\.yaml:1: units\\[0\\]\\[0\\]\\[0\\]: nested deeper than 64 levels$"},
        BadCase{"dof_text", variant("dof: 2", "dof: two"),
                "^r\\.yaml:16: joints\\[j\\]\\.dof: not a number: 'two'"},
        BadCase{"no_limb_axis", variant("    limb_axis_in_distal: [0, 0, 1]\n", ""),
                "^r\\.yaml:\\d+: joints\\[j\\]\\.limb_axis_in_distal: missing \\(required"},
        BadCase{"zero_limb_axis", variant("limb_axis_in_distal: [0, 0, 1]", "limb_axis_in_distal: [0, 0, 0]"),
                "^r\\.yaml:19: joints\\[j\\]\\.limb_axis_in_distal: zero vector"},
        BadCase{"non_numeric", variant("position_mm: [0, -22, 13]", "position_mm: [0, abc, 13]"),
                "^r\\.yaml:5: units\\[a\\]\\.magnet\\.position_mm\\[1\\]: not a number: 'abc'"},
        BadCase{"short_vector", variant("position_mm: [0, -22, 13]", "position_mm: [0, -22]"),
                "^r\\.yaml:5: units\\[a\\]\\.magnet\\.position_mm: expected \\[x, y, z\\]"},
        BadCase{"no_sensors", variant("sensors_mm: [[0, 10, 0]]", "sensors_mm: []"),
                "^r\\.yaml:9: units\\[b\\]\\.sensors_mm: no sensors"},
        BadCase{"zero_diameter", variant("      moment_Am2: 0.2\n", "      moment_Am2: 0.2\n      diameter_mm: 0\n"),
                "^r\\.yaml:8: units\\[a\\]\\.magnet\\.diameter_mm: must be > 0"},
        BadCase{"zero_direction", variant("moment_dir: [0, 0, 2]", "moment_dir: [0, 0, 0]"),
                "^r\\.yaml:6: units\\[a\\]\\.magnet\\.moment_dir: zero vector"},
        BadCase{"missing_magnet_key", variant("      moment_Am2: 0.2\n", ""),
                "^r\\.yaml:\\d+: units\\[a\\]\\.magnet\\.moment_Am2: missing"},
        BadCase{"bad_id", variant("id: a\n", "id: 'a b'\n"),
                "^r\\.yaml:2: units\\[0\\]\\.id: 'a b' is not an id: 1 to 32 of letters, digits, _, - and \\.$"},
        BadCase{"same_unit_twice", variant("distal: b", "distal: a"),
                "^r\\.yaml:18: joints\\[j\\]\\.distal: proximal and distal are the same unit"},
        BadCase{"unit_twice_as_proximal",
                std::string(kGood).replace(std::string(kGood).find("body:"), 5,
                                           "  - id: k\n    dof: 1\n    proximal: a\n    distal: b\nbody:"),
                "^r\\.yaml:22: joints\\[k\\]\\.proximal: unit 'a' is already proximal of joint 'j'"},
        BadCase{"yaml_syntax", variant("dof: 2", "dof: [2"), "^r\\.yaml:\\d+: YAML syntax"},
        BadCase{"no_units", "joints: []\n", "^r\\.yaml:1: units: missing"},
        BadCase{"not_a_map", "- 1\n- 2\n", "^r\\.yaml: expected a mapping"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Rig, MissingFileIsOneLine) {
  try {
    load_rig("/nonexistent/rig.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/rig.yaml: cannot open: No such file or directory");
  }
}

}  // namespace
}  // namespace magdot
