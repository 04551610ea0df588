// deploy/docker-compose.yml stays in step with the programs: every command
// names a built program (or magdot verb), passes only options its --help
// lists, and the shipped files it names exist.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <sstream>

#include "support/test_support.h"

namespace magdot::test {
namespace {

std::vector<std::string> words(const std::string& s) {
  std::vector<std::string> w;
  std::stringstream ss(s);
  for (std::string x; ss >> x;) w.push_back(x);
  return w;
}

// The command lines of a compose service: a list, or `bash -c "a && b"`.
std::vector<std::vector<std::string>> command_lines(const YAML::Node& command) {
  std::vector<std::string> argv;
  for (const auto& a : command) argv.push_back(a.as<std::string>());
  if (argv.size() == 3 && argv[0] == "bash" && argv[1] == "-c") {
    std::vector<std::vector<std::string>> lines;
    std::string rest = argv[2];
    for (size_t at; (at = rest.find("&&")) != std::string::npos; rest = rest.substr(at + 2))
      lines.push_back(words(rest.substr(0, at)));
    lines.push_back(words(rest));
    return lines;
  }
  return {argv};
}

// The file of the tree an installed path (/usr/share/magdot/…, or a
// compose default "${VAR:-/usr/share/magdot/…}") comes from; "" for others.
std::string shipped_source(std::string word) {
  if (const auto d = word.find(":-"); word.rfind("${", 0) == 0 && d != std::string::npos)
    word = word.substr(d + 2, word.rfind('}') - d - 2);
  const std::string share = "/usr/share/magdot/";
  if (word.rfind(share, 0) != 0) return "";
  const std::string rest = word.substr(share.size());
  return (rest.rfind("profiles/", 0) == 0 ? "deploy/" : "config/") + rest;
}

TEST(Deploy, ComposeCommandsMatchThePrograms) {
  const YAML::Node compose = YAML::LoadFile(source_path("deploy/docker-compose.yml"));
  const std::string bin = std::filesystem::path(MAGDOT_BIN).parent_path().string();
  int checked = 0;
  for (const auto& service : compose["services"]) {
    const std::string name = service.first.as<std::string>();
    ASSERT_TRUE(service.second["command"]) << name;
    for (const auto& line : command_lines(service.second["command"])) {
      ASSERT_FALSE(line.empty()) << name;
      ASSERT_TRUE(std::filesystem::exists(bin + "/" + line[0])) << name << ": no program " << line[0];
      // The verb (and sub-verb) of the magdot tool: the leading plain words.
      std::vector<std::string> help_args;
      size_t i = 1;
      while (i < line.size() && line[i].find_first_not_of("abcdefghijklmnopqrstuvwxyz") == std::string::npos)
        help_args.push_back(line[i++]);
      help_args.push_back("--help");
      const RunResult help = Process(line[0], help_args).finish();
      ASSERT_EQ(help.exit_code, 0) << name << ": " << line[0] << " --help";
      for (; i < line.size(); ++i) {
        const std::string& a = line[i];
        if (a.rfind("--", 0) == 0) {
          EXPECT_NE(help.out.find(a), std::string::npos) << name << ": " << line[0] << " has no option " << a;
        } else if (a.rfind("config/", 0) == 0) {
          EXPECT_TRUE(std::filesystem::exists(source_path(a))) << name << ": no file " << a;
        } else if (const std::string f = shipped_source(a); !f.empty()) {
          EXPECT_TRUE(std::filesystem::exists(source_path(f))) << name << ": the package ships no " << a;
        }
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, 10);  // simulate and three calibration steps, four services, two recorders
}

TEST(Deploy, TheImageInstallsThePackageOnADebianBase) {
  const std::string dockerfile = read_file(source_path("deploy/Dockerfile"));
  EXPECT_NE(dockerfile.find("FROM ${BASE}"), std::string::npos);
  EXPECT_NE(dockerfile.find("apt-get install"), std::string::npos);
  EXPECT_NE(dockerfile.find("USER magdot"), std::string::npos);
  EXPECT_NE(dockerfile.find("MAGDOT_TRANSPORT=udp"), std::string::npos);
  // Built from its own context (the package), never from the tree.
  EXPECT_EQ(dockerfile.find("COPY . "), std::string::npos);
}

}  // namespace
}  // namespace magdot::test
