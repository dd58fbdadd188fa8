#include "avatar/imaging/distance_transform.h"
#include "avatar/imaging/otsu_threshold.h"
#include "avatar/imaging/synthetic_scan.h"
#include "avatar/imaging/watershed.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <set>

using namespace avatar;

TEST_CASE("Otsu separates a bimodal image between its modes", "[imaging]") {
  std::mt19937 rng(3);
  std::normal_distribution<float> dark(100.f, 10.f), bright(200.f, 10.f);
  std::vector<float> v;
  for (int s = 0; s < 30000; ++s) v.push_back(s % 3 == 0 ? bright(rng) : dark(rng));
  const TwoPhaseThreshold t = otsuThreshold(v);
  // Modes 10 sigma apart: within 1.5 sigma of the midpoint, so fewer than 1 % of samples fall on
  // the wrong side.
  CHECK(t.threshold > 135.f);
  CHECK(t.threshold < 165.f);
  int wrong = 0;
  for (int s = 0; s < 30000; ++s) wrong += (v[std::size_t(s)] > t.threshold) != (s % 3 == 0);
  CHECK(wrong < 300);
  CHECK(t.darkMean == Approx(100.0).margin(1.0));
  CHECK(t.brightMean == Approx(200.0).margin(1.0));
  CHECK_THROWS_WITH(otsuThreshold(std::vector<float>(10, 1.f)), Catch::Contains("constant"));
}

TEST_CASE("the distance transform is exact", "[imaging]") {
  const Eigen::Vector3i n(21, 17, 13);
  std::vector<uint8_t> mask(std::size_t(n.prod()), 1);
  const std::vector<Eigen::Vector3i> zeros = {{3, 4, 5}, {15, 2, 9}, {10, 14, 1}};
  auto at = [&](int i, int j, int k) {
    return std::size_t(i) +
           std::size_t(n.x()) * (std::size_t(j) + std::size_t(n.y()) * std::size_t(k));
  };
  for (const auto& z : zeros) mask[at(z.x(), z.y(), z.z())] = 0;
  const std::vector<float> d2 = squaredDistanceTransform(mask, n);
  int wrong = 0;
  for (int k = 0; k < n.z(); ++k)
    for (int j = 0; j < n.y(); ++j)
      for (int i = 0; i < n.x(); ++i) {
        int best = 1 << 30;
        for (const auto& z : zeros)
          best = std::min(best, (Eigen::Vector3i(i, j, k) - z).squaredNorm());
        wrong += d2[at(i, j, k)] != float(best);
      }
  CHECK(wrong == 0);
}

TEST_CASE("watershed splits touching spheres and keeps an elongated grain whole", "[imaging]") {
  ScanGeometry geometry;
  geometry.dims = Eigen::Vector3i(80, 40, 40);
  geometry.voxelSize_m = 1e-5;
  // Two spheres touching at a point, and an ellipsoid of aspect 2.5 beside them.
  const ScanObject a = sphereObject(Eigen::Vector3d(12.3, 19.6, 20.2), 9.0);
  const ScanObject b = sphereObject(Eigen::Vector3d(30.3, 19.6, 20.2), 9.0);
  ScanObject e;
  e.phi_vox = [](const Eigen::Vector3d& x) {
    const Eigen::Vector3d c(60.4, 20.1, 19.7), s(15.0, 6.0, 6.0);
    const double q = ((x - c).array() / s.array()).matrix().norm();
    return (q - 1.0) * 6.0;  // a lower bound of the distance (the smallest semi-axis)
  };
  e.bounds_vox = Eigen::AlignedBox3d(Eigen::Vector3d(45, 14, 13), Eigen::Vector3d(76, 27, 26));
  const Volume scan = renderScan({a, b, e}, geometry, ScanOptions{});
  std::vector<uint8_t> mask(scan.size());
  for (std::size_t s = 0; s < mask.size(); ++s) mask[s] = scan.values[s] > 0.5f;
  const LabelField labels = watershedGrains(mask, scan.dims);
  auto labelAt = [&](const Eigen::Vector3d& x) {
    return labels.labels[labels.linear(int(std::lround(x.x())), int(std::lround(x.y())),
                                       int(std::lround(x.z())))];
  };
  std::set<int32_t> all(labels.labels.begin(), labels.labels.end());
  all.erase(0);
  CHECK(all.size() == 3);
  CHECK(labelAt({12.3, 19.6, 20.2}) != labelAt({30.3, 19.6, 20.2}));
  CHECK(labelAt({48.0, 20.1, 19.7}) == labelAt({72.0, 20.1, 19.7}));
  // The split lies at the contact plane x = 21.3: every voxel of sphere a's half is a's.
  int misassigned = 0;
  for (std::size_t s = 0; s < mask.size(); ++s) {
    if (!mask[s]) continue;
    const int i = int(s % 80);
    if (i < 20 && labels.labels[s] != labelAt({12.3, 19.6, 20.2})) ++misassigned;
    if (i > 23 && i < 42 && labels.labels[s] != labelAt({30.3, 19.6, 20.2})) ++misassigned;
  }
  CHECK(misassigned == 0);
}
