// Where the tests find the measured data beside the checkout ([data] tests skip without it).
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

namespace avatar::test {

/// ../shared/data/measured by default (AVATAR_DEFAULT_MEASURED_DATA, set by CMake), or the
/// folder in the AVATAR_MEASURED_DATA environment variable.
inline std::string measuredDataFolder() {
  if (const char* env = std::getenv("AVATAR_MEASURED_DATA")) return env;
  return AVATAR_DEFAULT_MEASURED_DATA;
}

/// Path of a Sand Atlas table, or "" when it is not there.
inline std::string sandAtlasPath(const std::string& file) {
  const std::filesystem::path p = std::filesystem::path(measuredDataFolder()) / "sand-atlas" / "csv" / file;
  return std::filesystem::exists(p) ? p.string() : std::string();
}

}  // namespace avatar::test
