// Grain kinematics between two load stations: the rigid motion that carries a grain's old level
// set onto its new one (Vlahinic et al. 2017, eq. 2.4):
//   C(t, r) = 1/2 sum_a [phi_new(c + t + R(r) (x_a - c)) - phi_old(x_a)]^2
// over points x_a of the old grain's surface shell, R(r) the rotation of the unit quaternion with
// vector part r (|r| = sin(theta/2)). Minimised with Eigen's Levenberg-Marquardt and the analytic
// Jacobian (grad phi_new from the same fetch as phi).
//
// phi_new comes from either the new station's avatar (trackGrain) or the new greyscale image
// itself (trackGrainInImage): within the blurred edge band the image is an erf profile of the
// signed distance, I = v + (g - v) Phi(-d / sigma), so d = -sigma Phi^-1((I - v) / (g - v)) is
// a level set with no segmentation in it. Two segmentations of the same grid share grid-locked
// errors of a few hundredths of a voxel that pull the fitted rotation towards zero (measured:
// 3 degrees came out as 1-2.5 on D = 20 grains); the image level set has none.
#pragma once

#include "avatar/dem/scene.h"
#include "avatar/imaging/grain_level_set.h"
#include "avatar/imaging/volume.h"

#include <Eigen/Geometry>

#include <functional>
#include <vector>

namespace avatar {

struct TrackingOptions {
  double shellInside_vox =
      3.0;  ///< avatar tracking: points with -shellInside <= phi_old <= shellOutside
  double shellOutside_vox = 1.0;
  /// image tracking: points with |phi_old| <= edgeBand * sigma (where the erf profile inverts well)
  double edgeBand = 1.3;
  double pointSpacing_vox = 1.0;  ///< lattice spacing of the points in the old avatar frame
  /// At most this many points, every k-th (the fit's cost is linear in them; 1,500 determine
  /// six parameters well).
  std::size_t maxPoints = 1500;
  int maxIterations = 60;
  /// trackGrainBetweenImages: grains smaller than this (equivalent diameter, old avatar voxels)
  /// are tracked both ways. Measured on 10 trials with 5 % noise: rotation error 0.26 -> 0.19
  /// degree at D = 20, where one way misses 0.2; one way gives 0.11-0.14 at D = 30 and 0.09 at
  /// D = 40 at half the cost.
  double bothWaysBelowDiameter_vox = 25.0;
};

struct GrainMotion {
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();  ///< of the centroid
  Eigen::AngleAxisd rotation{0.0, Eigen::Vector3d::UnitZ()};
  double residual_vox =
      0.0;  ///< RMS mismatch of phi at the points after the fit, old avatar voxels
  std::size_t points = 0;
  int iterations = 0;
  bool converged = false;
};

/// The motion of `before` to `after` (the same grain segmented at two stations; positions in
/// metres, any frames). The start is the centroid displacement and no rotation, so rotations
/// must be below ~45 degrees between stations; the principal frames of the two avatars may
/// differ arbitrarily (axis flips and swaps do not matter).
GrainMotion trackGrain(const PlacedGrain& before, const PlacedGrain& after,
                       const TrackingOptions& options = {});

/// The greyscale image of the new station as a level set (see above).
struct ImageLevelSet {
  const Volume* image = nullptr;  ///< denoised, as segmented; voxel (0,0,0) centred at the origin
  PhaseModel phases;              ///< grain and void means, edge blur sigma
};

/// The motion of `before` (old station's avatar) into the new station's image, from the start
/// guess `guessTranslation_m`. usable(x) (optional; x in old image voxel coordinates) leaves
/// out points near other grains, where the image is not one grain's edge profile.
GrainMotion trackGrainInImage(const PlacedGrain& before, const ImageLevelSet& after,
                              const Eigen::Vector3d& guessTranslation_m,
                              const std::function<bool(const Eigen::Vector3d&)>& usable = {},
                              const TrackingOptions& options = {});

/// The motion of one grain between two stations with both images: into `afterImage` from
/// `before`, and, for grains below options.bothWaysBelowDiameter_vox, also the inverse of
/// `after`'s motion into `beforeImage`, averaged with it (the two stations' segmentation and
/// noise errors are independent). usableBefore / usableAfter: as `usable` above, in each
/// station's image voxel coordinates.
GrainMotion trackGrainBetweenImages(
    const PlacedGrain& before, const ImageLevelSet& beforeImage, const PlacedGrain& after,
    const ImageLevelSet& afterImage,
    const std::function<bool(const Eigen::Vector3d&)>& usableBefore = {},
    const std::function<bool(const Eigen::Vector3d&)>& usableAfter = {},
    const TrackingOptions& options = {});

/// Index in `after` of the grain each grain of `before` most likely became: the nearest centroid
/// among grains within 20 % in volume, or -1 when none lies within maxDistance_m.
std::vector<int> matchGrains(const std::vector<PlacedGrain>& before,
                             const std::vector<PlacedGrain>& after, double maxDistance_m);

}  // namespace avatar
