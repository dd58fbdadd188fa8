// What each grain did between two stations: displacement, rotation (axis-angle of the orientation
// change) and local strain (Cundall's best-fit strain over the grain and its Delaunay neighbours
// in the first station, as in the thesis's chapter 4). Grains are matched by id; grains present
// in only one station are left out.
#pragma once

#include "avatar/dem/analysis/station.h"

#include <Eigen/Core>

#include <array>
#include <vector>

namespace avatar {

struct GrainIncrement {
  int64_t id = 0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();      ///< centroid in the first station
  Eigen::Vector3d displacement_m = Eigen::Vector3d::Zero();  ///< centroid change
  Eigen::Vector3d rotation_rad = Eigen::Vector3d::Zero();    ///< rotation vector, world frame
  double rotationAngle_rad = 0.0;                            ///< |rotation|, in [0, pi]
  Eigen::Matrix3d strain = Eigen::Matrix3d::Zero();          ///< best-fit, extension positive
  double deviatoricStrain = 0.0;                             ///< eps_s (best_fit_strain.h)
  bool strainValid = false;  ///< false for a degenerate neighbourhood (NaN strain then)
  bool onHull = false;       ///< on the convex hull of the centroids (one-sided neighbourhood)
};

struct Increments {
  std::vector<GrainIncrement> grains;          ///< sorted by id
  std::vector<std::array<int, 4>> tetrahedra;  ///< Delaunay cells, indices into grains
};

/// Displacements, rotations and local strains from `from` to `to`.
Increments grainIncrements(const Station& from, const Station& to);
/// Rotation vectors only (no triangulation): for cumulative rotations from the first station.
std::vector<GrainIncrement> grainRotations(const Station& from, const Station& to);

/// The orientation change q1 q0^-1 as a rotation vector (axis * angle, angle in [0, pi]).
Eigen::Vector3d rotationVector(const Eigen::Quaterniond& q0, const Eigen::Quaterniond& q1);

}  // namespace avatar
