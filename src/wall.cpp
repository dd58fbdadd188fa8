#include "avatar/dem/wall.h"

#include <Eigen/Geometry>

#include <cmath>
#include <stdexcept>

namespace avatar {

double Wall::phi_m(const Eigen::Vector3d& p, Eigen::Vector3d& gradient) const {
  const Eigen::Vector3d d = p - point_m;
  if (shape == Shape::Plane) {
    gradient = direction;
    return d.dot(direction);
  }
  Eigen::Vector3d radial = d - d.dot(direction) * direction;
  const double r = radial.norm();
  // On the axis the radial direction is undefined: any perpendicular will do.
  radial = r > 0.0 ? Eigen::Vector3d(radial / r) : direction.unitOrthogonal();
  gradient = grainsInside ? Eigen::Vector3d(-radial) : radial;
  return grainsInside ? radius_m - r : r - radius_m;
}

Eigen::Vector3d Wall::pointVelocity_m_s(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d rigid = velocity_m_s + angularVelocity_rad_s.cross(p - point_m);
  if (shape == Shape::Plane || radialVelocity_m_s == 0.0) return rigid;
  Eigen::Vector3d g;
  phi_m(p, g);
  // The cylinder surface moves outwards at the radial rate.
  const Eigen::Vector3d outward = grainsInside ? Eigen::Vector3d(-g) : g;
  return rigid + radialVelocity_m_s * outward;
}

void Wall::advance(double dt_s) {
  point_m += velocity_m_s * dt_s;
  const double angle = angularVelocity_rad_s.norm() * dt_s;
  if (angle > 0.0)
    direction =
        (Eigen::AngleAxisd(angle, angularVelocity_rad_s.normalized()) * direction).normalized();
  if (shape == Shape::Cylinder) radius_m += radialVelocity_m_s * dt_s;
}

Wall planeWall(const Eigen::Vector3d& point_m, const Eigen::Vector3d& normal,
               const ContactParameters& c, const std::string& name) {
  if (!(normal.norm() > 0.0)) throw std::invalid_argument("plane wall '" + name + "': zero normal");
  Wall w;
  w.shape = Wall::Shape::Plane;
  w.name = name;
  w.point_m = point_m;
  w.direction = normal.normalized();
  w.contact = c;
  return w;
}

Wall cylinderWall(const Eigen::Vector3d& axisPoint_m, const Eigen::Vector3d& axis, double radius_m,
                  const ContactParameters& c, const std::string& name) {
  if (!(axis.norm() > 0.0)) throw std::invalid_argument("cylinder wall '" + name + "': zero axis");
  if (!(radius_m > 0.0))
    throw std::invalid_argument("cylinder wall '" + name + "': radius must be positive (m)");
  Wall w;
  w.shape = Wall::Shape::Cylinder;
  w.name = name;
  w.point_m = axisPoint_m;
  w.direction = axis.normalized();
  w.radius_m = radius_m;
  w.contact = c;
  return w;
}

}  // namespace avatar
