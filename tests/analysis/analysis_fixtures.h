// Synthetic stations with known kinematics: grains on a jittered cubic lattice (a stand-in for a
// packing: Delaunay neighbourhoods of 12-16 grains), moved by a prescribed field.
#pragma once

#include "avatar/dem/analysis/station.h"
#include "avatar/dem/body.h"

#include <algorithm>
#include <functional>
#include <random>

namespace avatar::test {

/// n^3 grains of spacing `d_m` (jitter 0.15 d) with random orientations, ids shuffled (from
/// 1000) so that id order is not lattice order.
inline Station latticeStation(int n, double d_m, std::mt19937& rng) {
  std::uniform_real_distribution<double> jitter(-0.15 * d_m, 0.15 * d_m);
  Station s;
  std::vector<int64_t> ids(static_cast<std::size_t>(n) * n * n);
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = 1000 + static_cast<int64_t>(i);
  std::shuffle(ids.begin(), ids.end(), rng);
  std::size_t next = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        GrainPose g;
        g.id = ids[next++];
        g.centroid_m =
            d_m * Eigen::Vector3d(i, j, k) + Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng));
        g.orientation = randomOrientation(rng);
        s.grains.push_back(g);
      }
  sortById(s.grains, "lattice");
  return s;
}

/// Each grain moved by u(x) and turned by the rotation vector w(x) (world frame).
inline Station moved(const Station& s,
                     const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& u,
                     const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& w) {
  Station out = s;
  for (GrainPose& g : out.grains) {
    const Eigen::Vector3d rv = w(g.centroid_m);
    const double angle = rv.norm();
    if (angle > 0)
      g.orientation =
          (Eigen::Quaterniond(Eigen::AngleAxisd(angle, rv / angle)) * g.orientation).normalized();
    g.centroid_m += u(g.centroid_m);
  }
  return out;
}

}  // namespace avatar::test
