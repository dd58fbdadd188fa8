#include "avatar/imaging/accuracy_trials.h"
#include "avatar/imaging/grain_tracking.h"
#include "avatar/imaging/scan_to_avatars.h"
#include "avatar/imaging/synthetic_scan.h"
#include "avatar/vdb/avatar_builders.h"

#include <catch2/catch.hpp>

using namespace avatar;

TEST_CASE("tracking one avatar onto its moved copy recovers the motion exactly", "[imaging]") {
  // Both level sets exact (the same avatar, placed twice): only the fit's own accuracy is left.
  AvatarOptions o;
  o.material.voxelSize_m = 1e-5;
  const AvatarPtr grain = makeEllipsoidAvatar(Eigen::Vector3d(11, 8, 6), o);
  const Eigen::AngleAxisd turn(3.0 * M_PI / 180.0, Eigen::Vector3d(1, 2, 3).normalized());
  const PlacedGrain before{grain, Eigen::Vector3d(2e-4, 3e-4, 4e-4),
                           Eigen::Quaterniond::Identity()};
  const PlacedGrain after{grain, before.position_m + Eigen::Vector3d(1.3e-5, -0.4e-5, 0.7e-5),
                          Eigen::Quaterniond(turn)};
  const GrainMotion m = trackGrain(before, after);
  CHECK(m.converged);
  CHECK((m.translation_m - (after.position_m - before.position_m)).norm() / 1e-5 < 1e-3);
  CHECK(Eigen::AngleAxisd(m.rotation.toRotationMatrix() * turn.toRotationMatrix().transpose())
                .angle() *
            180.0 / M_PI <
        1e-3);
}

// A few trials of the bench's sets (bench/imaging_bench runs hundreds): the means must already
// meet the targets (0.05 voxel, 0.2 degree, 0.4 degree).
TEST_CASE("grain kinematics from two scans: translation and rotation errors below target",
          "[imaging]") {
  double translation = 0.0, rotation = 0.0;
  const int trials = 4;
  for (int s = 0; s < trials; ++s) {
    const TrackingTrialResult r = trackingTrial(trialScan(20.0, 0.02, uint32_t(100 + s)));
    INFO("trial " << s << " translation " << r.translationError_vox << " vox, rotation "
                  << r.rotationError_deg << " deg");
    CHECK(r.converged);
    translation += r.translationError_vox / trials;
    rotation += r.rotationError_deg / trials;
  }
  CHECK(translation < 0.05);
  CHECK(rotation < 0.2);
  // A D = 40 grain, whose band search samples only every k-th of its ~27,000 candidate voxels
  // (0.021-0.026 degree at 2.5 % noise in the bench's 10-50 trials).
  double rotation40 = 0.0;
  for (int s = 0; s < 2; ++s) {
    const TrackingTrialResult r = trackingTrial(trialScan(40.0, 0.02, uint32_t(100 + s)));
    INFO("D = 40 trial " << s << ": translation " << r.translationError_vox << " vox, rotation "
                         << r.rotationError_deg << " deg");
    CHECK(r.converged);
    CHECK(r.translationError_vox < 0.02);
    rotation40 += r.rotationError_deg / 2;
  }
  CHECK(rotation40 < 0.1);
}

TEST_CASE("tracking between two images: the avatar only chooses the voxels", "[imaging]") {
  // The Images fit compares the two scans' own intensities; the old avatar only selects which
  // voxels of the old scan take part. So tracking with the segmented avatar and with the true
  // shape must give nearly the same rotation (the selections differ by the segmentation's
  // surface error, ~0.1 voxel), and both the true one (noise-free scans: what is left is the
  // interpolation of the new scan and the voxels' partial volume).
  AvatarOptions o;
  o.material.voxelSize_m = 1e-5;
  const AvatarPtr truth = makeEllipsoidAvatar(Eigen::Vector3d(10, 7.8, 6), o);
  const Eigen::Quaterniond q0(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()));
  const Eigen::AngleAxisd turn(3.0 * M_PI / 180.0, Eigen::Vector3d(2, 1, -1).normalized());
  const Eigen::Vector3d centre_vox(17.3, 16.8, 17.1), shift_vox(0.6, -1.1, 0.35);
  const PlacedGrain a{truth, centre_vox * 1e-5, q0};
  const PlacedGrain b{truth, (centre_vox + shift_vox) * 1e-5, Eigen::Quaterniond(turn) * q0};
  ScanGeometry geometry;
  geometry.dims = Eigen::Vector3i::Constant(35);
  geometry.voxelSize_m = 1e-5;
  ScanOptions scan;
  scan.psfSigma_vox = 0.7;
  ImagingOptions imaging;
  imaging.keepFilteredImage = true;
  const ImagingResult ra =
      scanToAvatars(renderScan(scanObjects({a}, geometry), geometry, scan), imaging);
  const ImagingResult rb =
      scanToAvatars(renderScan(scanObjects({b}, geometry), geometry, scan), imaging);
  REQUIRE(ra.grains.size() == 1);
  REQUIRE(rb.grains.size() == 1);
  const ImageLevelSet imageA{&ra.filtered, grainPhases(ra, ra.grains[0])};
  const ImageLevelSet imageB{&rb.filtered, grainPhases(rb, rb.grains[0])};
  auto rotationError_deg = [&](const GrainMotion& m) {
    return Eigen::AngleAxisd(m.rotation.toRotationMatrix() * turn.toRotationMatrix().transpose())
               .angle() *
           180.0 / M_PI;
  };
  const GrainMotion segmented =
      trackGrainBetweenImages(ra.grains[0].grain, imageA, rb.grains[0].grain, imageB);
  const GrainMotion trueShape = trackGrainBetweenImages(a, imageA, b, imageB);
  CHECK(segmented.converged);
  CHECK(trueShape.converged);
  const double apart_deg = Eigen::AngleAxisd(segmented.rotation.toRotationMatrix() *
                                             trueShape.rotation.toRotationMatrix().transpose())
                               .angle() *
                           180.0 / M_PI;
  INFO("segmented " << rotationError_deg(segmented) << " deg, true shape "
                    << rotationError_deg(trueShape) << " deg off, " << apart_deg << " apart");
  // Measured: 0.018 apart, 0.056 and 0.040 degree off (the Distance fit with the segmented
  // avatar: 0.064 on this pose; over 8 random poses of this grain the Images fit is 0.027 off).
  CHECK(apart_deg < 0.03);
  CHECK(rotationError_deg(segmented) < 0.1);
  CHECK(rotationError_deg(trueShape) < 0.1);
  // About the true centroid the translation is the true shift.
  CHECK((trueShape.translation_m / 1e-5 - shift_vox).norm() < 0.01);
}

TEST_CASE("contact normals from images: error below target for every contact type", "[imaging]") {
  // Each pair's two surfaces fitted on the neck's intensity (neck_fit.h). Measured on these
  // trials (D = 20, 2 % noise): all below 0.1 degree; over 40 trials at 5 % noise 0.11
  // (convex-convex), 0.08 (convex-flat), 0.25 (convex-concave). Before, from the two level sets
  // alone: 0.22-0.31, 0.26-0.31 and 0.48-0.54 over 1,000 trials.
  for (ContactType type :
       {ContactType::ConvexConvex, ContactType::ConvexFlat, ContactType::ConvexConcave}) {
    double mean = 0.0;
    const int trials = 3;
    for (int s = 0; s < trials; ++s) {
      const double e = contactNormalTrial(trialScan(20.0, 0.02, uint32_t(200 + s)), type);
      INFO(contactTypeName(type) << " trial " << s << ": " << e << " deg");
      CHECK(e < 1.0);
      mean += e / trials;
    }
    INFO(contactTypeName(type));
    CHECK(mean < 0.4);
  }
  double concave30 = 0.0;
  for (int s = 0; s < 3; ++s) {
    const double e =
        contactNormalTrial(trialScan(30.0, 0.02, uint32_t(200 + s)), ContactType::ConvexConcave);
    INFO("convex-concave D = 30 trial " << s << ": " << e << " deg");
    concave30 += e / 3;
  }
  CHECK(concave30 < 0.4);
}

TEST_CASE("a ball nested in a cup is split by its whole free surface", "[imaging]") {
  // Noise-free D = 20 trials where the ball had only 12-80 edge points facing the cup on the
  // contact's ring: fitted on those, its sphere came out a plane or of radius 10.7-11.8 for 10,
  // the split cut 11 % off the ball and the normal erred by 1.14 and 5.63 degrees. Fitted on its
  // free surface (contact_splits.cpp): 0.32 and 0.27 from the level sets; 0.002 and 0.011 from
  // the neck fit, which starts from these surfaces.
  for (uint32_t seed : {2003u, 2153u}) {
    const double e = contactNormalTrial(trialScan(20.0, 0.0, seed), ContactType::ConvexConcave);
    INFO("seed " << seed << ": " << e << " deg");
    CHECK(e < 0.1);
  }
}

TEST_CASE("pose Fisher information of a blurred sphere matches its closed form", "[imaging]") {
  // A sphere of radius R under a Gaussian blur sigma: the image is the edge profile k of the
  // signed distance, so F_xx = (1/n^2) sum (dI/dx)^2 = (1/n^2) int_S n_x^2 dA int k^2 ds
  // = (4 pi R^2 / 3) / (2 sqrt(pi) s n^2), with s^2 = sigma^2 + 1/12 (the partial-volume voxel
  // adds the variance of a unit cube projected on any direction); off-diagonal terms vanish, and
  // rotating a sphere changes nothing (its rotation block is zero).
  const double radius_vox = 10.0, voxel_m = 1e-5;
  AvatarOptions ao;
  ao.material.voxelSize_m = voxel_m;
  const PlacedGrain sphere{makeSphereAvatar(2 * radius_vox, ao),
                           Eigen::Vector3d(16.3, 15.8, 16.1) * voxel_m,
                           Eigen::Quaterniond::Identity()};
  ScanGeometry geometry;
  geometry.dims = Eigen::Vector3i(33, 33, 33);
  geometry.voxelSize_m = voxel_m;
  ScanOptions so;
  so.psfSigma_vox = 0.7;
  so.noiseFraction = 0.05;
  so.subdivisions = 4;
  const Eigen::Matrix<double, 6, 6> f = poseFisherInformation(sphere, geometry, so);
  const double s = std::sqrt(0.7 * 0.7 + 1.0 / 12.0);
  const double expected = 4 * M_PI * radius_vox * radius_vox / 3 / (2 * std::sqrt(M_PI) * s) /
                          (0.05 * 0.05);
  for (int a = 0; a < 3; ++a) {
    CHECK(f(a, a) == Approx(expected).epsilon(0.02));  // measured 0.9 % low
    for (int b = 0; b < 3; ++b)
      if (b != a) CHECK(std::abs(f(a, b)) < 0.01 * expected);
    // A rotation of 1 rad moves the surface by R: a rotation term of R^2 F_xx would be a shape
    // that shows its rotation as much as its position; a sphere's is (almost) none of it.
    CHECK(f(3 + a, 3 + a) < 2e-3 * radius_vox * radius_vox * expected);
  }
}
