// A tiny "--flag value" parser for the avatar verbs: every flag is named, every value checked.
#pragma once

#include "avatar/dem/narrow_phase.h"

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace avatar::cli {

/// Flags after the verb: "--name value" pairs and bare "--switch"es; other words are positional.
class Args {
 public:
  Args(int argc, char** argv, int first, const std::vector<std::string>& switches);
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  std::string text(const std::string& name) const;
  std::string text(const std::string& name, const std::string& fallback) const;
  /// A finite number; `positive` rejects zero and negatives. Messages name the flag and its unit.
  double number(const std::string& name, const std::string& unit, bool positive) const;
  double number(const std::string& name, const std::string& unit, bool positive, double fallback) const;
  std::vector<double> numbers(const std::string& name, std::size_t count, const std::string& unit) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::map<std::string, std::string> values_;
  std::vector<std::string> positional_;
};

/// --`name` per-pair|per-node as a contact mode; none where the flag is not given. Throws
/// UsageError naming the flag and the accepted values for anything else.
std::optional<ContactMode> contactModeFlag(const Args& args, const std::string& name);

/// Thrown for bad usage; main prints it and exits with status 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace avatar::cli
