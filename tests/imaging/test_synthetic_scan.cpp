#include "avatar/imaging/synthetic_scan.h"

#include "avatar/imaging/image_filters.h"
#include "avatar/vdb/avatar_builders.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <numeric>

using namespace avatar;

TEST_CASE("partial-volume rendering integrates to the exact volume", "[imaging]") {
  ScanGeometry geometry;
  geometry.dims = Eigen::Vector3i(32, 32, 32);
  geometry.voxelSize_m = 1e-5;
  const double r = 9.3;
  const Volume scan =
      renderScan({sphereObject(Eigen::Vector3d(15.37, 16.21, 15.74), r)}, geometry, ScanOptions{});
  const double sum = std::accumulate(scan.values.begin(), scan.values.end(), 0.0);
  // Three subdivision levels: cells of 1/8 voxel on the surface, their planar estimate's error
  // averages out; 2e-4 relative is ~0.7 voxel^3 of 3,370.
  CHECK(sum == Approx(4.0 / 3.0 * M_PI * r * r * r).epsilon(2e-4));
  // Blur conserves the total (the sphere is far from the faces) and the contrast scales it.
  ScanOptions blurred;
  blurred.psfSigma_vox = 1.0;
  blurred.grainIntensity = 3.f;
  blurred.voidIntensity = 1.f;
  const Volume b =
      renderScan({sphereObject(Eigen::Vector3d(15.37, 16.21, 15.74), r)}, geometry, blurred);
  const double excess = std::accumulate(b.values.begin(), b.values.end(), 0.0) - double(b.size());
  CHECK(excess / 2.0 == Approx(sum).epsilon(1e-5));
  // A darker mineral: the same coverage at its fraction of the contrast.
  ScanObject dim = sphereObject(Eigen::Vector3d(15.37, 16.21, 15.74), r);
  dim.attenuation = 0.55;
  const Volume d = renderScan({dim}, geometry, ScanOptions{});
  CHECK(std::accumulate(d.values.begin(), d.values.end(), 0.0) == Approx(0.55 * sum).epsilon(1e-6));
}

TEST_CASE("a placed avatar renders to its own volume and noise has the asked deviation",
          "[imaging]") {
  AvatarOptions o;
  o.material.voxelSize_m = 2e-5;  // the avatar's voxels are twice the scan's
  const AvatarPtr ellipsoid = makeEllipsoidAvatar(Eigen::Vector3d(6, 4, 3), o);
  PlacedGrain g{ellipsoid, Eigen::Vector3d(2.1e-4, 2.0e-4, 1.9e-4),
                Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()))};
  ScanGeometry geometry;
  geometry.dims = Eigen::Vector3i(40, 40, 40);
  geometry.voxelSize_m = 1e-5;
  const Volume scan = renderScan(scanObjects({g}, geometry), geometry, ScanOptions{});
  const double sum = std::accumulate(scan.values.begin(), scan.values.end(), 0.0);
  // 8 scan voxels per avatar voxel; the avatar (semi-axes of 3-6 of its voxels) is within ~0.03
  // avatar voxel of the ellipsoid: 1 % of its volume.
  CHECK(sum == Approx(4.0 / 3.0 * M_PI * 6 * 4 * 3 * 8.0).epsilon(0.01));
  // Each slab's own cached sampler renders exactly what the thread-safe per-sample phi does.
  std::vector<ScanObject> uncached = scanObjects({g}, geometry);
  REQUIRE(uncached[0].newSampler);
  uncached[0].newSampler = nullptr;
  CHECK(renderScan(uncached, geometry, ScanOptions{}).values == scan.values);

  Volume flat(Eigen::Vector3i(64, 64, 64), 1e-5, 0.f);
  addGaussianNoise(flat, 0.05, 7);
  double m = 0.0, m2 = 0.0;
  for (float v : flat.values) m += v, m2 += double(v) * v;
  m /= double(flat.size());
  const double sd = std::sqrt(m2 / double(flat.size()) - m * m);
  CHECK(std::abs(m) < 5 * 0.05 / std::sqrt(double(flat.size())));
  CHECK(sd == Approx(0.05).epsilon(0.01));  // 262,144 samples: the deviation is known to 0.2 %
}

TEST_CASE("the edge map of a linear ramp is its slope, and smoothing keeps the ramp", "[imaging]") {
  Volume ramp(Eigen::Vector3i(12, 10, 8), 1e-5);
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 12; ++i) ramp.at(i, j, k) = float(0.3 * i - 0.4 * j);
  const Volume g = gradientMagnitude(ramp);
  CHECK(g.at(5, 5, 4) ==
        Approx(0.5).epsilon(1e-5));  // |(0.3, -0.4, 0)|, exact for central differences
  CHECK(g.at(0, 0, 0) == Approx(0.5).epsilon(1e-5));  // one-sided at the faces, still exact
  Volume smooth = ramp;
  gaussianSmooth(smooth, 1.0);
  CHECK(smooth.at(6, 5, 4) ==
        Approx(ramp.at(6, 5, 4)).margin(1e-4));  // a symmetric kernel keeps linear fields
}
