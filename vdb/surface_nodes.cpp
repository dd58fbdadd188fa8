#include "avatar/vdb/surface_nodes.h"

#include "avatar/vdb/float_grid.h"
#include "avatar/vdb/level_set_mesh.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <unordered_map>

namespace avatar {

namespace {

struct Triangle {
  Eigen::Vector3f a, b, c;
};

/// Moves p onto phi = 0 along the gradient (phi is a distance, so one step is nearly exact).
/// Returns false where the field gives no reliable direction (a ridge, or beyond the band).
bool projectToSurface(const SparseSdf& field, const Eigen::Vector3f& originIndex, Eigen::Vector3f& p) {
  for (int it = 0; it < 6; ++it) {
    const Eigen::Vector3f q = p + originIndex;
    const PhiGrad s = field.sample(q.x(), q.y(), q.z());
    const Eigen::Vector3f g(s.grad[0], s.grad[1], s.grad[2]);
    const float gn = g.norm();
    if (s.outsideBand || gn < 0.5f || std::abs(s.phi) > 1.f) return false;
    if (std::abs(s.phi) < 1e-4f) return true;
    p -= (s.phi / gn) * (g / gn);
  }
  return false;
}

}  // namespace

std::vector<Eigen::Vector3f> seedSurfaceNodes(const SparseSdf& field,
                                              const Eigen::Vector3f& originIndex,
                                              float spacing_vox, uint32_t seed) {
  if (!(spacing_vox > 0.f)) throw std::invalid_argument("node spacing must be positive (voxels)");
  const TriangleMesh mesh = zeroLevelSetMesh(*toFloatGrid(field, originIndex));
  std::vector<Triangle> triangles;
  auto v = [&](int i) { return mesh.vertices[std::size_t(i)].cast<float>().eval(); };
  for (const auto& t : mesh.triangles) triangles.push_back({v(t[0]), v(t[1]), v(t[2])});
  if (triangles.empty()) throw std::runtime_error("the level set has no zero crossing to seed nodes on");
  std::vector<double> cumulativeArea(triangles.size());
  double area = 0.0;
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const Triangle& tr = triangles[t];
    area += 0.5 * double((tr.b - tr.a).cross(tr.c - tr.a).norm());
    cumulativeArea[t] = area;
  }
  // Enough candidates that the greedy selection saturates the surface.
  const std::size_t candidates =
      std::max<std::size_t>(4000, static_cast<std::size_t>(40.0 * area / (spacing_vox * spacing_vox)));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const float cell = spacing_vox;
  std::unordered_map<int64_t, std::vector<Eigen::Vector3f>> hash;
  auto key = [&](int x, int y, int z) {
    return (int64_t(x) & 0x1FFFFF) | ((int64_t(y) & 0x1FFFFF) << 21) | ((int64_t(z) & 0x1FFFFF) << 42);
  };
  std::vector<Eigen::Vector3f> nodes;
  const float s2 = spacing_vox * spacing_vox;
  for (std::size_t c = 0; c < candidates; ++c) {
    const double pick = uni(rng) * area;
    const std::size_t t = std::min<std::size_t>(
        triangles.size() - 1,
        std::size_t(std::lower_bound(cumulativeArea.begin(), cumulativeArea.end(), pick) -
                    cumulativeArea.begin()));
    double r1 = uni(rng), r2 = uni(rng);
    if (r1 + r2 > 1.0) { r1 = 1.0 - r1; r2 = 1.0 - r2; }
    const Triangle& tr = triangles[t];
    Eigen::Vector3f p = tr.a + float(r1) * (tr.b - tr.a) + float(r2) * (tr.c - tr.a);
    if (!projectToSurface(field, originIndex, p)) continue;
    const int cx = int(std::floor(p.x() / cell)), cy = int(std::floor(p.y() / cell)),
              cz = int(std::floor(p.z() / cell));
    bool free = true;
    for (int dz = -1; dz <= 1 && free; ++dz)
      for (int dy = -1; dy <= 1 && free; ++dy)
        for (int dx = -1; dx <= 1 && free; ++dx) {
          auto it = hash.find(key(cx + dx, cy + dy, cz + dz));
          if (it == hash.end()) continue;
          for (const Eigen::Vector3f& q : it->second)
            if ((q - p).squaredNorm() < s2) { free = false; break; }
        }
    if (!free) continue;
    hash[key(cx, cy, cz)].push_back(p);
    nodes.push_back(p);
  }
  // Morton (Z-curve) order on a 2-voxel lattice: consecutive nodes are neighbours, so the
  // sampler's cache and the memory system see them as one coherent walk over the surface.
  auto morton = [](const Eigen::Vector3f& p) {
    uint64_t code = 0;
    const uint32_t c[3] = {uint32_t(int(std::floor(p.x() / 2.f)) + 512), uint32_t(int(std::floor(p.y() / 2.f)) + 512),
                           uint32_t(int(std::floor(p.z() / 2.f)) + 512)};
    for (int bit = 0; bit < 10; ++bit)
      for (int a = 0; a < 3; ++a) code |= uint64_t((c[a] >> bit) & 1u) << (3 * bit + a);
    return code;
  };
  std::vector<std::pair<uint64_t, std::size_t>> order(nodes.size());
  for (std::size_t n = 0; n < nodes.size(); ++n) order[n] = {morton(nodes[n]), n};
  std::sort(order.begin(), order.end());  // ties broken by the original index: deterministic
  std::vector<Eigen::Vector3f> sorted;
  sorted.reserve(nodes.size());
  for (const auto& o : order) sorted.push_back(nodes[o.second]);
  return sorted;
}

}  // namespace avatar
