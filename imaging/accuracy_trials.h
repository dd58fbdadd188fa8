// Synthetic trials with known truth, shared by the tests (a few trials) and bench/imaging_bench
// (the full sets): each renders XRCT images, runs the imaging pipeline and compares with the
// truth it rendered.
#pragma once

#include "avatar/dem/scene.h"
#include "avatar/imaging/grain_tracking.h"
#include "avatar/imaging/synthetic_scan.h"

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace avatar {

struct TrialScan {
  double diameter_vox = 20.0;
  double noiseFraction = 0.0;  ///< of the grain-void contrast
  double psfSigma_vox = 0.7;
  uint32_t seed = 1;
};

/// A trial of the tests' and the bench's sets: its diameter, noise and seed, the blur left at
/// its default.
inline TrialScan trialScan(double diameter_vox, double noiseFraction, uint32_t seed) {
  TrialScan t;
  t.diameter_vox = diameter_vox;
  t.noiseFraction = noiseFraction;
  t.seed = seed;
  return t;
}

struct TrackingTrialResult {
  double translationError_vox = 0.0;
  double rotationError_deg = 0.0;
  double trackingTime_ms = 0.0;  ///< trackGrainBetweenImages alone (segmentation excluded)
  bool converged = false;
};

/// One irregular grain of sand-like proportions (semi-axes 1 : 0.78 : 0.6 with random bumps)
/// scanned at two stations: moved by up to 2 voxels and rotated by up to 5
/// degrees about a random axis in between; both scans segmented, the grain tracked.
TrackingTrialResult trackingTrial(const TrialScan& scan, const TrackingOptions& options = {});

/// The Cramer-Rao lower bound of tracking for the grain and pose of trackingTrial(scan): the
/// mean error norms that no unbiased estimator beats when the grain's true shape is known and
/// one scan with the trial's blur and white noise gives its pose (needs noise > 0; they scale
/// with it). Comparing two noisy scans doubles the pose covariance (x sqrt 2 on the errors); not
/// knowing the shape can only add to that. What the tracking errors are measured against.
struct TrackingBound {
  double translation_vox = 0.0, rotation_deg = 0.0;                ///< one scan
  double twoScanTranslation_vox = 0.0, twoScanRotation_deg = 0.0;  ///< two scans
};
TrackingBound trackingBound(const TrialScan& scan);

/// Fisher information of a grain's pose (translation in scan voxels, then rotation in radians
/// about its position, applied on the left) from one scan of `options`' blur and white noise
/// (noiseFraction > 0): F = J^T J / noise^2, J the derivatives of the noise-free voxel
/// intensities. Any unbiased pose estimate has covariance >= F^-1 (Cramer-Rao).
Eigen::Matrix<double, 6, 6> poseFisherInformation(const PlacedGrain& grain,
                                                  const ScanGeometry& geometry,
                                                  const ScanOptions& options);

enum class ContactType { ConvexConvex, ConvexFlat, ConvexConcave };
std::string contactTypeName(ContactType type);

/// Two touching grains in a random orientation: two spheres of the diameter (convex-convex), a
/// sphere on a plate (convex-flat), or a sphere in a spherical dimple of twice its radius
/// in a larger ball (convex-concave). Returns the angle (degrees) between the contact normal found
/// from the segmented level sets and the true one.
double contactNormalTrial(const TrialScan& scan, ContactType type);

struct SegmentationScore {
  std::size_t truthGrains = 0, foundGrains = 0, matched = 0;
  double matchedFraction = 0.0;    ///< truth grains matched one to one
  double volumeErrorMedian = 0.0;  ///< median |V_found - V_true| / V_true over matched grains
  double surfaceRms_vox = 0.0;     ///< RMS of the true level set at the found surface nodes
};

/// Compares a segmentation with the grains it was rendered from (both in the same frame, metres;
/// truth from ScanGeometry::origin_m-shifted positions). A truth grain and a found one match when
/// each is the other's nearest within a quarter of the truth's equivalent diameter and their
/// volumes agree within 20 %.
SegmentationScore scoreSegmentation(const std::vector<PlacedGrain>& truth,
                                    const std::vector<PlacedGrain>& found, double scanVoxel_m);

}  // namespace avatar
