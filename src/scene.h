// Grains placed in the world: an avatar (shared shape) plus position and orientation, and the
// export of a whole scene as one .vdb for inspection in VDB tools.
#pragma once

#include "avatar/vdb/avatar.h"

#include <openvdb/openvdb.h>

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace avatar {

/// world (m) = position_m + orientation * (frame point in voxels * avatar voxel size).
struct PlacedGrain {
  AvatarPtr avatar;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

/// phi of one placed grain at a world point, metres (positive outside). Far from the grain the
/// value is only a lower bound.
double phiWorld_m(const PlacedGrain& grain, const Eigen::Vector3d& world_m);

/// The union of all grains as one level-set FloatGrid in scene voxels of sceneVoxel_m (metadata
/// voxel_size_m says the size): each voxel holds the smallest phi of the grains near it.
openvdb::FloatGrid::Ptr sceneToGrid(const std::vector<PlacedGrain>& grains, double sceneVoxel_m);

/// Writes the scene grid (atomically).
void writeSceneVdb(const std::string& path, const std::vector<PlacedGrain>& grains,
                   double sceneVoxel_m);

}  // namespace avatar
