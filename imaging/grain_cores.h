// A grain's core: a few large inscribed balls from the distance map of the grain phase, a compact
// stand-in for its shape away from its contacts. Touching grains are split along the power
// (radical) surface of their cores.
#pragma once

#include "avatar/imaging/volume.h"

#include <Eigen/Core>

#include <vector>

namespace avatar {

struct CoreBall {
  Eigen::Vector3f centre_vox = Eigen::Vector3f::Zero();  ///< image voxel coordinates
  float radius_vox = 0.f;
};

/// Per label (index label - 1): balls centred at voxels whose distance to the void is at least
/// coreFraction of the label's largest, chosen greedily from the largest so that no chosen
/// centre lies within half the radius of a larger chosen ball and no chosen ball lies (within
/// 1.5 voxels) inside a larger one. squaredDistance: the squared
/// distance transform of the grain phase (voxels^2), on the labels' voxels.
std::vector<std::vector<CoreBall>> grainCores(const LabelField& labels, const std::vector<float>& squaredDistance,
                                              double coreFraction = 0.7);

/// Moves each ball to the sphere fitted (least squares) to the grain's sub-voxel surface points
/// near it: voxels of the grain or the void within 1.5 voxels of the ball's surface and within a
/// quarter of the contrast of the mid level, projected
/// onto the mid-grey surface by one Newton step, and at least 3 voxels from any other grain (the
/// contacts are what the balls are for). A voxel centre is up to 0.87 voxel from the true
/// centre, which tilts a split plane by ~1.4 degrees at D = 20; the fit removes that where the
/// ball touches the surface widely (rounded grains). The fit is kept only with at least 60
/// points, a move under a voxel and a radius within 1.5 voxels of the first.
void refineCoreBalls(std::vector<std::vector<CoreBall>>& cores, const Volume& image, const LabelField& labels,
                     float midIntensity, float contrast);

}  // namespace avatar
