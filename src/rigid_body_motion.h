// Explicit integration of Newton's and Euler's equations for one body over one step: leapfrog for
// translation, and for rotation the predictor-corrector on Euler's equations in the principal
// frame (Walton and Braun 1993, as used by Lim and Andrade 2014) followed by a quaternion update.
// Global damping (non-viscous, Cundall's local damping; or viscous) acts on the fluctuating
// velocities.
#pragma once

#include "avatar/dem/body.h"

namespace avatar {

struct Damping {
  enum class Kind { None, NonViscous, Viscous };
  Kind kind = Kind::None;
  /// NonViscous: fraction alpha in [0, 1) of each force component opposing the velocity (per
  /// world axis, as in PFC and Yade: not invariant under a rotation of the scene);
  /// Viscous: rate c (1/s), force -c m v and moment -c I omega.
  double coefficient = 0.0;
};

/// Advances a body by dt_s under force_N and torque_Nm (world frame, about its centroid).
/// flowVelocity_m_s: homogeneous flow of a periodic cell at the body (zero otherwise).
void integrateBody(Body& body, const Eigen::Vector3d& force_N, const Eigen::Vector3d& torque_Nm,
                   const Eigen::Vector3d& flowVelocity_m_s, const Damping& damping, double dt_s);

/// Rotation over dt_s at a constant body-frame angular velocity, as a unit quaternion.
Eigen::Quaterniond rotationIncrement(const Eigen::Vector3d& angularVelocityBody_rad_s, double dt_s);

}  // namespace avatar
