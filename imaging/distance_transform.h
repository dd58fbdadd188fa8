// Exact Euclidean distance transform of a binary mask on a voxel grid.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace avatar {

/// Squared distance (voxels^2, exact integers) from each voxel to the nearest voxel where
/// mask == 0; voxels with mask == 0 get 0. Beyond the box the mask is taken as continuing (no
/// zeros there), so a grain cut by the image edge is not thinned at the edge. A mask with no
/// zero gives a large value everywhere. Felzenszwalb & Huttenlocher's separable lower-envelope
/// algorithm, TBB-parallel over lines: OpenVDB's distance tools work on narrow bands of sparse
/// grids and are not exact, and neither Eigen nor CGAL has a grid transform.
std::vector<float> squaredDistanceTransform(const std::vector<uint8_t>& mask,
                                            const Eigen::Vector3i& dims);

/// Signed distance to the boundary of the set mask != 0 (voxel centres inside at -d + 0.5,
/// outside at +d - 0.5, so the boundary lies half-way between a voxel inside and one outside).
std::vector<float> signedDistanceOfMask(const std::vector<uint8_t>& mask,
                                        const Eigen::Vector3i& dims);

}  // namespace avatar
