#include "avatar/imaging/scan_to_avatars.h"
#include "avatar/imaging/synthetic_scan.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace avatar;

namespace {

ScanGeometry cube(int n) {
  ScanGeometry g;
  g.dims = Eigen::Vector3i(n, n, n);
  g.voxelSize_m = 1e-5;
  return g;
}

double equivalentRadius_vox(const ImagedGrain& g) {
  return std::cbrt(3.0 * g.grain.avatar->volume_vox3() / (4.0 * M_PI));
}

}  // namespace

TEST_CASE("the level-set evolution recovers a sphere's radius to 0.1 voxel (region- and edge-based)",
          "[imaging]") {
  const Eigen::Vector3d centre(16.23, 15.61, 16.48);
  for (GrainEvolution evolution : {GrainEvolution::RegionBased, GrainEvolution::GeodesicActiveContour})
    for (double noise : {0.0, 0.05}) {
      ScanOptions o;
      o.psfSigma_vox = 0.8;
      o.noiseFraction = noise;
      o.seed = 11;
      const Volume scan = renderScan({sphereObject(centre, 10.0)}, cube(33), o);
      ImagingOptions io;
      io.surface.evolution = evolution;
      const ImagingResult r = scanToAvatars(scan, io);
      REQUIRE(r.grains.size() == 1);
      INFO("geodesic " << (evolution == GrainEvolution::GeodesicActiveContour) << " noise " << noise
                       << " edge blur " << r.phases.edgeBlur_vox);
      CHECK(equivalentRadius_vox(r.grains[0]) == Approx(10.0).margin(0.1));
      CHECK((r.grains[0].grain.position_m / 1e-5 - centre).norm() < 0.05);
      CHECK(r.grains[0].shape.sphericity == Approx(1.0).margin(0.03));
    }
}

TEST_CASE("touching grains of different minerals keep their radii (the grain's own intensity)",
          "[imaging]") {
  // Two balls of radius 9 touching, the second at 60 % of the first's attenuation (feldspar or
  // a heavy mineral beside quartz). One grain intensity for the image puts the mid grey of the
  // ball it does not fit a blur sigma or so off its surface (Phi^-1(0.6 / 2) = -0.52 sigma for
  // the bright ball at the dim one's intensity; 0.97 sigma for the dim one at the bright one's).
  // Each grain's own interior median puts both back.
  std::vector<ScanObject> objects = {sphereObject(Eigen::Vector3d(15.2, 16.4, 16.1), 9.0),
                                     sphereObject(Eigen::Vector3d(33.2, 16.4, 16.1), 9.0)};
  objects[1].attenuation = 0.6;
  ScanGeometry geometry = cube(33);
  geometry.dims.x() = 49;
  ScanOptions o;
  o.psfSigma_vox = 0.7;
  o.noiseFraction = 0.02;
  const Volume scan = renderScan(objects, geometry, o);
  auto radii = [&](bool own) {
    ImagingOptions io;
    io.ownGrainIntensity = own;
    const ImagingResult r = scanToAvatars(scan, io);
    REQUIRE(r.grains.size() == 2);
    std::vector<ImagedGrain> g = r.grains;
    if (g[0].grain.position_m.x() > g[1].grain.position_m.x()) std::swap(g[0], g[1]);
    return std::make_pair(equivalentRadius_vox(g[0]), equivalentRadius_vox(g[1]));
  };
  const auto [brightOwn, dimOwn] = radii(true);
  const auto [brightGlobal, dimGlobal] = radii(false);
  INFO("own: " << brightOwn << " " << dimOwn << "; image's: " << brightGlobal << " " << dimGlobal);
  CHECK(brightOwn == Approx(9.0).margin(0.1));
  CHECK(dimOwn == Approx(9.0).margin(0.1));
  // The effect the test is about is there without the correction: one intensity for both puts
  // one ball's surface a quarter voxel or more off (which one depends on the mode Otsu's bright
  // class peaks at: here the dim ball's, and the bright ball grows).
  CHECK(std::max(std::abs(brightGlobal - 9.0), std::abs(dimGlobal - 9.0)) > 0.25);
  // The edge blur measured with each grain's own contrast is that of one mineral, to 3 %.
  std::vector<ScanObject> alike = objects;
  alike[1].attenuation = 1.0;
  const double blurMixed = scanToAvatars(scan).phases.edgeBlur_vox;
  const double blurAlike = scanToAvatars(renderScan(alike, geometry, o)).phases.edgeBlur_vox;
  CHECK(blurMixed == Approx(blurAlike).epsilon(0.03));
}

TEST_CASE("touching grains keep their own volumes: volume -> avatars -> volume -> avatars",
          "[imaging]") {
  AvatarOptions ao;
  ao.material.voxelSize_m = 1e-5;
  const AvatarPtr ell = makeEllipsoidAvatar(Eigen::Vector3d(11, 8, 7), ao);
  const AvatarPtr ball = makeSphereAvatar(17.0, ao);
  // Placed so that they touch: the ellipsoid's long axis towards the ball (11 + 8.5 = 19.5 apart).
  std::vector<PlacedGrain> truth = {
      {ell, Eigen::Vector3d(15.3e-5, 20.2e-5, 19.6e-5), Eigen::Quaterniond::Identity()},
      {ball, Eigen::Vector3d(34.8e-5, 20.2e-5, 19.6e-5), Eigen::Quaterniond::Identity()}};
  ScanGeometry geometry = cube(40);
  geometry.dims.x() = 52;
  ScanOptions o;
  o.psfSigma_vox = 0.7;
  o.noiseFraction = 0.02;
  const Volume first = renderScan(scanObjects(truth, geometry), geometry, o);
  const ImagingResult r1 = scanToAvatars(first);
  REQUIRE(r1.grains.size() == 2);
  std::vector<PlacedGrain> found;
  for (const auto& g : r1.grains) found.push_back(g.grain);
  // Sort by x to pair with the truth.
  if (found[0].position_m.x() > found[1].position_m.x()) std::swap(found[0], found[1]);
  for (int g = 0; g < 2; ++g) {
    INFO("grain " << g);
    CHECK(found[std::size_t(g)].avatar->volume_vox3() ==
          Approx(truth[std::size_t(g)].avatar->volume_vox3()).epsilon(0.02));
    CHECK((found[std::size_t(g)].position_m - truth[std::size_t(g)].position_m).norm() / 1e-5 <
          0.15);
  }
  const Volume second = renderScan(scanObjects(found, geometry), geometry, o);
  const ImagingResult r2 = scanToAvatars(second);
  REQUIRE(r2.grains.size() == 2);
  std::vector<PlacedGrain> again;
  for (const auto& g : r2.grains) again.push_back(g.grain);
  if (again[0].position_m.x() > again[1].position_m.x()) std::swap(again[0], again[1]);
  for (int g = 0; g < 2; ++g) {
    CHECK(again[std::size_t(g)].avatar->volume_vox3() ==
          Approx(found[std::size_t(g)].avatar->volume_vox3()).epsilon(0.02));
    CHECK((again[std::size_t(g)].position_m - found[std::size_t(g)].position_m).norm() / 1e-5 <
          0.15);
  }
  // A volume without grains.
  Volume empty(geometry.dims, 1e-5, 0.f);
  CHECK_THROWS_WITH(scanToAvatars(empty), Catch::Contains("constant"));
}
