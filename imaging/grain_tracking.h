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
//
// Between two images (trackGrainBetweenImages) both level sets can be the images': the old
// image's normalised intensity u = (I - v) / (g - v) = Phi(-d / sigma) is a monotone function
// of its own level set d, so C = 1/2 sum_a [u_new(c + t + R (x_a - c)) - u_old(x_a)]^2 over the
// old image's voxels x_a in the grain's edge band is the mismatch of the two scans' level sets
// weighted by the edge's slope, the weight that least squares on the inverted profile
// approximates. The segmented avatar then only chooses the voxels: its surface errors (the old
// scan's noise, segmented) leave the residual, which is what kept the Distance fit at 1.3 times
// the Cramer-Rao bound at D = 20 with 5 % noise (1.03 times now: 0.193 degree over 1,000 trials
// against a two-scan bound of 0.187 over 10).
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
  /// trackGrainBetweenImages with the Distance fit: grains smaller than this (equivalent
  /// diameter, old avatar voxels) are tracked both ways. Measured on 10 trials with 5 % noise:
  /// rotation error 0.26 -> 0.19 degree at D = 20, where one way misses 0.2; one way gives
  /// 0.11-0.14 at D = 30 and 0.09 at D = 40 at half the cost.
  double bothWaysBelowDiameter_vox = 25.0;
  /// trackGrainBetweenImages: what it fits (measured on the trials of `avatar-bench
  /// imaging-accuracy`, 5 % noise, 50 trials: rotation error 0.213 degree with Images against
  /// 0.240 with Distance at D = 20 voxels, 0.093 against 0.120 at D = 30, 0.056 against 0.080 at
  /// D = 40; Images over 1,000 trials: 0.193, 0.090 and 0.054).
  ///   Images: the old image's voxels in the old grain's edge band against the new image at the
  ///   moved points (both intensities normalised by their grain's contrast; the new image by
  ///   cubic B-splines), one way: the segmented surface only chooses the voxels, its errors are
  ///   not in the residual.
  ///   Distance: the old avatar's shell against the new image's inverted edge profile
  ///   (trackGrainInImage), both ways below bothWaysBelowDiameter_vox.
  enum class ImageFit { Images, Distance } imageFit = ImageFit::Images;
  /// Images fit: voxels where the old avatar's phi is within this many edge-blur sigmas (the
  /// edge's (dI/dphi)^2 ~ exp(-phi^2 / sigma^2) holds all but 0.2 % of the pose information
  /// there), outside also within the avatar's stored band.
  double imagesFitBand = 2.2;
  /// Images fit: at most this many voxels, every k-th (a D = 20 grain has about 3,600, D = 40
  /// about 15,000; there 4,000 gave 0.035 degree against 0.037 with all, 10 trials at 5 % noise,
  /// for a quarter of the fit's cost). Where more than 3 times this many candidates pass the
  /// band's cheap screens, only every k-th of them is sampled in full (grain_tracking.cpp).
  std::size_t imagesFitMaxPoints = 4000;
};

struct GrainMotion {
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();  ///< of the centroid
  Eigen::AngleAxisd rotation{0.0, Eigen::Vector3d::UnitZ()};
  /// RMS mismatch of phi at the points after the fit, old avatar voxels (the Images fit: of the
  /// normalised intensities, as a distance at the edge's steepest slope).
  double residual_vox = 0.0;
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

/// The motion of one grain between two stations with both (denoised) images, by
/// options.imageFit: Images (the default) fits `beforeImage`'s voxels in `before`'s edge band
/// to `afterImage` at the moved points; Distance tracks `before` into `afterImage` and, for
/// grains below options.bothWaysBelowDiameter_vox, also `after` into `beforeImage`, and averages
/// the first with the inverse of the second. usableBefore / usableAfter: as `usable` above, in
/// each station's image voxel coordinates (the Images fit asks usableAfter at a voxel moved by
/// the centroid displacement).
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
