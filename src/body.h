// A grain in the simulation: a shared avatar (shape) plus its rigid-body state. SI units, world
// frame unless a name says otherwise.
#pragma once

#include "avatar/vdb/avatar.h"

#include <Eigen/Geometry>

#include <random>
#include <vector>

namespace avatar {

/// Velocities are leapfrog half-step values: between steps they belong to t - dt/2. In a periodic
/// cell velocity_m_s is the fluctuation about the cell's homogeneous flow (periodic_cell.h).
struct Body {
  AvatarPtr avatar;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();             ///< the avatar's centroid
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< avatar frame -> world
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d angularVelocityBody_rad_s = Eigen::Vector3d::Zero();  ///< principal frame
  double mass_kg = 0.0;
  Eigen::Vector3d inertia_kgm2 = Eigen::Vector3d::Zero();  ///< principal moments
  bool fixed = false;  ///< not integrated: keeps its velocities (prescribed motion)
  /// 0: a grain. k > 0: a boundary body (a membrane sphere): bodies of groups > 0 never touch
  /// each other (a membrane holds together by its bonds) nor the walls, and touch grains with
  /// SimulationOptions::boundaryContact[k - 1]; their contacts are boundary tractions, not
  /// grain-grain contacts (stress, coordination).
  uint8_t group = 0;

  Eigen::Vector3d angularVelocity_rad_s() const { return orientation * angularVelocityBody_rad_s; }
  void setAngularVelocity(const Eigen::Vector3d& world_rad_s) {
    angularVelocityBody_rad_s = orientation.conjugate() * world_rad_s;
  }
  double kineticEnergy_J() const {
    const Eigen::Vector3d& w = angularVelocityBody_rad_s;
    return 0.5 * mass_kg * velocity_m_s.squaredNorm() + 0.5 * w.dot(inertia_kgm2.cwiseProduct(w));
  }
};

/// A uniformly random orientation (a normalised quaternion of four normal draws).
Eigen::Quaterniond randomOrientation(std::mt19937& rng);

/// A body at rest with the avatar's mass and inertia at its own density (or `density_kg_m3` > 0).
Body makeBody(AvatarPtr avatar, const Eigen::Vector3d& position_m,
              const Eigen::Quaterniond& orientation = Eigen::Quaterniond::Identity(),
              double density_kg_m3 = 0.0);

/// The grains' (group 0) orientations, in body order.
std::vector<Eigen::Quaterniond> grainOrientations(const std::vector<Body>& bodies);
/// Each grain's rotation angle (rad) since `start`, the grainOrientations of the same bodies
/// earlier: what image tracking measures between two load stations.
std::vector<double> grainRotationAngles_rad(const std::vector<Eigen::Quaterniond>& start,
                                            const std::vector<Body>& bodies);

}  // namespace avatar
