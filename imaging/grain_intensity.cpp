#include "avatar/imaging/grain_intensity.h"

#include <tbb/parallel_for.h>

#include <algorithm>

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

}  // namespace avatar
