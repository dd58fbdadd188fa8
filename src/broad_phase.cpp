#include "avatar/dem/broad_phase.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace avatar {

bool BroadPhase::needsRebuild(const std::vector<Body>& bodies, const PeriodicCell& cell) const {
  if (reference_.size() != bodies.size()) return true;
  double largest2 = 0.0;
  for (std::size_t i = 0; i < bodies.size(); ++i)
    largest2 = std::max(largest2, (bodies[i].position_m - reference_[i]).squaredNorm());
  // A deforming cell moves periodic images relative to each other by the change of its size.
  const double cellMove = cell.enabled ? (cell.size_m - referenceCell_).cwiseAbs().maxCoeff() : 0.0;
  return std::sqrt(largest2) + cellMove > 0.5 * skin_m_;
}

std::vector<CandidatePair> BroadPhase::build(const std::vector<Body>& bodies,
                                             const PeriodicCell& cell) {
  ++builds_;
  reference_.resize(bodies.size());
  for (std::size_t i = 0; i < bodies.size(); ++i) reference_[i] = bodies[i].position_m;
  referenceCell_ = cell.size_m;
  std::vector<CandidatePair> pairs;
  if (bodies.empty()) return pairs;

  double rMax = 0.0;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const Body& b : bodies) {
    rMax = std::max(rMax, b.avatar->boundingRadius_m());
    lo = lo.cwiseMin(b.position_m);
    hi = hi.cwiseMax(b.position_m);
  }
  const double reachMax = 2.0 * rMax + skin_m_;
  Eigen::Vector3i dims;
  Eigen::Vector3d origin = lo, cellSize;
  for (int a = 0; a < 3; ++a) {
    if (cell.enabled) {
      // A runtime error, not a bad argument: a servo-controlled cell shrinks below this during
      // a run (the diagnosis scores such a run as failed; invalid_argument there means a model
      // the simulator cannot run at all, and the whole candidate was skipped).
      if (cell.size_m[a] < 2.0 * reachMax)
        throw std::runtime_error("periodic cell: side " + std::to_string(a) + " = " +
                                 std::to_string(cell.size_m[a]) +
                                 " m is shorter than twice the largest grain reach (" +
                                 std::to_string(2 * reachMax) + " m); use a larger cell");
      origin[a] = 0.0;
      dims[a] = std::max(1, int(std::floor(cell.size_m[a] / reachMax)));
      cellSize[a] = cell.size_m[a] / dims[a];
    } else {
      dims[a] = std::max(1, std::min(1024, int(std::floor((hi[a] - lo[a]) / reachMax)) + 1));
      cellSize[a] = std::max(reachMax, (hi[a] - lo[a]) / dims[a] * (1.0 + 1e-12));
    }
  }
  auto cellOf = [&](const Eigen::Vector3d& p) {
    Eigen::Vector3i c;
    for (int a = 0; a < 3; ++a)
      c[a] = std::clamp(int(std::floor((p[a] - origin[a]) / cellSize[a])), 0, dims[a] - 1);
    return c;
  };
  const std::size_t cellCount = std::size_t(dims.x()) * dims.y() * dims.z();
  // Counting sort of bodies into cells (order within a cell is body order: deterministic).
  std::vector<uint32_t> start(cellCount + 1, 0), members(bodies.size());
  std::vector<uint32_t> cellIndex(bodies.size());
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const Eigen::Vector3i c = cellOf(bodies[i].position_m);
    cellIndex[i] = uint32_t((std::size_t(c.z()) * dims.y() + c.y()) * dims.x() + c.x());
    ++start[cellIndex[i] + 1];
  }
  for (std::size_t c = 0; c < cellCount; ++c) start[c + 1] += start[c];
  {
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < bodies.size(); ++i) members[fill[cellIndex[i]]++] = uint32_t(i);
  }
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const Eigen::Vector3i c = cellOf(bodies[i].position_m);
    const double ri = bodies[i].avatar->boundingRadius_m();
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          Eigen::Vector3i n(c.x() + dx, c.y() + dy, c.z() + dz);
          bool outside = false;
          for (int a = 0; a < 3; ++a) {
            if (cell.enabled)
              n[a] = (n[a] % dims[a] + dims[a]) % dims[a];
            else if (n[a] < 0 || n[a] >= dims[a])
              outside = true;
          }
          if (outside) continue;
          const std::size_t ci = (std::size_t(n.z()) * dims.y() + n.y()) * dims.x() + n.x();
          for (uint32_t m = start[ci]; m < start[ci + 1]; ++m) {
            const uint32_t j = members[m];
            if (j <= i) continue;
            Eigen::Vector3d d = bodies[i].position_m - bodies[j].position_m;
            CandidatePair p;
            p.a = uint32_t(i);
            p.b = j;
            if (cell.enabled)
              for (int a = 0; a < 3; ++a) {
                const double s = std::round(d[a] / cell.size_m[a]);
                p.image[a] = int8_t(s);
                d[a] -= s * cell.size_m[a];
              }
            const double reach = ri + bodies[j].avatar->boundingRadius_m() + skin_m_;
            if (d.squaredNorm() <= reach * reach) pairs.push_back(p);
          }
        }
  }
  std::sort(pairs.begin(), pairs.end());
  // Small periodic grids (fewer than 3 cells on an axis) visit a neighbour cell twice.
  pairs.erase(std::unique(pairs.begin(), pairs.end(),
                          [](const CandidatePair& x, const CandidatePair& y) {
                            return x.a == y.a && x.b == y.b;
                          }),
              pairs.end());
  return pairs;
}

}  // namespace avatar
