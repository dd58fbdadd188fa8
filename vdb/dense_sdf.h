// A dense box of signed-distance values in voxel units: the staging form every avatar builder
// produces before compression, and the baseline that the sparse avatar field is measured against.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace avatar {

/// Dense scalar grid over the voxel index box [lo, lo + dims), x fastest.
/// Values are signed distances in voxel units, negative inside the grain.
struct DenseSdf {
  Eigen::Vector3i lo = Eigen::Vector3i::Zero();    ///< index of the first voxel
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();  ///< voxels along x, y, z
  std::vector<float> values;                       ///< dims.prod() values, x fastest

  DenseSdf() = default;
  DenseSdf(const Eigen::Vector3i& lo_, const Eigen::Vector3i& dims_, float fill)
      : lo(lo_), dims(dims_), values(static_cast<std::size_t>(dims_.prod()), fill) {}

  std::size_t linear(int i, int j, int k) const {
    return static_cast<std::size_t>(i - lo.x()) +
           static_cast<std::size_t>(dims.x()) *
               (static_cast<std::size_t>(j - lo.y()) +
                static_cast<std::size_t>(dims.y()) * static_cast<std::size_t>(k - lo.z()));
  }
  bool contains(int i, int j, int k) const {
    return i >= lo.x() && j >= lo.y() && k >= lo.z() && i < lo.x() + dims.x() &&
           j < lo.y() + dims.y() && k < lo.z() + dims.z();
  }
  float at(int i, int j, int k) const { return values[linear(i, j, k)]; }
  float& at(int i, int j, int k) { return values[linear(i, j, k)]; }
};

}  // namespace avatar
