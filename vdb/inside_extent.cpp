#include "avatar/vdb/inside_extent.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace avatar {
namespace {

/// Below this a lower bound counts as possibly inside: the sampler computes in float.
constexpr double kRounding_vox = 1e-4;
/// Boxes whose objective is within a tolerance of the best found so far are not refined, and the
/// result is raised by it (still a bound). The radius's is coarser: every surface cell of a round
/// grain comes within a few hundredths of its largest radius, and refining them all to 1/32
/// voxel took 0.35 s on a D = 40 sphere (at 1/8: 0.14 s); the box, whose faces few cells
/// approach, does the fine cull.
constexpr double kAxisTolerance_vox = 1.0 / 32.0;
constexpr double kRadiusTolerance_vox = 1.0 / 8.0;

/// The sampler's values (SparseSdf::value, real or extrapolated) over a box of indices.
struct ValueBox {
  Eigen::Vector3i lo, dims;
  std::vector<float> values;
  float at(int i, int j, int k) const {
    return values[(std::size_t(k - lo.z()) * dims.y() + std::size_t(j - lo.y())) * dims.x() +
                  std::size_t(i - lo.x())];
  }
};

/// The sampler on one half-cell (half of a voxel cell along each axis: there its 3 x 3 x 3
/// stencil is fixed). In the cell's coordinates u in [0, 1]^3 it reads
///   phi(u) = T(u) + sum_a 0.5 u_a (u_a - 1) B_a(u),
/// T the trilinear blend of the cell's corners, B_a the bilinear blend across the other two axes
/// of the axis's second differences (stencil_sampler.h).
struct HalfCell {
  Eigen::Vector3i cell;    ///< the cell's low corner, index coordinates
  Eigen::Vector3d u0;      ///< the half's low corner in u: 0 or 0.5 per axis
  double corner[2][2][2];  ///< T's corners [x][y][z]
  double second[3][2][2];  ///< x: [y][z], y: [x][z], z: [x][y], as the sampler blends them
};

double bilinear(const double g[2][2], double s, double t) {
  const double g0 = g[0][0] + s * (g[1][0] - g[0][0]);
  const double g1 = g[0][1] + s * (g[1][1] - g[0][1]);
  return g0 + t * (g1 - g0);
}

double trilinear(const double c[2][2][2], const Eigen::Vector3d& u) {
  double y[2][2];
  for (int j = 0; j < 2; ++j)
    for (int k = 0; k < 2; ++k) y[j][k] = c[0][j][k] + u.x() * (c[1][j][k] - c[0][j][k]);
  return bilinear(y, u.y(), u.z());
}

/// A lower bound of phi over the sub-box [a, a + size]^3 (cell coordinates) of a half-cell.
/// Multilinear blends take their extremes at the box's corners; u (u - 1) is least nearest
/// u = 1/2 and never positive, so each curvature term is at least 0.5 min(u (u - 1)) max(B, 0).
double lowerBound(const HalfCell& h, const Eigen::Vector3d& a, double size) {
  double least = std::numeric_limits<double>::infinity();
  double largestSecond[3] = {-1e30, -1e30, -1e30};
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d u(a.x() + size * (corner & 1), a.y() + size * (corner >> 1 & 1),
                            a.z() + size * (corner >> 2 & 1));
    least = std::min(least, trilinear(h.corner, u));
    largestSecond[0] = std::max(largestSecond[0], bilinear(h.second[0], u.y(), u.z()));
    largestSecond[1] = std::max(largestSecond[1], bilinear(h.second[1], u.x(), u.z()));
    largestSecond[2] = std::max(largestSecond[2], bilinear(h.second[2], u.x(), u.y()));
  }
  for (int axis = 0; axis < 3; ++axis) {
    const double nearestHalf = std::clamp(0.5, a[axis], a[axis] + size);
    least += 0.5 * nearestHalf * (nearestHalf - 1.0) * std::max(largestSecond[axis], 0.0);
  }
  return least;
}

/// Whether phi < 0 over the whole half-cell: an upper bound below zero. Such a half-cell holds no
/// extreme of the inside (the inside's extremes lie on its boundary, where phi = 0), so the search
/// leaves it out: the grain's interior is most of the candidates otherwise.
bool whollyInside(const HalfCell& h) {
  double most = -std::numeric_limits<double>::infinity();
  double leastSecond[3] = {1e30, 1e30, 1e30};
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d u =
        h.u0 + 0.5 * Eigen::Vector3d(corner & 1, corner >> 1 & 1, corner >> 2 & 1);
    most = std::max(most, trilinear(h.corner, u));
    leastSecond[0] = std::min(leastSecond[0], bilinear(h.second[0], u.y(), u.z()));
    leastSecond[1] = std::min(leastSecond[1], bilinear(h.second[1], u.x(), u.z()));
    leastSecond[2] = std::min(leastSecond[2], bilinear(h.second[2], u.x(), u.y()));
  }
  // 0.5 u (u - 1) B <= 0.125 |B| where B < 0 (u (u - 1) >= -1/4), <= 0 otherwise.
  for (double b : leastSecond) most += 0.125 * std::max(-b, 0.0);
  return most < -kRounding_vox;
}

HalfCell halfCellAt(const ValueBox& v, const Eigen::Vector3i& cell, const Eigen::Vector3i& half) {
  HalfCell h;
  h.cell = cell;
  h.u0 = half.cast<double>() * 0.5;
  const int i = cell.x(), j = cell.y(), k = cell.z();
  for (int x = 0; x < 2; ++x)
    for (int y = 0; y < 2; ++y)
      for (int z = 0; z < 2; ++z) h.corner[x][y][z] = v.at(i + x, j + y, k + z);
  // The quadratic's middle value: the cell's low corner on the low half, its high one above.
  const int ic = i + half.x(), jc = j + half.y(), kc = k + half.z();
  for (int p = 0; p < 2; ++p)
    for (int q = 0; q < 2; ++q) {
      h.second[0][p][q] =
          v.at(ic + 1, j + p, k + q) - 2.0 * v.at(ic, j + p, k + q) + v.at(ic - 1, j + p, k + q);
      h.second[1][p][q] =
          v.at(i + p, jc + 1, k + q) - 2.0 * v.at(i + p, jc, k + q) + v.at(i + p, jc - 1, k + q);
      h.second[2][p][q] =
          v.at(i + p, j + q, kc + 1) - 2.0 * v.at(i + p, j + q, kc) + v.at(i + p, j + q, kc - 1);
    }
  return h;
}

/// The largest of `objective` (of a box in index coordinates: lo, hi) over the sub-boxes that may
/// read inside, refined to kInsideExtentResolution_vox: branch and bound, farthest first.
template <class Objective>
void refine(const HalfCell& h, const Eigen::Vector3d& a, double size, const Objective& objective,
            double tolerance, double& best) {
  const Eigen::Vector3d lo = h.cell.cast<double>() + a;
  if (objective(lo, lo + Eigen::Vector3d::Constant(size)) <= best + tolerance) return;
  if (lowerBound(h, a, size) >= kRounding_vox) return;
  if (size <= kInsideExtentResolution_vox) {
    best = objective(lo, lo + Eigen::Vector3d::Constant(size));
    return;
  }
  const double half = 0.5 * size;
  std::pair<double, int> order[8];
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d sub = lo + half * Eigen::Vector3d(c & 1, c >> 1 & 1, c >> 2 & 1);
    order[c] = {objective(sub, sub + Eigen::Vector3d::Constant(half)), c};
  }
  std::sort(order, order + 8, [](const auto& x, const auto& y) { return x.first > y.first; });
  for (const auto& [value, c] : order)
    refine(h, a + half * Eigen::Vector3d(c & 1, c >> 1 & 1, c >> 2 & 1), half, objective, tolerance,
           best);
}

template <class Objective>
double largestOver(const std::vector<HalfCell>& candidates, const Objective& objective,
                   double tolerance) {
  std::vector<std::pair<double, std::size_t>> order(candidates.size());
  for (std::size_t n = 0; n < candidates.size(); ++n) {
    const Eigen::Vector3d lo = candidates[n].cell.cast<double>() + candidates[n].u0;
    order[n] = {objective(lo, lo + Eigen::Vector3d::Constant(0.5)), n};
  }
  std::sort(order.begin(), order.end(),
            [](const auto& x, const auto& y) { return x.first > y.first; });
  double best = -std::numeric_limits<double>::infinity();
  for (const auto& [value, n] : order) {
    if (value <= best + tolerance) break;
    refine(candidates[n], candidates[n].u0, 0.5, objective, tolerance, best);
  }
  return best + tolerance;
}

}  // namespace

InsideExtent insideExtentOf(const SparseSdf& field, const Eigen::Vector3f& centre) {
  // Cells with a corner in the table; the quadratic reads one value beyond each side.
  ValueBox v;
  v.lo = field.loIndex() - Eigen::Vector3i::Constant(2);
  v.dims = field.voxelDims() + Eigen::Vector3i::Constant(4);
  v.values.resize(std::size_t(v.dims.prod()));
  std::size_t n = 0;
  for (int k = 0; k < v.dims.z(); ++k)
    for (int j = 0; j < v.dims.y(); ++j)
      for (int i = 0; i < v.dims.x(); ++i)
        field.value(v.lo.x() + i, v.lo.y() + j, v.lo.z() + k, v.values[n++]);
  // Per voxel, each axis's second difference (the sampler's curvature terms blend those at the
  // cell's 8 corners, over both halves): a bound per cell screens out the cells far outside and
  // wholly inside before the half-cells are built.
  std::vector<float> second[3];
  for (auto& d : second) d.assign(v.values.size(), 0.f);
  const std::size_t stride[3] = {1, std::size_t(v.dims.x()), std::size_t(v.dims.x()) * v.dims.y()};
  for (int k = 1; k + 1 < v.dims.z(); ++k)
    for (int j = 1; j + 1 < v.dims.y(); ++j)
      for (int i = 1; i + 1 < v.dims.x(); ++i) {
        const std::size_t at = (std::size_t(k) * v.dims.y() + j) * v.dims.x() + i;
        for (int a = 0; a < 3; ++a)
          second[a][at] = v.values[at + stride[a]] - 2.f * v.values[at] + v.values[at - stride[a]];
      }
  std::vector<HalfCell> candidates;
  for (int k = 1; k + 2 < v.dims.z(); ++k)
    for (int j = 1; j + 2 < v.dims.y(); ++j)
      for (int i = 1; i + 2 < v.dims.x(); ++i) {
        double least = 1e30, most = -1e30, secondMost[3] = {-1e30, -1e30, -1e30},
               secondLeast[3] = {1e30, 1e30, 1e30};
        for (int c = 0; c < 8; ++c) {
          const std::size_t at =
              (std::size_t(k + (c >> 2 & 1)) * v.dims.y() + j + (c >> 1 & 1)) * v.dims.x() + i +
              (c & 1);
          least = std::min(least, double(v.values[at]));
          most = std::max(most, double(v.values[at]));
          for (int a = 0; a < 3; ++a) {
            secondMost[a] = std::max(secondMost[a], double(second[a][at]));
            secondLeast[a] = std::min(secondLeast[a], double(second[a][at]));
          }
        }
        for (int a = 0; a < 3; ++a) {
          least -= 0.125 * std::max(secondMost[a], 0.0);
          most += 0.125 * std::max(-secondLeast[a], 0.0);
        }
        if (least >= kRounding_vox || most < -kRounding_vox) continue;
        for (int half = 0; half < 8; ++half) {
          const HalfCell h = halfCellAt(v, v.lo + Eigen::Vector3i(i, j, k),
                                        Eigen::Vector3i(half & 1, half >> 1 & 1, half >> 2 & 1));
          if (lowerBound(h, h.u0, 0.5) < kRounding_vox && !whollyInside(h)) candidates.push_back(h);
        }
      }
  if (candidates.empty())
    throw std::invalid_argument("insideExtentOf: the level set has no inside");
  InsideExtent out;
  for (int axis = 0; axis < 3; ++axis) {
    out.hi[axis] = float(largestOver(
        candidates, [axis](const Eigen::Vector3d&, const Eigen::Vector3d& hi) { return hi[axis]; },
        kAxisTolerance_vox));
    out.lo[axis] = float(-largestOver(
        candidates, [axis](const Eigen::Vector3d& lo, const Eigen::Vector3d&) { return -lo[axis]; },
        kAxisTolerance_vox));
  }
  const Eigen::Vector3d c = centre.cast<double>();
  out.radius_vox = float(largestOver(
      candidates,
      [&c](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
        return (lo - c).cwiseAbs().cwiseMax((hi - c).cwiseAbs()).norm();
      },
      kRadiusTolerance_vox));
  // float rounding of the bounds must not cut the inside: widen by one float step.
  for (int axis = 0; axis < 3; ++axis) {
    out.lo[axis] = std::nextafter(out.lo[axis], -1e30f);
    out.hi[axis] = std::nextafter(out.hi[axis], 1e30f);
  }
  out.radius_vox = std::nextafter(out.radius_vox, 1e30f);
  return out;
}

}  // namespace avatar
