#include "common/error.h"

namespace magdot {

std::string where(const std::string& file, long line, const std::string& key) {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  if (!key.empty()) s += (s.empty() ? "" : ": ") + key;
  return s;
}

void fail(const std::string& file, long line, const std::string& key, const std::string& reason) {
  const std::string w = where(file, line, key);
  throw Error(w.empty() ? reason : w + ": " + reason, key);
}

}  // namespace magdot
