#include "avatar/imaging/watershed.h"

#include "avatar/imaging/distance_transform.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>

namespace avatar {

namespace {

struct Basins {
  std::vector<int32_t> parent;
  std::vector<float> peak_vox;
  int32_t add(float peak) {
    parent.push_back(int32_t(parent.size()));
    peak_vox.push_back(peak);
    return int32_t(parent.size()) - 1;
  }
  int32_t find(int32_t b) {
    while (parent[std::size_t(b)] != b) {
      parent[std::size_t(b)] = parent[std::size_t(parent[std::size_t(b)])];
      b = parent[std::size_t(b)];
    }
    return b;
  }
};

// Two parts of one grain meet over a broad interface; two grains touch over a small contact
// area. Merges basins whose shared faces exceed `ratio` times the smaller one's faces on the
// void, repeatedly (counts of merged basins add up) until none does.
void mergeBroadInterfaces(const std::vector<uint8_t>& mask, const Eigen::Vector3i& n,
                          const std::vector<int32_t>& basin, Basins& basins, double ratio) {
  if (!(ratio > 0.0)) return;
  const long long nx = n.x(), ny = n.y(), nz = n.z(), nxy = nx * ny;
  for (int pass = 0; pass < 8; ++pass) {
    std::vector<std::size_t> boundary(basins.parent.size(), 0);
    std::map<std::pair<int32_t, int32_t>, std::size_t> interface;
    for (long long k = 0; k < nz; ++k)
      for (long long j = 0; j < ny; ++j)
        for (long long i = 0; i < nx; ++i) {
          const std::size_t s = std::size_t(i + nx * j + nxy * k);
          if (basin[s] < 0) continue;
          const int32_t r = basins.find(basin[s]);
          const bool inside[6] = {i > 0, i + 1 < nx, j > 0, j + 1 < ny, k > 0, k + 1 < nz};
          const long long step[6] = {-1, 1, -nx, nx, -nxy, nxy};
          for (int f = 0; f < 6; ++f) {
            if (!inside[f]) continue;
            const std::size_t t = std::size_t((long long)(s) + step[f]);
            if (!mask[t]) {
              ++boundary[std::size_t(r)];
            } else if ((f & 1) && basin[t] >= 0) {
              const int32_t q = basins.find(basin[t]);
              if (q != r) ++interface[{
                  std::min(r, q), std::max(r, q)}];
            }
          }
        }
    bool merged = false;
    for (const auto& [pair, faces] : interface) {
      const std::size_t smaller =
          std::min(boundary[std::size_t(pair.first)], boundary[std::size_t(pair.second)]);
      if (double(faces) <= ratio * double(smaller)) continue;
      const int32_t a = basins.find(pair.first), b = basins.find(pair.second);
      if (a == b) continue;
      // The deeper basin absorbs the other (its peak stays the basin's peak).
      if (basins.peak_vox[std::size_t(a)] >= basins.peak_vox[std::size_t(b)])
        basins.parent[std::size_t(b)] = a;
      else
        basins.parent[std::size_t(a)] = b;
      merged = true;
    }
    if (!merged) return;
  }
}

}  // namespace

LabelField watershedGrains(const std::vector<uint8_t>& mask, const Eigen::Vector3i& n,
                           const WatershedOptions& options) {
  return watershedGrains(mask, squaredDistanceTransform(mask, n), n, options);
}

LabelField watershedGrains(const std::vector<uint8_t>& mask, const std::vector<float>& d2,
                           const Eigen::Vector3i& n, const WatershedOptions& options) {
  // Counting sort of the foreground by squared distance, largest first.
  uint32_t maxKey = 0;
  for (std::size_t s = 0; s < mask.size(); ++s)
    if (mask[s]) maxKey = std::max(maxKey, uint32_t(std::lround(std::min(d2[s], 4e9f))));
  std::vector<std::size_t> start(std::size_t(maxKey) + 2, 0);
  for (std::size_t s = 0; s < mask.size(); ++s)
    if (mask[s]) ++start[std::size_t(maxKey - uint32_t(std::lround(d2[s]))) + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  // 32-bit voxel indices: half the memory of the largest array here (a Hostun-size scan has
  // 8.4e8 voxels).
  if (mask.size() > std::size_t(std::numeric_limits<uint32_t>::max()))
    throw std::invalid_argument("watershed: more than 4.29e9 voxels; split the volume into blocks");
  std::vector<uint32_t> order(start.back());
  for (std::size_t s = 0; s < mask.size(); ++s)
    if (mask[s]) order[start[std::size_t(maxKey - uint32_t(std::lround(d2[s])))]++] = uint32_t(s);
  start = {};

  const long long nx = n.x(), nxy = nx * n.y();
  // Basin ids live in the output's label array, renumbered in place at the end.
  LabelField out;
  out.dims = n;
  out.labels.assign(mask.size(), -1);
  std::vector<int32_t>& basin = out.labels;
  Basins basins;
  for (const std::size_t s : order) {
    const long long i = (long long)(s) % nx, j = ((long long)(s) / nx) % n.y(),
                    k = (long long)(s) / nxy;
    const long long neighbours[6] = {
        i > 0 ? (long long)s - 1 : -1,   i + 1 < nx ? (long long)s + 1 : -1,
        j > 0 ? (long long)s - nx : -1,  j + 1 < n.y() ? (long long)s + nx : -1,
        k > 0 ? (long long)s - nxy : -1, k + 1 < n.z() ? (long long)s + nxy : -1};
    const float level = std::sqrt(d2[s]);
    int32_t steepest = -1;
    float steepestD2 = -1.f;
    int32_t roots[6];
    int rootCount = 0;
    for (long long t : neighbours) {
      if (t < 0 || basin[std::size_t(t)] < 0) continue;
      const int32_t r = basins.find(basin[std::size_t(t)]);
      if (d2[std::size_t(t)] > steepestD2) {
        steepestD2 = d2[std::size_t(t)];
        steepest = r;
      }
      if (std::find(roots, roots + rootCount, r) == roots + rootCount) roots[rootCount++] = r;
    }
    if (rootCount == 0) {
      basin[s] = basins.add(level);
      continue;
    }
    // This voxel is a saddle between the basins it touches: merge the shallow ones.
    auto deeper = [&](int32_t a, int32_t b) {
      return basins.peak_vox[std::size_t(a)] > basins.peak_vox[std::size_t(b)] ||
             (basins.peak_vox[std::size_t(a)] == basins.peak_vox[std::size_t(b)] && a < b);
    };
    for (int r = 1; r < rootCount; ++r)  // insertion sort: at most 6 roots
      for (int q = r; q > 0 && deeper(roots[q], roots[q - 1]); --q)
        std::swap(roots[q], roots[q - 1]);
    for (int r = 1; r < rootCount; ++r) {
      const float lower = basins.peak_vox[std::size_t(roots[r])];
      const double h = std::max(options.minimumDynamic_vox, options.relativeDynamic * lower);
      if (lower - level < h) basins.parent[std::size_t(roots[r])] = basins.find(roots[0]);
    }
    basin[s] = basins.find(steepest);
  }
  mergeBroadInterfaces(mask, n, basin, basins, options.mergeInterfaceRatio);
  order = {};
  // Compact numbering in order of first voxel; small basins become void.
  std::vector<std::size_t> size(basins.parent.size(), 0);
  for (std::size_t s = 0; s < mask.size(); ++s)
    if (basin[s] >= 0) ++size[std::size_t(basins.find(basin[s]))];
  std::vector<int32_t> label(basins.parent.size(), -1);
  int32_t next = 0;
  for (std::size_t s = 0; s < mask.size(); ++s) {
    if (basin[s] < 0) {
      basin[s] = 0;
      continue;
    }
    const int32_t r = basins.find(basin[s]);
    if (size[std::size_t(r)] < options.minimumGrainVoxels) {
      basin[s] = 0;
      continue;
    }
    if (label[std::size_t(r)] < 0) label[std::size_t(r)] = ++next;
    basin[s] = label[std::size_t(r)];
  }
  return out;
}

}  // namespace avatar
