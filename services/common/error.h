#pragma once
// One error type for every bad input: its message is the single line a tool
// prints, and names the file, the line and the key where they are known.
#include <stdexcept>
#include <string>
#include <utility>

namespace magdot {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message, std::string key = "")
      : std::runtime_error(message), key_(std::move(key)) {}
  // The key, column or field at fault ("" where none is named): what a
  // service counts its refusals by.
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

// "file:line: key: reason", leaving out the parts that are empty or zero.
std::string where(const std::string& file, long line, const std::string& key = "");

[[noreturn]] void fail(const std::string& file, long line, const std::string& key,
                       const std::string& reason);

}  // namespace magdot
