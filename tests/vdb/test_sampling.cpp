#include "avatar/vdb/avatar_builders.h"

#include "../test_helpers.h"

#include <catch2/catch.hpp>

using namespace avatar;

// The accuracy targets for a D = 23 sphere, points with -1 <= d <= 0:
// phi mean error <= 0.02 voxel, normal mean <= 0.1 degree, max <= 0.5 degree.
TEST_CASE("phi and normal of a D = 23 sphere match the exact distance", "[vdb]") {
  const AvatarPtr a = makeSphereAvatar(23.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> depth(-1.0, 0.0);
  double phiSum = 0.0, angSum = 0.0, angMax = 0.0;
  int flagged = 0;
  const int n = 20000;
  for (int s = 0; s < n; ++s) {
    const Eigen::Vector3d u = test::randomDirection(rng);
    const double d = depth(rng);
    const Eigen::Vector3d p = (11.5 + d) * u;  // the sphere is centred at the frame origin
    const PhiGrad g = a->sampleFrame(float(p.x()), float(p.y()), float(p.z()));
    flagged += g.outsideBand;
    phiSum += std::abs(g.phi - d);
    const double ang = test::angleDeg(Eigen::Vector3d(g.grad[0], g.grad[1], g.grad[2]), u);
    angSum += ang;
    angMax = std::max(angMax, ang);
  }
  // Within 2.06 voxels of the band edge a sample may use extrapolated values (and says so):
  // accuracy is asserted over all samples, flagged or not.
  CHECK(flagged < n / 20);
  CHECK(phiSum / n <= 0.02);
  CHECK(angSum / n <= 0.1);
  CHECK(angMax <= 0.5);
}

TEST_CASE("samples beyond the band are flagged, not returned as depths", "[vdb]") {
  const AvatarPtr a = makeSphereAvatar(23.0);
  CHECK(a->sampleFrame(0.f, 0.f, 0.f).outsideBand);        // 11.5 voxels deep
  CHECK(a->sampleFrame(0.f, 0.f, 0.f).phi < 0.f);
  CHECK(a->sampleFrame(20.f, 0.f, 0.f).outsideBand);       // 8.5 voxels outside
  CHECK(a->sampleFrame(20.f, 0.f, 0.f).phi > 0.f);
  CHECK(a->sampleFrame(100.f, 3.f, -50.f).outsideBand);    // off the grid
  CHECK_FALSE(a->sampleFrame(11.f, 0.f, 0.f).outsideBand); // half a voxel deep
}

TEST_CASE("the gradient is continuous across cell faces", "[vdb]") {
  const AvatarPtr a = makeSphereAvatar(23.0);
  // Step across the face x = 8 between two cells, at a point near the surface.
  const float y = 7.3f, z = 3.1f;
  const PhiGrad left = a->sampleFrame(8.f - 1e-4f, y, z), right = a->sampleFrame(8.f + 1e-4f, y, z);
  for (int c = 0; c < 3; ++c) CHECK(std::abs(left.grad[c] - right.grad[c]) < 1e-3f);
}
