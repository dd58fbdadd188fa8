#include "avatar/imaging/grain_intensity.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace avatar {

std::vector<float> grainIntensities(const Volume& image, const LabelField& labels,
                                    const std::vector<float>& squaredVoidDistance,
                                    const std::vector<GrainBox>& boxes, const PhaseModel& phases) {
  const double depth = std::max(2.0, 3.0 * phases.edgeBlur_vox);
  const float depth2 = float(depth * depth);
  std::vector<float> out(boxes.size(), phases.grainMean);
  tbb::parallel_for(std::size_t(0), boxes.size(), [&](std::size_t g) {
    const int32_t label = int32_t(g) + 1;
    const GrainBox& b = boxes[g];
    std::vector<float> deep;
    for (int k = b.lo.z(); k <= b.hi.z(); ++k)
      for (int j = b.lo.y(); j <= b.hi.y(); ++j)
        for (int i = b.lo.x(); i <= b.hi.x(); ++i) {
          const std::size_t s = labels.linear(i, j, k);
          if (labels.labels[s] == label && squaredVoidDistance[s] >= depth2) deep.push_back(image.values[s]);
        }
    if (deep.size() < 32) return;
    const auto middle = deep.begin() + std::ptrdiff_t(deep.size() / 2);
    std::nth_element(deep.begin(), middle, deep.end());
    // A median on the void's side of it is no grain phase of its own: keep the image's.
    if ((*middle - phases.voidMean) * (phases.grainMean - phases.voidMean) > 0.f) out[g] = *middle;
  });
  return out;
}

double estimateEdgeBlurOfGrains_vox(const Volume& image, const LabelField& labels,
                                    const std::vector<GrainBox>& boxes,
                                    const std::vector<float>& intensity, const PhaseModel& phases) {
  const Eigen::Vector3i n = image.dims;
  std::vector<std::vector<float>> perGrain(boxes.size());
  tbb::parallel_for(std::size_t(0), boxes.size(), [&](std::size_t g) {
    const int32_t label = int32_t(g) + 1;
    const PhaseModel grain = phases.withGrainMean(intensity[g]);
    const float contrast = std::abs(grain.grainMean - grain.voidMean);
    if (!(contrast > 0.f)) return;
    const float mid = grain.threshold();
    // The box grown by two voxels (a dim grain's mid grey lies outside its thresholded region),
    // interior voxels only (central differences).
    const Eigen::Vector3i lo = (boxes[g].lo.array() - 2).max(1).matrix();
    const Eigen::Vector3i hi = (boxes[g].hi.array() + 2).min(n.array() - 2).matrix();
    for (int k = lo.z(); k <= hi.z(); ++k)
      for (int j = lo.y(); j <= hi.y(); ++j)
        for (int i = lo.x(); i <= hi.x(); ++i) {
          if (std::abs(image.at(i, j, k) - mid) >= 0.1f * contrast) continue;
          const int32_t own = labels.labels[labels.linear(i, j, k)];
          if (own != label) {
            if (own != 0) continue;
            bool mine = false, theirs = false;
            for (int c = -1; c <= 1; ++c)
              for (int b = -1; b <= 1; ++b)
                for (int a = -1; a <= 1; ++a) {
                  const int32_t l = labels.labels[labels.linear(i + a, j + b, k + c)];
                  mine |= l == label;
                  theirs |= l != 0 && l != label;
                }
            if (!mine || theirs) continue;
          }
          perGrain[g].push_back(std::sqrt(image.centralGradient2(i, j, k)) / contrast);
        }
  });
  std::vector<float> steepness;
  for (const std::vector<float>& v : perGrain) steepness.insert(steepness.end(), v.begin(), v.end());
  const double sigma = edgeBlurFromSteepness_vox(std::move(steepness));
  return sigma > 0.0 ? sigma : phases.edgeBlur_vox;
}

}  // namespace avatar
