// Conversions between the avatar's compact field and OpenVDB FloatGrids, the exchange form that
// OpenVDB tools (meshing, rendering, vdb_print) understand.
#pragma once

#include "avatar/vdb/dense_sdf.h"
#include "avatar/vdb/sparse_sdf.h"

#include <openvdb/openvdb.h>

#include <Eigen/Core>

namespace avatar {

/// Initialises OpenVDB once (thread-safe, idempotent).
void ensureOpenVdbInitialized();

/// A level-set FloatGrid in voxel units whose world space is the avatar frame:
/// world = index - originIndex. Stored voxels are active, the rest sign-filled tiles.
openvdb::FloatGrid::Ptr toFloatGrid(const SparseSdf& field, const Eigen::Vector3f& originIndex);

/// Samples a FloatGrid (values in voxel units, index space) densely over its active bounding box
/// grown by padding_vox; inactive values keep their sign (background or -background).
DenseSdf denseFromFloatGrid(const openvdb::FloatGrid& grid, int padding_vox);

/// A dense box as a level-set FloatGrid in index space (unit voxels, the box's own indices):
/// every voxel of the box active, background `background_vox` outside.
openvdb::FloatGrid::Ptr floatGridFromDense(const DenseSdf& dense, float background_vox);

}  // namespace avatar
