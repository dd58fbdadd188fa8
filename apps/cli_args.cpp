#include "cli_args.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace avatar::cli {

namespace {
bool isNumber(const char* word) {
  char* end = nullptr;
  std::strtod(word, &end);
  return end != word && *end == '\0';
}
}  // namespace

Args::Args(int argc, char** argv, int first, const std::vector<std::string>& switches) {
  for (int i = first; i < argc; ++i) {
    const std::string word = argv[i];
    const bool shortOutput = word == "-o";  // the one short flag: -o OUT
    if (word.rfind("--", 0) != 0 && !shortOutput) {
      positional_.push_back(word);
      continue;
    }
    const std::string name = shortOutput ? "o" : word.substr(2);
    if (std::find(switches.begin(), switches.end(), name) != switches.end()) {
      values_[name] = "";
      continue;
    }
    if (i + 1 >= argc) throw UsageError("--" + name + " needs a value");
    // Flags taking several numbers ("--ellipsoid 12 9 6") collect until the next flag.
    std::string value = argv[++i];
    while (i + 1 < argc && isNumber(argv[i + 1])) value += std::string(" ") + argv[++i];
    values_[name] = value;
  }
}

std::string Args::text(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) throw UsageError("missing --" + name);
  return it->second;
}

std::string Args::text(const std::string& name, const std::string& fallback) const {
  return has(name) ? text(name) : fallback;
}

std::vector<double> Args::numbers(const std::string& name, std::size_t count,
                                  const std::string& unit) const {
  std::istringstream ss(text(name));
  std::vector<double> out;
  std::string token;
  while (ss >> token) {
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0' || !std::isfinite(v))
      throw UsageError("--" + name + ": '" + token + "' is not a number (" + unit + ")");
    out.push_back(v);
  }
  if (out.size() != count)
    throw UsageError("--" + name + " takes " + std::to_string(count) + " number(s) in " + unit);
  return out;
}

double Args::number(const std::string& name, const std::string& unit, bool positive) const {
  const double v = numbers(name, 1, unit)[0];
  if (positive && !(v > 0.0))
    throw UsageError("--" + name + " must be positive (" + unit + "), got " + text(name));
  return v;
}

double Args::number(const std::string& name, const std::string& unit, bool positive,
                    double fallback) const {
  return has(name) ? number(name, unit, positive) : fallback;
}

std::optional<ContactMode> contactModeFlag(const Args& args, const std::string& name) {
  if (!args.has(name)) return std::nullopt;
  const std::string mode = args.text(name);
  if (mode != "per-pair" && mode != "per-node")
    throw UsageError("--" + name + " must be per-pair or per-node (got " + mode + ")");
  return mode == "per-node" ? ContactMode::PerNode : ContactMode::PerPair;
}

}  // namespace avatar::cli
