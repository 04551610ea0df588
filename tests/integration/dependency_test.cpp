// The targets' dependencies as docs/architecture.md promises them: CMake's
// own graph of the project (`cmake --graphviz`, checked in as
// docs/targets.dot) read for what each target reaches, and the programs
// this build made read for what they hold. Each stage links only what it
// uses: no Ceres in the acquisition, calibration or body-model service;
// Fast DDS only in the DDS layer (services/dds, the services' node
// libraries, the SDK, the ROS 2 types and their messages) and the programs.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "support/test_support.h"

namespace magdot::test {
namespace {

// The graph's edges by target name, from the comments CMake writes beside
// each edge ("// magdot_dds -> fastrtps"), and which names are programs.
struct Graph {
  std::map<std::string, std::set<std::string>> links;
  std::set<std::string> programs;

  std::set<std::string> reached_from(const std::string& target) const {
    std::set<std::string> seen;
    std::vector<std::string> todo{target};
    while (!todo.empty()) {
      const std::string t = todo.back();
      todo.pop_back();
      const auto it = links.find(t);
      if (it == links.end()) continue;
      for (const auto& d : it->second)
        if (seen.insert(d).second) todo.push_back(d);
    }
    return seen;
  }
};

Graph parse_graph(const std::string& dot) {
  Graph g;
  const std::regex edge(R"(// (\S+) -> (\S+)$)"), program(R"re(\[ label = "([^"\\]+)", shape = egg \])re");
  std::istringstream in(dot);
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, edge)) g.links[m[1]].insert(m[2]);
    if (std::regex_search(line, m, program) && m[1] != "Executable") g.programs.insert(m[1]);
  }
  return g;
}

// The graph CMake makes of the project as a user configures it (no tests,
// no benchmarks).
std::string fresh_graph() {
  const std::string dir = scratch_dir("dependency_graph");
  const RunResult r = sh("cmake -S '" + source_path("") + "' -B '" + dir +
                         "' -DMAGDOT_BUILD_TESTS=OFF -DMAGDOT_BUILD_BENCHMARKS=OFF --graphviz='" + dir +
                         "/targets.dot' >/dev/null");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return read_file(dir + "/targets.dot");
}

const std::string& graph_text() {
  static const std::string text = fresh_graph();
  return text;
}

bool in_dds_layer(const std::string& target) {
  static const std::regex layer("magdot_dds|magdot_(ros2_)?idl|magdot_ros2_msgs|magdot_view|magdot_client|magdot_[a-z0-9_]+_node");
  return std::regex_match(target, layer);
}

TEST(Dependencies, TheCheckedInGraphIsCMakes) {
  const std::string path = source_path("docs/targets.dot");
  if (const char* u = std::getenv("MAGDOT_UPDATE_DOCS"); u && std::string(u) == "1") write_file(path, graph_text());
  EXPECT_EQ(read_file(path), graph_text())
      << "docs/targets.dot is not the project's graph; regenerate it with MAGDOT_UPDATE_DOCS=1";
}

TEST(Dependencies, EachTargetReachesOnlyWhatItsStageUses) {
  const Graph g = parse_graph(graph_text());
  ASSERT_GE(g.programs.size(), 5u) << graph_text();
  // The rules bite: the tracking service does reach Ceres and Fast DDS.
  ASSERT_TRUE(g.reached_from("magdot-tracking").count("Ceres::ceres"));
  ASSERT_TRUE(g.reached_from("magdot-tracking").count("fastrtps"));
  for (const char* t : {"magdot-acquisition", "magdot-calibration", "magdot-body-model", "magdot_dds"})
    EXPECT_FALSE(g.reached_from(t).count("Ceres::ceres")) << t << " links Ceres";
  int libraries = 0;
  for (const auto& [target, _] : g.links) {
    if (target.rfind("magdot_", 0) != 0 || in_dds_layer(target)) continue;  // ours, not of the DDS layer
    ++libraries;
    const auto reached = g.reached_from(target);
    EXPECT_FALSE(reached.count("fastrtps") || reached.count("fastcdr")) << target << " links Fast DDS";
  }
  EXPECT_GE(libraries, 6) << "the stage libraries: common, acquisition, calibration, tracking, body model, pipeline";
  // The SDK: the types and the client link Fast DDS and nothing of the stages.
  for (const char* t : {"magdot_idl", "magdot_client"}) {
    for (const char* no : {"Ceres::ceres", "yaml-cpp", "magdot_common", "CLI11::CLI11"})
      EXPECT_FALSE(g.reached_from(t).count(no)) << t << " links " << no;
  }
}

// What the link put in the programs: Debian's Ceres target is its static
// archive, so its code shows as symbols, the libraries it needs as NEEDED.
std::string ceres_in(const std::string& program) {
  const std::string path = std::filesystem::path(MAGDOT_BIN).parent_path().string() + "/" + program;
  const RunResult needed = sh("readelf -d '" + path + "' | grep -E 'NEEDED.*lib(ceres|glog|cholmod)'");
  const RunResult symbols = sh("nm -C '" + path + "' | grep -c ' ceres::' || true");
  EXPECT_EQ(symbols.exit_code, 0) << symbols.err;
  return needed.out + (std::stol("0" + symbols.out) > 0 ? symbols.out + " ceres:: symbols" : "");
}

TEST(Dependencies, ProgramsHoldNoCeresWhereTheyUseNone) {
  EXPECT_NE(ceres_in("magdot-tracking"), "") << "the check finds Ceres where it is";
  for (const char* p : {"magdot-acquisition", "magdot-calibration", "magdot-body-model"})
    EXPECT_EQ(ceres_in(p), "") << p;
}

}  // namespace
}  // namespace magdot::test
