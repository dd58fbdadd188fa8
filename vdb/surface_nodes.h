// Surface nodes: points on the zero level set, evenly spread at a chosen spacing.
#pragma once

#include "avatar/vdb/sparse_sdf.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace avatar {

/// Nodes on phi = 0 in the avatar frame (voxels), no two closer than spacing_vox and none of the
/// surface farther than about spacing_vox from a node: dense area-weighted candidates on the
/// OpenVDB mesh of the zero level set (tools::volumeToMesh), projected onto phi = 0 by Newton
/// steps, then thinned by greedy Poisson-disk selection in a seeded random order.
std::vector<Eigen::Vector3f> seedSurfaceNodes(const SparseSdf& field,
                                              const Eigen::Vector3f& originIndex,
                                              float spacing_vox, uint32_t seed);

}  // namespace avatar
