#include "avatar/imaging/distance_transform.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>

namespace avatar {

namespace {

constexpr float kFar = 1e20f;

// 1-D squared distance transform of f (Felzenszwalb & Huttenlocher 2012), in place. Only
// finite sites enter the lower envelope (far values would swamp the float arithmetic).
void transformLine(std::vector<float>& f, std::vector<float>& d, std::vector<int>& v,
                   std::vector<float>& z) {
  const int n = int(f.size());
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[std::size_t(q)] >= kFar) continue;
    const float fq = f[std::size_t(q)] + float(q) * float(q);
    float s = -std::numeric_limits<float>::infinity();
    while (k >= 0) {
      const int p = v[std::size_t(k)];
      s = (fq - (f[std::size_t(p)] + float(p) * float(p))) / (2.f * float(q - p));
      if (s <= z[std::size_t(k)])
        --k;
      else
        break;
    }
    if (k < 0) s = -std::numeric_limits<float>::infinity();
    ++k;
    v[std::size_t(k)] = q;
    z[std::size_t(k)] = s;
    z[std::size_t(k) + 1] = std::numeric_limits<float>::infinity();
  }
  if (k < 0) return;  // no site on this line: it stays far
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[std::size_t(j) + 1] < float(q)) ++j;
    const float dq = float(q - v[std::size_t(j)]);
    d[std::size_t(q)] = dq * dq + f[std::size_t(v[std::size_t(j)])];
  }
  for (int q = 0; q < n; ++q) f[std::size_t(q)] = d[std::size_t(q)];
}

}  // namespace

std::vector<float> squaredDistanceTransform(const std::vector<uint8_t>& mask,
                                            const Eigen::Vector3i& n) {
  std::vector<float> out(mask.size());
  for (std::size_t s = 0; s < mask.size(); ++s) out[s] = mask[s] ? kFar : 0.f;
  const std::size_t stride[3] = {1, std::size_t(n.x()), std::size_t(n.x()) * std::size_t(n.y())};
  for (int axis = 0; axis < 3; ++axis) {
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    const int len = n[axis];
    tbb::parallel_for(0, n[a2], [&](int p2) {
      std::vector<float> f(static_cast<std::size_t>(len)), d(static_cast<std::size_t>(len)),
          z(static_cast<std::size_t>(len) + 1);
      std::vector<int> v(static_cast<std::size_t>(len));
      for (int p1 = 0; p1 < n[a1]; ++p1) {
        const std::size_t base = std::size_t(p1) * stride[a1] + std::size_t(p2) * stride[a2];
        for (int t = 0; t < len; ++t) f[std::size_t(t)] = out[base + std::size_t(t) * stride[axis]];
        transformLine(f, d, v, z);
        for (int t = 0; t < len; ++t) out[base + std::size_t(t) * stride[axis]] = f[std::size_t(t)];
      }
    });
  }
  return out;
}

std::vector<float> signedDistanceOfMask(const std::vector<uint8_t>& mask,
                                        const Eigen::Vector3i& dims) {
  std::vector<uint8_t> outside(mask.size());
  for (std::size_t s = 0; s < mask.size(); ++s) outside[s] = mask[s] ? 0 : 1;
  const std::vector<float> in2 = squaredDistanceTransform(mask, dims);
  const std::vector<float> out2 = squaredDistanceTransform(outside, dims);
  std::vector<float> phi(mask.size());
  for (std::size_t s = 0; s < mask.size(); ++s)
    phi[s] = mask[s] ? 0.5f - std::sqrt(in2[s]) : std::sqrt(out2[s]) - 0.5f;
  return phi;
}

}  // namespace avatar
