// Grain separation: marker-controlled watershed of the distance transform of the grain phase.
#pragma once

#include "avatar/imaging/volume.h"

#include <cstdint>
#include <vector>

namespace avatar {

struct WatershedOptions {
  /// Two distance maxima stay separate grains only when the saddle between them lies deeper
  /// than max(minimumDynamic_vox, relativeDynamic * the lower maximum) below the lower one. An
  /// elongated grain's distance map is a ridge whose maxima differ by a fraction of a voxel, so
  /// it stays whole; two touching grains meet at a narrow neck, far below both maxima.
  double minimumDynamic_vox = 1.0;
  double relativeDynamic = 0.15;
  /// Then basins that share more faces than this fraction of the smaller one's faces on the void
  /// are merged: the halves of one grain share a cross-section, two touching grains a contact
  /// spot (two spheres of D = 20 touching: ~0.05; a grain split across its middle: ~0.3).
  double mergeInterfaceRatio = 0.25;
  /// Basins with fewer voxels (noise specks) are dropped to void.
  std::size_t minimumGrainVoxels = 27;
};

/// Labels 1..N (0 = void) for the voxels where mask != 0, from the squared distance transform
/// of the mask. Flooding in order of decreasing distance (counting sort on the exact integer
/// squared distances) with union-find merging of basins whose dynamic is below the rule above:
/// the markers are the h-maxima of the distance map, found while flooding. A voxel joins the
/// basin of its 6-neighbour with the largest distance (steepest ascent). Labels are numbered
/// in the order of their first voxel (x fastest): deterministic.
LabelField watershedGrains(const std::vector<uint8_t>& mask, const Eigen::Vector3i& dims,
                           const WatershedOptions& options = {});
/// The same from a squared distance transform of the mask already computed.
LabelField watershedGrains(const std::vector<uint8_t>& mask,
                           const std::vector<float>& squaredDistance, const Eigen::Vector3i& dims,
                           const WatershedOptions& options = {});

}  // namespace avatar
