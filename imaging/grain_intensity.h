// Each grain's own brightness. Real sands mix minerals of different X-ray attenuation (quartz,
// feldspar, mica, heavy minerals), so one grain intensity for the whole image puts the mid-grey
// surface of every grain that differs from it a blur sigma or so off its true surface.
#pragma once

#include "avatar/imaging/grain_level_set.h"
#include "avatar/imaging/volume.h"

#include <Eigen/Core>

#include <vector>

namespace avatar {

/// One grain's box in image voxels (inclusive corners).
struct GrainBox {
  Eigen::Vector3i lo = Eigen::Vector3i::Constant(1 << 30);
  Eigen::Vector3i hi = Eigen::Vector3i::Constant(-1);
};

/// The grain-phase intensity of each label 1..boxes.size() (index label - 1): the median of the
/// (denoised) image over the label's voxels at least max(2, 3 edge blur) voxels from the void
/// (squaredVoidDistance: the squared distance transform of the thresholded grain phase, voxel^2),
/// where the blurred edge is within 0.2 % of its plateau. phases.grainMean where fewer than 32
/// voxels are that deep or the median is not on the grain side of the void. TBB-parallel over
/// grains.
std::vector<float> grainIntensities(const Volume& image, const LabelField& labels,
                                    const std::vector<float>& squaredVoidDistance,
                                    const std::vector<GrainBox>& boxes, const PhaseModel& phases);

/// The edge blur (voxels) as estimateEdgeBlur_vox measures it, but each near-mid voxel's
/// gradient taken at its own grain's mid grey and divided by its own grain's contrast
/// (intensity: grainIntensities' output). A voxel belongs to grain g where it carries g's label,
/// or is void with g, and no other grain, among its 26 neighbours. One contrast for the image
/// mixes grains of different brightness: 500 grains with brightness in 60-100 % of the
/// contrast gave 0.87 voxel for 1.07. phases.edgeBlur_vox where fewer than 16 voxels qualify.
double estimateEdgeBlurOfGrains_vox(const Volume& image, const LabelField& labels,
                                    const std::vector<GrainBox>& boxes,
                                    const std::vector<float>& intensity, const PhaseModel& phases);

}  // namespace avatar
