#include "avatar/dem/tilting_platen.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace avatar {
namespace {
constexpr double kPi = 3.14159265358979323846;
}

TiltingPlaten::TiltingPlaten(const TiltingPlatenOptions& o, const Eigen::Vector3d& faceCentre_m,
                             const Eigen::Vector3d& faceNormal)
    : options_(o), face0_m_(faceCentre_m), normal0_(faceNormal.normalized()) {
  if (!(o.radius_m > 0) || !(o.height_m > 0) || !(o.density_kg_m3 > 0))
    throw std::invalid_argument("platen: radius, height (m) and density (kg/m3) must be positive");
  tip0_m_ = face0_m_ - o.height_m * normal0_;
  tip_m_ = tip0_m_;
  mass_kg_ = o.density_kg_m3 * kPi * o.radius_m * o.radius_m * o.height_m;
  // A solid cylinder: about its centroid m (3 R^2 + H^2) / 12 across, m R^2 / 2 along; the tip
  // is H / 2 from the centroid along the axis (parallel axes).
  const double across = mass_kg_ * (3 * o.radius_m * o.radius_m + o.height_m * o.height_m) / 12.0 +
                        mass_kg_ * 0.25 * o.height_m * o.height_m;
  inertiaTip_ = Eigen::Vector3d(across, across, 0.5 * mass_kg_ * o.radius_m * o.radius_m);
  const Eigen::Vector3d axis = -normal0_, e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
  frame0_.col(0) = e1;
  frame0_.col(1) = e2;
  frame0_.col(2) = axis;
}

Wall TiltingPlaten::faceWall(const ContactParameters& contact) const {
  Wall w = planeWall(faceCentre_m(), faceNormal(), contact, "platen");
  updateWall(w);
  return w;
}

void TiltingPlaten::updateWall(Wall& wall) const {
  wall.point_m = faceCentre_m();
  wall.direction = faceNormal();
  wall.velocity_m_s = velocityOf(wall.point_m);
  wall.angularVelocity_rad_s = omega_rad_s_;
}

void TiltingPlaten::advance(const Eigen::Vector3d& force_N,
                            const Eigen::Vector3d& momentAboutFace_Nm, double dt_s) {
  // Moment about the tip; the tip's reaction (the ram) passes through it and does no work.
  const Eigen::Vector3d moment = momentAboutFace_Nm + (faceCentre_m() - tip_m_).cross(force_N);
  const Eigen::Matrix3d frame = rotation_.toRotationMatrix() * frame0_;
  const Eigen::Matrix3d inertia = frame * inertiaTip_.asDiagonal() * frame.transpose();
  Eigen::Vector3d net = moment - omega_rad_s_.cross(inertia * omega_rad_s_);
  // Local damping per axis of the platen frame, as for the grains (rigid_body_motion.h).
  Eigen::Vector3d local = frame.transpose() * net;
  const Eigen::Vector3d spin = frame.transpose() * omega_rad_s_;
  for (int k = 0; k < 3; ++k)
    if (spin(k) != 0.0)
      local(k) -= options_.damping * std::abs(local(k)) * (spin(k) > 0 ? 1.0 : -1.0);
  net = frame * local;
  omega_rad_s_ += dt_s * inertia.ldlt().solve(net);
  const double angle = omega_rad_s_.norm() * dt_s;
  if (angle > 0)
    rotation_ =
        (Eigen::Quaterniond(Eigen::AngleAxisd(angle, omega_rad_s_.normalized())) * rotation_)
            .normalized();
  tip_m_ += ramVelocity_m_s_ * dt_s;
}

double TiltingPlaten::tilt_rad() const {
  return std::acos(std::clamp(faceNormal().dot(normal0_), -1.0, 1.0));
}

Eigen::Vector3d TiltingPlaten::lateralDisplacement_m() const {
  const Eigen::Vector3d d = faceCentre_m() - face0_m_;
  return d - d.dot(normal0_) * normal0_;
}

}  // namespace avatar
