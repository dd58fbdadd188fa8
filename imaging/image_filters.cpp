#include "avatar/imaging/image_filters.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace avatar {

void gaussianSmooth(Volume& volume, double sigma_vox) {
  if (!(sigma_vox > 0.0)) return;
  const int radius = std::max(1, int(std::ceil(3.0 * sigma_vox)));
  std::vector<float> kernel(std::size_t(2 * radius + 1));
  double sum = 0.0;
  for (int d = -radius; d <= radius; ++d)
    sum += kernel[std::size_t(d + radius)] =
        float(std::exp(-0.5 * d * d / (sigma_vox * sigma_vox)));
  for (float& w : kernel) w = float(w / sum);
  const Eigen::Vector3i n = volume.dims;
  const std::size_t stride[3] = {1, std::size_t(n.x()), std::size_t(n.x()) * std::size_t(n.y())};
  for (int axis = 0; axis < 3; ++axis) {
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    const int len = n[axis];
    tbb::parallel_for(0, n[a2], [&](int p2) {
      std::vector<float> line(static_cast<std::size_t>(len));
      for (int p1 = 0; p1 < n[a1]; ++p1) {
        const std::size_t base = std::size_t(p1) * stride[a1] + std::size_t(p2) * stride[a2];
        for (int t = 0; t < len; ++t)
          line[std::size_t(t)] = volume.values[base + std::size_t(t) * stride[axis]];
        for (int t = 0; t < len; ++t) {
          float acc = 0.f;
          for (int d = -radius; d <= radius; ++d)
            acc +=
                kernel[std::size_t(d + radius)] * line[std::size_t(std::clamp(t + d, 0, len - 1))];
          volume.values[base + std::size_t(t) * stride[axis]] = acc;
        }
      }
    });
  }
}

Volume gradientMagnitude(const Volume& volume) {
  Volume out(volume.dims, volume.voxelSize_m);
  const Eigen::Vector3i n = volume.dims;
  tbb::parallel_for(0, n.z(), [&](int k) {
    for (int j = 0; j < n.y(); ++j)
      for (int i = 0; i < n.x(); ++i) {
        const int c[3] = {i, j, k};
        double g2 = 0.0;
        for (int a = 0; a < 3; ++a) {
          int lo[3] = {i, j, k}, hi[3] = {i, j, k};
          lo[a] = std::max(0, c[a] - 1);
          hi[a] = std::min(n[a] - 1, c[a] + 1);
          if (hi[a] == lo[a]) continue;
          const double d = (volume.at(hi[0], hi[1], hi[2]) - volume.at(lo[0], lo[1], lo[2])) /
                           double(hi[a] - lo[a]);
          g2 += d * d;
        }
        out.at(i, j, k) = float(std::sqrt(g2));
      }
  });
  return out;
}

}  // namespace avatar
