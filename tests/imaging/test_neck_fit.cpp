#include "avatar/imaging/image_contacts.h"
#include "avatar/imaging/neck_fit.h"
#include "avatar/imaging/scan_to_avatars.h"
#include "avatar/imaging/synthetic_scan.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace avatar;

namespace {

LocalSurface sphere(const Eigen::Vector3d& centre, double radius, double orientation = 1.0) {
  LocalSurface s;
  s.point = centre;
  s.radius = radius;
  s.orientation = orientation;
  return s;
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
}

}  // namespace

TEST_CASE("closest approach of two local surfaces: spheres, a ball in a cup, a ball on a plane",
          "[imaging]") {
  // Two balls of radius 3, centres 7 apart along x: gap 1, midway at x = 3.5, normal +x.
  auto c = closestApproach(sphere({0, 0, 0}, 3), sphere({7, 0, 0}, 3), Eigen::Vector3d::Zero());
  REQUIRE(c);
  CHECK(c->gap_vox == Approx(1.0));
  CHECK((c->point_vox - Eigen::Vector3d(3.5, 0, 0)).norm() < 1e-12);
  CHECK((c->normal - Eigen::Vector3d::UnitX()).norm() < 1e-12);
  // A ball of radius 5 centred 4 below the centre of a cup of radius 10: it nears the cup's wall
  // at the bottom, z = -9 against -10; the ball's outward normal there is -z.
  const LocalSurface ball = sphere({0, 0, -4}, 5), cup = sphere({0, 0, 0}, 10, -1.0);
  c = closestApproach(ball, cup, Eigen::Vector3d::Zero());
  REQUIRE(c);
  CHECK(c->gap_vox == Approx(1.0));
  CHECK((c->point_vox - Eigen::Vector3d(0, 0, -9.5)).norm() < 1e-12);
  CHECK((c->normal + Eigen::Vector3d::UnitZ()).norm() < 1e-12);
  // The same pair the other way round: the cup's outward normal points to its centre, +z.
  c = closestApproach(cup, ball, Eigen::Vector3d::Zero());
  REQUIRE(c);
  CHECK(c->gap_vox == Approx(1.0));
  CHECK((c->normal - Eigen::Vector3d::UnitZ()).norm() < 1e-12);
  // A ball of radius 3 centred 4 above the plane z = 0 (outward normal +z).
  LocalSurface plane;
  plane.sphere = false;
  plane.normal = Eigen::Vector3d::UnitZ();
  c = closestApproach(sphere({1, 2, 4}, 3), plane, Eigen::Vector3d::Zero());
  REQUIRE(c);
  CHECK(c->gap_vox == Approx(1.0));
  CHECK((c->point_vox - Eigen::Vector3d(1, 2, 0.5)).norm() < 1e-12);
  CHECK((c->normal + Eigen::Vector3d::UnitZ()).norm() < 1e-12);
  // Two cups have no closest approach.
  CHECK_FALSE(closestApproach(cup, cup, Eigen::Vector3d::Zero()));
}

TEST_CASE("the neck fit recovers two touching spheres' surfaces from a blurred scan", "[imaging]") {
  // Two balls of radius 8 touching at a point on a tilted axis, off the voxel grid, blurred
  // (sigma 0.7) without noise. The blur fills their gap over the whole neck; fitted on the
  // neck's intensity (neck_fit.h) the centres come back within 0.05 voxel (measured: 0.01-0.03,
  // the curvature's sigma^2 / R shift of a blurred sphere is in the radius) and the contact
  // normal within 0.05 degree.
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 0.35, -0.2).normalized();
  const Eigen::Vector3d ca(14.37, 17.81, 18.52), cb = ca + 16.0 * axis;
  ScanGeometry geometry;
  geometry.dims = Eigen::Vector3i(48, 36, 36);
  geometry.voxelSize_m = 1e-5;
  ScanOptions scan;
  scan.psfSigma_vox = 0.7;
  const ImagingResult r =
      scanToAvatars(renderScan({sphereObject(ca, 8.0), sphereObject(cb, 8.0)}, geometry, scan));
  REQUIRE(r.grains.size() == 2);
  REQUIRE(r.splits.size() == 1);
  const ContactSplit& split = r.splits[0];
  REQUIRE(split.neckFitted);
  REQUIRE(split.neckFirst.sphere);
  REQUIRE(split.neckSecond.sphere);
  // Which fitted sphere is which ball: the nearer centre.
  const bool firstIsA = (split.neckFirst.point - ca).norm() < (split.neckFirst.point - cb).norm();
  const Eigen::Vector3d trueFirst = firstIsA ? ca : cb, trueSecond = firstIsA ? cb : ca;
  INFO("centres off by " << (split.neckFirst.point - trueFirst).norm() << " and "
                         << (split.neckSecond.point - trueSecond).norm() << " voxel");
  CHECK((split.neckFirst.point - trueFirst).norm() < 0.05);
  CHECK((split.neckSecond.point - trueSecond).norm() < 0.05);
  // The contact the scan's consumers get (imagedContacts) is the fitted one: normal along the
  // axis, point at the true contact within a tenth of a voxel.
  const std::vector<ImageContact> contacts = imagedContacts(r);
  REQUIRE(contacts.size() == 1);
  const Eigen::Vector3d truthNormal = firstIsA ? axis : Eigen::Vector3d(-axis);
  INFO("normal off by " << angle_deg(contacts[0].normal, truthNormal) << " degree");
  CHECK(angle_deg(contacts[0].normal, truthNormal) < 0.05);
  CHECK((contacts[0].centroid_m / geometry.voxelSize_m - (ca + 8.0 * axis)).norm() < 0.1);
  CHECK(std::abs(contacts[0].minProximity_vox) < 0.1);
}
