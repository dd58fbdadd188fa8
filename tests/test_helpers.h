// Shared helpers for the tests: random points near a sphere, angles, temporary folders.
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>

namespace avatar::test {

inline double angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = a.normalized().dot(b.normalized());
  return std::acos(std::max(-1.0, std::min(1.0, c))) * 180.0 / M_PI;
}

/// A fresh, empty folder under the system temp directory.
inline std::string tempFolder(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("avatar-test-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

/// A uniformly random unit vector.
inline Eigen::Vector3d randomDirection(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d v(n(rng), n(rng), n(rng));
  return v.normalized();
}

}  // namespace avatar::test
