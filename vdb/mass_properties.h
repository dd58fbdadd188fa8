// Volume, centroid and inertia of a grain from its level set: a smoothed Heaviside summed over
// every voxel (interior included), with its curvature bias removed; principal axes by Eigen.
#pragma once

#include "avatar/vdb/dense_sdf.h"

#include <Eigen/Core>

namespace avatar {

/// Mass properties per unit density, in voxel units.
struct MassProperties {
  double volume_vox3 = 0.0;
  Eigen::Vector3d centroid_vox = Eigen::Vector3d::Zero();  ///< in index coordinates
  /// Inertia tensor about the centroid per unit density (voxel^5), index axes.
  Eigen::Matrix3d inertia_vox5 = Eigen::Matrix3d::Zero();
  Eigen::Vector3d principalMoments_vox5 = Eigen::Vector3d::Zero();  ///< eigenvalues, ascending
  Eigen::Matrix3d principalAxes = Eigen::Matrix3d::Identity();      ///< columns, right-handed
};

struct HeavisideOptions {
  double halfWidth_vox = 1.0;       ///< eps: H goes from 1 to 0 over -eps < phi < eps
  bool curvatureCorrection = true;  ///< remove the O(eps^2 curvature) bias (see below)
};

/// Smoothed Heaviside of -phi (1 inside, 0 outside) and its derivative, the smoothed delta.
double insideFraction(double phi_vox, double eps_vox);
double smoothedDelta(double phi_vox, double eps_vox);

/// Sums f H(-phi) over every voxel of the box, for f = 1, x, x x^T.
///
/// Smoothing the indicator biases every moment: the band |phi| < eps holds more volume outside a
/// convex surface than inside it. To leading order the sum over voxels of f H(-phi) exceeds the
/// integral of f over the grain by k eps^2 * surface integral of div(f grad phi) . n, with
/// k = 1/6 - 1/pi^2 for this H. With the correction each voxel in the band also subtracts
/// k eps^2 delta(phi) div(f grad phi) (7-point Laplacian, central differences): a D = 23 sphere
/// then comes out within 0.01 % in volume and inertia, instead of +0.3 % and +1.3 % at eps = 1.
/// Voxels where |grad phi| < 0.95 (ridges) or |laplacian phi| > 0.5 (level sets bent on the voxel
/// scale, e.g. outside sharp edges) are not corrected.
MassProperties computeMassProperties(const DenseSdf& sdf, const HeavisideOptions& options = {});

}  // namespace avatar
