// One side of a contact as the narrow phase sees it: a grain (its avatar and pose) or a wall,
// with its velocities. Also the level-set queries on a side in world coordinates.
#pragma once

#include "avatar/dem/body.h"
#include "avatar/dem/wall.h"

#include <Eigen/Core>

namespace avatar {

struct ContactSide {
  const Avatar* avatar = nullptr;  ///< null for a wall
  const Wall* wall = nullptr;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< avatar frame -> world
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();    ///< centroid (periodic image applied)
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();  ///< of the centroid, absolute
  Eigen::Vector3d angularVelocity_rad_s = Eigen::Vector3d::Zero();
  double mass_kg = 0.0;
  bool infiniteMass = false;  ///< walls and fixed grains

  Eigen::Vector3d pointVelocity_m_s(const Eigen::Vector3d& p_m) const {
    if (wall) return wall->pointVelocity_m_s(p_m);
    return velocity_m_s + angularVelocity_rad_s.cross(p_m - position_m);
  }
};

/// A grain side from a body; `imageShift_m` moves it to a periodic image.
ContactSide grainSide(const Body& body,
                      const Eigen::Vector3d& imageShift_m = Eigen::Vector3d::Zero(),
                      const Eigen::Vector3d& imageVelocity_m_s = Eigen::Vector3d::Zero());
ContactSide wallSide(const Wall& wall);

/// phi (m, positive outside) and its unit gradient (world) of a side at a world point. For grains
/// the value comes through `accessor` (bound to that grain's field); outsideBand as in PhiGrad.
struct SideSample {
  double phi_m = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  bool outsideBand = false;
};
SideSample sampleSide(const ContactSide& side, SparseSdf::Accessor* accessor,
                      const Eigen::Vector3d& p_m);

/// Local radius of curvature (m) of a grain's level set at a world point, 2 / (k1 + k2) from
/// central differences of the gradient two voxels either side along two tangents; infinity where
/// flat or concave.
double curvatureRadius_m(const ContactSide& side, SparseSdf::Accessor& accessor,
                         const Eigen::Vector3d& p_m);

/// A wall's radius of curvature as a contact side (m): infinity for planes and for the inside of
/// a cylinder (concave), the radius outside one.
double wallCurvatureRadius_m(const Wall& wall);

/// Effective mass of the two sides (infinite masses drop out).
double effectiveMass_kg(const ContactSide& a, const ContactSide& b);

}  // namespace avatar
