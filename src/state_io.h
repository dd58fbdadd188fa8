// Initial states as text, so that runs (and comparisons with other codes) start from identical
// input. One grain per line: avatar id, position x y z (m), orientation quaternion w x y z
// (avatar frame -> world). An optional first line `cell LX LY LZ` (m) makes the box periodic.
// Lines starting with '#' are comments.
#pragma once

#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

namespace avatar {

struct GrainPlacement {
  std::string avatarId;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

struct GrainState {
  std::optional<Eigen::Vector3d> periodicCell_m;
  std::vector<GrainPlacement> grains;
};

/// Throws std::runtime_error "<path>:<line>: <what>" for a malformed line, a non-finite number,
/// a non-positive cell side or a zero quaternion.
GrainState readGrainState(const std::string& path);
/// Writes atomically, with 17 significant digits (a read gives back the same doubles).
void writeGrainState(const std::string& path, const GrainState& state);

}  // namespace avatar
