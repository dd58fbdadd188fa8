// Rigid walls: planes and cylinders, optionally moving with a prescribed velocity, each with its
// own contact parameters. A wall is a contact side of infinite mass; the force the grains exert
// on it is recorded every step (that is how stress is measured).
#pragma once

#include "avatar/dem/contact_model.h"

#include <Eigen/Core>

#include <string>

namespace avatar {

struct Wall {
  enum class Shape { Plane, Cylinder };
  Shape shape = Shape::Plane;
  std::string name;
  Eigen::Vector3d point_m =
      Eigen::Vector3d::Zero();  ///< plane: a point on it; cylinder: on the axis
  Eigen::Vector3d direction =
      Eigen::Vector3d::UnitZ();  ///< plane: unit normal into the grains; cylinder: unit axis
  double radius_m = 0.0;         ///< cylinder
  bool grainsInside = true;      ///< cylinder: grains inside (a cell wall)
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();  ///< prescribed translation
  double radialVelocity_m_s = 0.0;  ///< cylinder: rate of change of the radius
  /// Rotation about point_m (rad/s, world): a tilting platen's face (tilting_platen.h).
  Eigen::Vector3d angularVelocity_rad_s = Eigen::Vector3d::Zero();
  ContactParameters contact;

  /// Signed distance from the wall surface (m), positive on the grains' side, and its unit
  /// gradient (pointing towards the grains).
  double phi_m(const Eigen::Vector3d& p_m, Eigen::Vector3d& gradient) const;
  /// Velocity of the wall's material point at p (m/s).
  Eigen::Vector3d pointVelocity_m_s(const Eigen::Vector3d& p_m) const;
  /// Moves the wall over dt_s with its prescribed velocities.
  void advance(double dt_s);
};

Wall planeWall(const Eigen::Vector3d& point_m, const Eigen::Vector3d& normalIntoGrains,
               const ContactParameters& contact, const std::string& name = "plane");
Wall cylinderWall(const Eigen::Vector3d& axisPoint_m, const Eigen::Vector3d& axis, double radius_m,
                  const ContactParameters& contact, const std::string& name = "cylinder");

}  // namespace avatar
