#include "mcap/ros2msg.h"

#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "common/error.h"

namespace magdot::mcap {

// Generated from idl/ros2msg/ (CMakeLists.txt): type -> definition.
const std::map<std::string, std::string>& ros2msg_definitions();

namespace {

bool primitive(const std::string& t) {
  static const std::set<std::string> p = {"bool",  "byte",   "char",   "float32", "float64", "int8",
                                          "uint8", "int16",  "uint16", "int32",   "uint32",  "int64",
                                          "uint64", "string", "wstring"};
  return p.count(t) > 0 || t.rfind("string<=", 0) == 0 || t.rfind("wstring<=", 0) == 0;
}

// The message types a definition's fields use, as pkg/msg/Type.
std::vector<std::string> used_types(const std::string& type, const std::string& definition) {
  const std::string pkg = type.substr(0, type.find('/'));
  std::vector<std::string> out;
  std::istringstream in(definition);
  for (std::string line; std::getline(in, line);) {
    std::istringstream ls(line);
    std::string t;
    if (!(ls >> t) || t[0] == '#') continue;
    t = t.substr(0, t.find('['));
    if (primitive(t)) continue;
    const auto slash = t.find('/');
    out.push_back(slash == std::string::npos ? pkg + "/msg/" + t : t.substr(0, slash) + "/msg/" + t.substr(slash + 1));
  }
  return out;
}

const std::string& definition_of(const std::string& type) {
  auto it = ros2msg_definitions().find(type);
  if (it == ros2msg_definitions().end()) fail("", 0, "schema", "no ROS 2 message definition of '" + type + "'");
  return it->second;
}

}  // namespace

std::string ros2msg_schema(const std::string& type) {
  std::string schema = definition_of(type);
  std::set<std::string> seen{type};
  std::vector<std::string> todo = used_types(type, schema);
  for (size_t i = 0; i < todo.size(); ++i) {
    const std::string t = todo[i];
    if (!seen.insert(t).second) continue;
    const std::string& d = definition_of(t);
    schema += std::string(80, '=') + "\nMSG: " + t.substr(0, t.find('/')) + "/" + t.substr(t.rfind('/') + 1) + "\n" + d;
    for (const auto& u : used_types(t, d)) todo.push_back(u);
  }
  return schema;
}

}  // namespace magdot::mcap
