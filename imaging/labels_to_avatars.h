// Avatars from a labelled voxel volume: one label = one grain (label 0 is void).
#pragma once

#include "avatar/dem/scene.h"
#include "avatar/vdb/avatar_builders.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace avatar {

struct LabelVolume {
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();  ///< voxels along x, y, z
  std::vector<int32_t> labels;                     ///< dims.prod() labels, x fastest
  double voxelSize_m = 0.0;
};

struct LabelledGrain {
  int32_t label = 0;
  PlacedGrain grain;  ///< position in metres from the volume's first voxel centre
};

/// One avatar per non-zero label, in its principal frame, placed where the label lies. The surface
/// is the 0.5 iso-surface of the label's indicator (OpenVDB volumeToMesh), so a voxelised sphere
/// of diameter D gives a grain of volume close to D's. options.material.voxelSize_m is replaced
/// by the volume's voxel size.
std::vector<LabelledGrain> avatarsFromLabels(const LabelVolume& volume, AvatarOptions options = {});

}  // namespace avatar
