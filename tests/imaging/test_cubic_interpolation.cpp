#include "avatar/imaging/cubic_interpolation.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace avatar;

namespace {
// A volume of n^3 voxels sampled from f at the voxel centres.
template <class F>
Volume sampled(int n, const F& f) {
  Volume v(Eigen::Vector3i::Constant(n), 1e-5);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) v.at(i, j, k) = float(f(Eigen::Vector3d(i, j, k)));
  return v;
}
}  // namespace

TEST_CASE("cubic B-spline interpolation is exact at voxels and for cubics", "[imaging]") {
  constexpr int n = 40;
  // A cubic (scaled to order 1 over the box): B-spline interpolation reproduces it between the
  // voxels, away from the mirrored ends (their influence falls as 0.27 per voxel).
  auto cubic = [](const Eigen::Vector3d& x) {
    const Eigen::Vector3d u = (x - Eigen::Vector3d::Constant(20.0)) / 10.0;
    return 0.5 + 0.3 * u.x() * u.x() * u.y() - 0.2 * u.z() * u.z() * u.z() +
           0.1 * u.x() * u.y() * u.z() + 0.05 * u.y();
  };
  const Volume image = sampled(n, cubic);
  const Volume c =
      bSplineCoefficients(image, Eigen::Vector3i::Zero(), Eigen::Vector3i::Constant(n - 1));
  REQUIRE(c.dims == image.dims);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(14.0, 26.0);
  double worstValue = 0.0, worstGradient = 0.0, worstVoxel = 0.0, worstCatmullRom = 0.0;
  for (int s = 0; s < 500; ++s) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    Eigen::Vector3d g;
    const double value = bSplineAt(c, p, g);
    worstValue = std::max(worstValue, std::abs(value - cubic(p)));
    // The gradient against central differences of the cubic itself.
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d e = 1e-4 * Eigen::Vector3d::Unit(a);
      worstGradient =
          std::max(worstGradient, std::abs(g[a] - (cubic(p + e) - cubic(p - e)) / 2e-4));
    }
    const Eigen::Vector3d voxel = p.array().round();
    worstVoxel = std::max(
        worstVoxel, std::abs(bSplineAt(c, voxel, g) -
                             double(image.at(int(voxel.x()), int(voxel.y()), int(voxel.z())))));
    worstCatmullRom = std::max(worstCatmullRom, std::abs(catmullRom(image, p, g) - cubic(p)));
  }
  CHECK(worstValue < 2e-6);  // float voxels: 6e-8 relative, and the ends' 0.27^14
  CHECK(worstGradient < 2e-5);
  CHECK(worstVoxel < 2e-6);
  CHECK(worstCatmullRom > 1e-5);  // Catmull-Rom is exact for quadratics only: the test can tell
}

TEST_CASE("Catmull-Rom interpolation is exact for quadratics, with its gradient", "[imaging]") {
  auto quadratic = [](const Eigen::Vector3d& x) {
    const Eigen::Vector3d u = (x - Eigen::Vector3d::Constant(8.0)) / 8.0;
    return 0.4 + 0.3 * u.x() * u.y() - 0.2 * u.z() * u.z() + 0.1 * u.x();
  };
  const Volume image = sampled(16, quadratic);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(2.0, 13.0);
  for (int s = 0; s < 200; ++s) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    Eigen::Vector3d g;
    REQUIRE(catmullRom(image, p, g) == Approx(quadratic(p)).margin(1e-6));
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d e = 1e-4 * Eigen::Vector3d::Unit(a);
      REQUIRE(g[a] == Approx((quadratic(p + e) - quadratic(p - e)) / 2e-4).margin(1e-5));
    }
  }
}
