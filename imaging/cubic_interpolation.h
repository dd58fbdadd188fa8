// Cubic interpolation of a volume with its analytic gradient: Catmull-Rom (interpolating, exact
// for quadratics) and cubic B-splines on prefiltered coefficients (interpolating, exact for
// cubics). Both read the 4 x 4 x 4 voxels about a point, separably.
//
// Why the B-spline: fitting one scan to another (grain_tracking.h) samples a blurred edge between
// voxel centres, and the interpolant's error there is a pattern tied to the grid that the fit
// follows. Measured on noise-free trial scans (D = 20 grain, blur 0.7 voxel): rotation error
// 0.047 degree with Catmull-Rom, 0.017 with the B-spline.
#pragma once

#include "avatar/imaging/volume.h"

#include <Eigen/Core>

namespace avatar {

/// Catmull-Rom intensity of `image` at p (index coordinates; voxel (0,0,0) at 0) and its
/// gradient per voxel; indices beyond the image are clamped to its edge.
double catmullRom(const Volume& image, const Eigen::Vector3d& p, Eigen::Vector3d& gradient);

/// The cubic B-spline coefficients of the box [lo, hi] of `image` (index coordinates, clipped
/// to the image; the result's voxel (0,0,0) is `lo`): the recursive prefilter of Unser, Aldroubi
/// and Eden (1991) along each axis, pole sqrt(3) - 2, mirrored ends (so the interpolation is
/// exact only some 8 voxels in from the box's faces, where the ends' influence has faded as
/// 0.27^8). Written here: OpenVDB's samplers stop at quadratic B-splines without a prefilter,
/// and Eigen and CGAL have none.
Volume bSplineCoefficients(const Volume& image, Eigen::Vector3i lo, Eigen::Vector3i hi);

/// The B-spline interpolation at p (index coordinates of the coefficients' box) and its gradient
/// per voxel: equal to the image's values at voxel centres.
double bSplineAt(const Volume& coefficients, const Eigen::Vector3d& p, Eigen::Vector3d& gradient);

}  // namespace avatar
